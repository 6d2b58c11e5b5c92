#pragma once
// Reading a whole text file for the importers (private to the library).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace pdtrack::detail {

inline std::string read_text_file(const std::filesystem::path& path, size_t max_bytes, const char* what) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot open " + what + " (" + ec.message() + ")");
  if (size > max_bytes)
    throw std::runtime_error(path.string() + ": " + std::to_string(size) + " bytes is larger than the " +
                             std::to_string(max_bytes) + " this importer accepts");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open " + what);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace pdtrack::detail
