// `pdtrack stress --pushes`, the push-recovery study (docs/runner.md), tiny:
// one real clip, two methods, two root modes, two pushes. Reruns are
// bit-identical (at 2 and 1 threads); the full root survives every push; no divergence; the
// printed table is the JSON's rows and the rows are their runs; the push is
// not ignored (the limited root falls under the large one, the full root's
// error grows); bad options and an existing output file are refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runs.hpp"
#include "test_support.hpp"

#ifdef PDTRACK_CLI
namespace pdtrack {
namespace {
namespace fs = std::filesystem;

fs::path getup_dir() { return test::shared_dir() / "mocap/deepmimic-extra"; }

// The study's command line on CMU 02_01 (a walk): pushes at [1 s, 1.5 s],
// 3 s after each; 40 N s is above the state machine's 31 N s balance limit
// (a limited root is knocked out of tracking), 150 N s far above it. (250 N
// s on this clip diverged once in the unpinned state: docs/results.md.)
std::string study_command(const fs::path& json, int threads = 2) {
  std::string c = std::string(PDTRACK_CLI) + " stress " + (test::shared_dir() / "mocap/cmu/02_01.bvh").string() +
                  " --pushes 2 --push-min 40 --push-max 150 --methods local,world --root-modes full,limited"
                  " --max-seconds 2.5 --after 3 --threads " + std::to_string(threads) + " --json " + json.string();
  if (fs::exists(getup_dir() / "humanoid3d_getup_facedown.txt")) c += " --getup-dir " + getup_dir().string();
  return c;
}

using test::read_json;

// The table's data rows (the first table: 18 columns), split at '|'.
std::vector<std::vector<std::string>> table_rows(const std::string& out) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| paper |", 0) != 0 && line.rfind("| aware |", 0) != 0) continue;
    std::vector<std::string> cells;
    std::string cell;
    for (size_t k = 1; k < line.size(); ++k) {
      if (line[k] == '|') {
        cells.push_back(cell.substr(cell.find_first_not_of(' '), cell.find_last_not_of(' ') - cell.find_first_not_of(' ') + 1));
        cell.clear();
      } else {
        cell += line[k];
      }
    }
    if (cells.size() == 18) rows.push_back(cells);
  }
  return rows;
}

