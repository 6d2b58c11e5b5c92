// `pdtrack eval`, `sweep` and `stress` share one option block
// (runner/run_options.hpp): the same options mean the same runs, and a bad
// value is refused by each with the option's name and a non-zero exit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "cli_runs.hpp"
#include "test_support.hpp"

#ifdef PDTRACK_CLI
namespace pdtrack {
namespace {
namespace fs = std::filesystem;

using test::read_json;
using test::run_cli;
fs::path scratch(const std::string& name) { return test::empty_scratch_dir("test_runner_options/" + name); }

std::string kick() { return (test::shared_dir() / "mocap/deepmimic/humanoid3d_kick.txt").string(); }

// Every shared option away from its default, so that one a command dropped
// would change its numbers: gains, beta, the World method's frame, the
// velocity source, the differences, the model error, the rate, the trim.
const std::string settings =
    " --methods lincomp,world --kp 300 --beta 0.5 --reference root --velocity simulator --differences aligned"
    " --model-error 5 --rate 120 --start 0.2 --end 1.0 --threads 2";

nlohmann::json eval_results(const std::string& scale, const fs::path& dir) {
  const fs::path f = dir / "eval.json";
  const test::CliResult r = run_cli("eval " + kick() + settings + " --scales " + scale + " --json " + f.string());
  EXPECT_EQ(r.status, 0) << r.out;
  return read_json(f)["results"];
}

// The sweep at one value of kp is eval's run with that kp.
TEST(RunnerOptions, SweepTakesEvalsOptionsAndMeasuresWhatEvalMeasures) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path dir = scratch("sweep");
  const auto eval = eval_results("1.1", dir);
  const fs::path f = dir / "sweep.json";
  const std::string sweep_settings = [] {
    std::string s = settings;
    s.replace(s.find(" --kp 300"), 9, "");
    return s;
  }();
  const test::CliResult r = run_cli("sweep " + kick() + sweep_settings + " --scales 1.1 --param kp --values 300 --json " + f.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = read_json(f);
  EXPECT_EQ(j["config"]["reference"], "root");
  EXPECT_EQ(j["config"]["velocity"], "simulator");
  const auto& points = j["points"];
  ASSERT_EQ(points.size(), 1u);
  ASSERT_EQ(points[0]["results"].size(), 2u);
  ASSERT_EQ(eval.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(points[0]["results"][k]["method"], eval[k]["method"]);
    EXPECT_EQ(points[0]["results"][k]["all"], eval[k]["all"]) << k;
    EXPECT_EQ(points[0]["results"][k]["leaf"], eval[k]["leaf"]) << k;
  }
}

// Stress's undisturbed run at 1x with no tail is eval's run: its largest
// error over the ticks and bodies is eval's maximum, to the bit.
TEST(RunnerOptions, StressTakesEvalsOptionsAndItsUndisturbedRunIsEvals) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path dir = scratch("stress");
  const auto eval = eval_results("1.1", dir);
  const fs::path f = dir / "stress.json";
  const test::CliResult r = run_cli("stress " + kick() + settings +
                       " --scales 1.1 --speed 1 --tail 0 --push-newtons 0 --garbage 0 --json " + f.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = read_json(f);
  EXPECT_EQ(j["rate_hz"], 120.0);
  EXPECT_EQ(j["config"]["kp"], 300.0);
  EXPECT_EQ(j["config"]["differences"], "aligned");
  ASSERT_EQ(eval.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    bool seen = false;
    for (const auto& row : j["rows"]) {
      if (row["method"] != eval[k]["method"]) continue;
      seen = true;
      EXPECT_EQ(row["baseline_max_angular_deg"], eval[k]["all"]["max_angular_deg"]) << row["method"];
      EXPECT_EQ(row["baseline_max_linear_cm"], eval[k]["all"]["max_linear_cm"]) << row["method"];
    }
    EXPECT_TRUE(seen) << eval[k]["method"];
  }
}

// Each command line exits non-zero and prints its message.
void expect_each_refused(std::span<const std::pair<std::string, std::string>> bad) {
  for (const auto& [command, message] : bad) {
    const test::CliResult r = run_cli(command);
    EXPECT_NE(r.status, 0) << command;
    EXPECT_NE(r.out.find(message), std::string::npos) << command << "\n" << r.out;
  }
}

// A bad value of a shared option: each command names it and exits non-zero,
// before loading anything.
TEST(RunnerOptions, EveryCommandRefusesABadSharedOptionByName) {
  const std::string motion = (test::source_dir() / "data/motions/default_punch_kick.json").string();
  const std::string commands[] = {"eval " + motion, "sweep " + motion + " --param kp --values 200",
                                  "stress " + motion + " --max-seconds 0.3"};
  const std::pair<std::string, std::string> bad[] = {
      {" --velocity backward", "--velocity: unknown velocity source 'backward' (expected backward_difference or simulator)"},
      {" --reference sideways", "--reference: unknown reference frame 'sideways' (expected world or root)"},
      {" --differences central", "--differences: unknown differences 'central' (expected paper or aligned)"},
      {" --methods local,lcp", "--methods: unknown error method 'lcp' (expected local, world, lincomp or ffcomp)"},
      {" --scales 1,abc", "--scales: 'abc' is not a number"},
      {" --scales 20", "--scales: '20' is not a scale in (0.1, 10)"},
      {" --start 1.5x", "--start: '1.5x': expected a non-negative time"},
      {" --kp -3", "--kp: '-3' is not a positive number"},
      {" --kp abc", "--kp: 'abc' is not a number"},
      // CLI11's range checks let NaN through: a NaN gain ran to the end
      // with every tick reset, a NaN model error ran the exact controller.
      {" --kp nan", "--kp: 'nan' is not a finite number"},
      {" --model-error nan", "--model-error: 'nan' is not a finite number"},
      {" --still-speed inf", "--still-speed: 'inf' is not a finite number"},
  };
  for (const std::string& command : commands)
    for (const auto& [option, message] : bad) {
      const test::CliResult r = run_cli(command + option);
      EXPECT_NE(r.status, 0) << command << option;
      EXPECT_NE(r.out.find(message), std::string::npos) << command << option << "\n" << r.out;
      EXPECT_EQ(r.out.find("Tracking Results"), std::string::npos) << r.out;
    }
}

// Every command's own numbers too (pdtrack::cli11::refuse_non_finite_numbers
// over the whole command line): CLI11's range checks let NaN and, on an
// open range, infinity through, and a push of NaN newtons would be put
// into Bullet.
TEST(RunnerOptions, EveryNumberOnTheCommandLineRefusesNanAndInfinityByName) {
  const std::string motion = (test::source_dir() / "data/motions/default_punch_kick.json").string();
  const std::pair<std::string, std::string> bad[] = {
      {"stress " + motion + " --push-newtons nan", "--push-newtons: 'nan' is not a finite number"},
      {"stress " + motion + " --recover-cm inf", "--recover-cm: 'inf' is not a finite number"},
      {"stress " + motion + " --pushes 2 --push-max nan", "--push-max: 'nan' is not a finite number"},
      {"model --scale nan", "--scale: 'nan' is not a finite number"},
      {"motion info " + motion + " --lowpass-hz inf", "--lowpass-hz: 'inf' is not a finite number"},
      {"eval " + motion + " --still-speed 0.3x", "--still-speed: '0.3x' is not a number"},
  };
  expect_each_refused(bad);
}

TEST(RunnerOptions, SweepAndStressRefuseWhatTheyWouldIgnore) {
  const std::string motion = (test::source_dir() / "data/motions/default_punch_kick.json").string();
  const std::pair<std::string, std::string> bad[] = {
      {"sweep " + motion + " --param kp --values 200 --scales 1.0,1.1",
       "--scales: sweep runs one scale (sweep the scale with --param scale)"},
      {"sweep " + motion + " --param beta --values 0,1 --beta 0.5", "--beta: not with --param beta"},
      {"sweep " + motion + " --param scale --values 1,1.1 --scales 1.1", "--scales: not with --param scale"},
      {"sweep " + motion + " --param kp --values 200,x", "--values: 'x' is not a number"},
      {"stress " + motion + " --scales 1.0,1.1", "--scales: stress runs one scale"},
      {"stress " + motion + " --push-body nose", "--push-body: unknown body 'nose'"},
      {"stress " + motion + " --soak 1 --methods local --speed 2", "--speed: not with --soak"},
  };
  expect_each_refused(bad);
}

}  // namespace
}  // namespace pdtrack
#endif
