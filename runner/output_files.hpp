#pragma once
// The runner's output files: nothing the user has is replaced unless asked
// (--force), and a file that cannot be written is an error naming it.
#include <filesystem>
#include <string>

namespace pdtrack::cli {

// Throws unless `file` may be written: it does not exist, or `force`.
// Commands call it before their long runs, so that a refusal costs nothing.
void check_writable(const std::filesystem::path& file, bool force);

// Writes `text` to `file` (replacing it), or throws std::runtime_error
// naming the file when it cannot be opened or written (a full disk, ...).
void write_text_file(const std::filesystem::path& file, const std::string& text);

}  // namespace pdtrack::cli