std::string fixed(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

TEST(PushStudy, ATinyStudyIsDeterministicTheFullRootSurvivesAndThePushMatters) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path dir = test::scratch_dir("push_study");
  const fs::path a = dir / "a.json", b = dir / "b.json";
  int status = -1;
  const std::string out = test::run_command(study_command(a), status);
  ASSERT_EQ(status, 0) << out;
  int status_b = -1;
  const std::string out_b = test::run_command(study_command(b, 1), status_b);  // and whatever the thread count
  ASSERT_EQ(status_b, 0) << out_b;

  nlohmann::json ja = read_json(a), jb = read_json(b);
  ja.erase("timing");
  jb.erase("timing");
  EXPECT_EQ(ja.dump(), jb.dump());  // bit-identical: every double printed to the last digit, at 2 and 1 threads
  EXPECT_EQ(out.substr(0, out.rfind("runs,")), out_b.substr(0, out_b.rfind("runs,")));

  EXPECT_EQ(ja["divergence_events"].get<int>(), 0) << out;
  const auto& runs = ja["runs"];
  ASSERT_EQ(runs.size(), 1u * 4u * 3u);  // clip x (methods x root modes) x (2 pushes + unpushed)
  for (const auto& r : runs) {
    const bool pushed = !r["push"].is_null();
    const std::string what = r["method"].get<std::string>() + " " + r["root"].get<std::string>() + " " +
                             (pushed ? r["push"]["impulse_ns"].dump() + " N s on " + r["push"]["body"].get<std::string>()
                                     : std::string("unpushed"));
    EXPECT_EQ(r["divergence_events"].get<int>(), 0) << what;
    if (r["root"] == "full") {
      // The invisible hand cannot be knocked over, and after the smaller push
      // tracks again within the band. After 150 N s on the shank World's
      // foot stays folded against the floor (177 deg) for the 3 s the run
      // lasts, with the whole contact patch at once (physics/world_parts.hpp;
      // it came back before that change): the root holds the body, not the foot.
      EXPECT_FALSE(r["left_tracking"].get<bool>()) << what;
      EXPECT_FALSE(r["fell"].get<bool>()) << what;
      EXPECT_TRUE(r["back"].get<bool>()) << what;
      if (!pushed || r["push"]["index"] == 0) {
        EXPECT_FALSE(r["recover_s"].is_null()) << what;
      }
    }
    if (!pushed) {
      EXPECT_FALSE(r["fell"].get<bool>()) << what;  // 02_01 stands unpushed under both roots
      continue;
    }
    const double at = r["push"]["at_s"].get<double>();
    EXPECT_GE(at, 1.0) << what;
    EXPECT_LE(at, 1.5) << what;
    if (r["push"]["index"] == 1 && r["root"] == "limited") {
      // The push is not ignored: 150 N s knocks a limited root down.
      EXPECT_TRUE(r["left_tracking"].get<bool>()) << what;
      EXPECT_TRUE(r["fell"].get<bool>()) << what;
      EXPECT_GE(r["knockdowns"].get<int>(), 1) << what;
    }
  }
  // Every setting gets the same pushes, the larger one second.
  EXPECT_EQ(runs[1]["push"], runs[4]["push"]);
  EXPECT_LT(runs[1]["push"]["impulse_ns"].get<double>(), runs[2]["push"]["impulse_ns"].get<double>());
  // The full root's error after the large push is above the unpushed run's.
  EXPECT_GT(runs[2]["peak_linear_cm"].get<double>(), runs[0]["peak_linear_cm"].get<double>() + 5.0);

  // The table is the JSON's rows, and each row is its runs.
  const auto rows = table_rows(out);
  ASSERT_EQ(rows.size(), 4u) << out;
  ASSERT_EQ(ja["rows"].size(), 4u);
  for (size_t k = 0; k < rows.size(); ++k) {
    const auto& j = ja["rows"][k];
    const auto& t = rows[k];
    EXPECT_EQ(t[1], j["method"].get<std::string>());
    EXPECT_EQ(t[2], j["root"].get<std::string>());
    int pushes = 0, stayed = 0, survived = 0, falls = 0, knockdowns = 0, getups = 0, lifts = 0, back = 0, recovered = 0;
    int unpushed_stayed = 0, unpushed_fell = 0;
    for (const auto& r : runs) {
      if (r["method"] != j["method"] || r["root"] != j["root"]) continue;
      if (r["push"].is_null()) {
        unpushed_stayed += !r["left_tracking"].get<bool>();
        unpushed_fell += r["fell"].get<bool>();
        continue;
      }
      ++pushes;
      stayed += !r["left_tracking"].get<bool>();
      survived += !r["fell"].get<bool>();
      falls += r["fell"].get<bool>();
      knockdowns += r["knockdowns"].get<int>();
      getups += r["getups"].get<int>();
      lifts += r["lifts"].get<int>();
      back += r["back"].get<bool>();
      recovered += !r["recover_s"].is_null();
    }
    EXPECT_EQ(j["pushes"].get<int>(), pushes);
    EXPECT_EQ(j["stayed_tracking"].get<int>(), stayed);
    EXPECT_EQ(j["survived"].get<int>(), survived);
    EXPECT_EQ(j["falls"].get<int>(), falls);
    EXPECT_EQ(j["knockdowns"].get<int>(), knockdowns);
    EXPECT_EQ(j["getups"].get<int>(), getups);
    EXPECT_EQ(j["lifts"].get<int>(), lifts);
    EXPECT_EQ(j["back"].get<int>(), back);
    EXPECT_EQ(j["recovered"].get<int>(), recovered);
    EXPECT_EQ(t[3], std::to_string(unpushed_stayed) + " of 1 / " + std::to_string(unpushed_fell));
    EXPECT_EQ(t[4], std::to_string(pushes));
    EXPECT_EQ(t[5], fixed(static_cast<double>(stayed) / pushes, 2));
    EXPECT_EQ(t[6], fixed(static_cast<double>(survived) / pushes, 2));
    EXPECT_EQ(t[7], std::to_string(knockdowns));
    EXPECT_EQ(t[8], std::to_string(falls));
    EXPECT_EQ(t[9], std::to_string(getups));
    EXPECT_EQ(t[10], std::to_string(lifts));
    EXPECT_EQ(t[11], std::to_string(back));
    EXPECT_EQ(t[12], std::to_string(recovered));
    EXPECT_EQ(t[14], fixed(j["mean_peak_angular_deg"].get<double>(), 1) + " / " +
                         fixed(j["mean_peak_linear_cm"].get<double>(), 1));
    EXPECT_EQ(t[17], std::to_string(j["divergence_events"].get<int>()));
  }

  // The output is not overwritten unless asked.
  const auto before = fs::last_write_time(a);
  int refused = -1;
  const std::string again = test::run_command(study_command(a), refused);
  EXPECT_NE(refused, 0);
  EXPECT_NE(again.find("exists; not overwritten"), std::string::npos) << again;
  EXPECT_EQ(fs::last_write_time(a), before);
}

