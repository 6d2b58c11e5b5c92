#pragma once
// Running the `pdtrack` command from a test: PDTRACK_CLI is its path, a
// definition of the test executables only (tests/CMakeLists.txt), so these
// are inline and compiled in the tests that use them.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.hpp"

#ifdef PDTRACK_CLI
namespace pdtrack::test {

struct CliResult {
  int status = 0;
  std::string out;  // stdout and stderr together
};

inline CliResult run_cli(const std::string& args) {
  CliResult r;
  r.out = run_command(std::string(PDTRACK_CLI) + " " + args, r.status);
  return r;
}

// An empty folder of this process's scratch (test_support.hpp: removed at exit).
inline std::filesystem::path empty_scratch_dir(const std::string& name) {
  const std::filesystem::path d = scratch_dir(name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

}  // namespace pdtrack::test
#endif
