#pragma once
// Shared helpers for the tests: random states, the shared data folder.
#include <filesystem>
#include <random>
#include <string>

#include "pdtrack/model.hpp"
#include "pdtrack/state.hpp"
#include "pdtrack/tracked_motion.hpp"

namespace pdtrack::test {

// ../shared/ beside the project (mocap clips, docs), or empty when absent.
std::filesystem::path shared_dir();
// Skips the calling test with a message when ../shared/ is absent.
#define PDTRACK_REQUIRE_SHARED()                                                       \
  do {                                                                                 \
    if (::pdtrack::test::shared_dir().empty()) GTEST_SKIP() << "../shared/ is absent"; \
  } while (0)

std::filesystem::path source_dir();

// A scratch folder for the files a test writes, under the build tree, one per
// test process and removed when it exits: CTest runs each test in its own
// process, several at once, and two of them writing the same fixed folder
// read each other's half-written files.
std::filesystem::path scratch_dir(const std::string& name);

// Runs a shell command line, returns its stdout and stderr together; `status`
// receives pclose's status (0 on success).
std::string run_command(const std::string& command_line, int& status);

// A random configuration (rotations up to `max_angle_rad` from `base` per
// joint) and velocity (each component uniform in +-max_rate), from `rng`.
State random_state(const Model& model, std::mt19937_64& rng, double max_angle_rad = 1.2, double max_rate = 3.0);
std::vector<double> random_vector(int n, std::mt19937_64& rng, double magnitude);

// The default 18-body human at the given scale.
Model default_human(double scale = 1.0);

// Motion options in contact mode (everything else the defaults), at `scale`.
TrackedMotionOptions contact_options(double scale = 1.0);

}  // namespace pdtrack::test
