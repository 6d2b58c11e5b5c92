#include "output_files.hpp"

#include <fstream>
#include <stdexcept>

namespace pdtrack::cli {

void check_writable(const std::filesystem::path& file, bool force) {
  if (!force && std::filesystem::exists(file))
    throw std::runtime_error(file.string() + ": exists; not overwritten (pass --force to replace it)");
}

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream f(file, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error(file.string() + ": cannot open for writing");
  f << text;
  f.close();
  if (!f) throw std::runtime_error(file.string() + ": write failed");
}

}  // namespace pdtrack::cli