// With the state machine's events off, a push never unpins: the limited
// root keeps tracking through the 40 N s push that unpins it with them on
// (above the 31 N s hit rule), and whether it stays up is the physics'.
TEST(PushStudy, WithoutStateEventsALimitedRootTracksThroughThePush) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path dir = test::scratch_dir("push_study_events");
  const std::string cli = std::string(PDTRACK_CLI) + " stress " + (test::shared_dir() / "mocap/cmu/02_01.bvh").string() +
                          " --pushes 1 --push-min 40 --push-max 40 --methods local --root-modes limited"
                          " --max-seconds 2.5 --after 2 --threads 1 --json ";
  for (const bool events : {true, false}) {
    const fs::path json = dir / (events ? "on.json" : "off.json");
    int status = -1;
    const std::string out = test::run_command(cli + json.string() + (events ? "" : " --no-state-events"), status);
    ASSERT_EQ(status, 0) << out;
    const nlohmann::json j = read_json(json);
    EXPECT_EQ(j["study"]["state_events"].get<bool>(), events);
    EXPECT_NE(out.find(events ? "state events: on" : "state events: off"), std::string::npos) << out;
    const auto& pushed = j["runs"][1];
    ASSERT_FALSE(pushed["push"].is_null());
    EXPECT_EQ(pushed["left_tracking"].get<bool>(), events) << out;  // measured: unpinned with events, tracking without
    EXPECT_EQ(pushed["knockdowns"].get<int>(), events ? 1 : 0) << out;
  }
}

TEST(PushStudy, BadOptionsAreRefusedNamingTheOption) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path dir = test::scratch_dir("push_study_bad");
  const std::string clip = (test::shared_dir() / "mocap/cmu/02_01.bvh").string();
  const std::string cli = std::string(PDTRACK_CLI) + " stress " + clip + " ";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--pushes 2 --root-modes full,stiff", "--root-modes: unknown root mode 'stiff'"},
      {"--pushes 2 --root-modes full,full", "--root-modes: 'full' given twice"},
      {"--pushes 2 --push-min 50 --push-max 10", "--push-max: less than --push-min"},
      {"--pushes 2 --push-min -1", "--push-min: expected a positive number"},
      {"--pushes 2 --band-deg 0", "--band-deg: expected a positive number"},
      {"--pushes 2 --getup-dir " + (dir / "nowhere").string(), "--getup-dir: "},
      {"--pushes 2 --garbage 0.1", "--garbage: not with --pushes"},
      {"--root-modes full", "--root-modes: only with --pushes"},
      {"--pushes 2 --scales 1.0,1.1", "--scales: the push study runs one scale"},
      {"--no-state-events", "--no-state-events: only with --pushes"},
  };
  for (const auto& [args, message] : cases) {
    int status = 0;
    const std::string out = test::run_command(cli + args, status);
    EXPECT_NE(status, 0) << args;
    EXPECT_NE(out.find(message), std::string::npos) << args << "\n" << out;
  }
}

}  // namespace
}  // namespace pdtrack
#endif
