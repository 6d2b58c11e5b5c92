// `pdtrack eval --contact`: contact mode beside the paper's isolated tables,
// on every shared clip at both scales.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <tuple>

#include "pdtrack/human.hpp"
#include "pdtrack/tracked_motion.hpp"
#include "test_support.hpp"

#ifdef PDTRACK_CLI
namespace pdtrack {
namespace {
namespace fs = std::filesystem;

std::string run_cli(const std::string& args, int& status) {
  return test::run_command(std::string(PDTRACK_CLI) + " " + args, status);
}

// The divergence counts of the "Timing:" lines, in order (isolated, then contact).
std::vector<int> divergence_counts(const std::string& out) {
  std::vector<int> counts;
  const std::regex line("divergence events: ([0-9]+)");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), line); it != std::sregex_iterator(); ++it)
    counts.push_back(std::stoi((*it)[1]));
  return counts;
}

// The ticks at the angular speed limit of the "Timing:" lines, in order.
std::vector<long long> clamped_counts(const std::string& out) {
  std::vector<long long> counts;
  const std::regex line("ticks at the angular speed limit: ([0-9]+)");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), line); it != std::sregex_iterator(); ++it)
    counts.push_back(std::stoll((*it)[1]));
  return counts;
}

// `eval CLIPS --contact-aware --lowpass` (x1.0, Local, World, Linear
// Compensation, the defaults): per method the aware residual (% of body
// weight) and the aware over the unaware mean angular error, printed; the
// JSON and the text for the callers' own checks.
struct AwareRun {
  nlohmann::json json;
  std::string out;
  std::vector<std::pair<double, double>> residual_ratio;  // per method, in order
};
AwareRun run_aware(const std::string& clips, const std::string& json_name) {
  const fs::path json = fs::path(PDTRACK_BINARY_DIR) / json_name;
  int status = 0;
  AwareRun r;
  r.out = run_cli("eval " + clips + " --contact-aware --lowpass --methods local,world,lincomp --scales 1.0 --force --json " +
                      json.string() + " 2>&1",
                  status);
  EXPECT_EQ(status, 0) << r.out;
  if (status != 0) return r;
  std::ifstream in(json);
  r.json = nlohmann::json::parse(in);
  const auto& unaware = r.json["contact_mode"]["results"];
  const auto& aware = r.json["contact_aware"]["results"];
  for (size_t k = 0; k < aware.size(); ++k) {
    const double residual = aware[k]["contact"]["residual_root_force_mean_pct_bw"].get<double>();
    const double ratio =
        aware[k]["all"]["mean_angular_deg"].get<double>() / unaware[k]["all"]["mean_angular_deg"].get<double>();
    std::printf("%s: residual %.1f%% of body weight, tracking %.2fx the unaware controller's\n",
                aware[k]["method"].get<std::string>().c_str(), residual, ratio);
    r.residual_ratio.emplace_back(residual, ratio);
  }
  return r;
}

// --max-angular-speed reaches every run's tracker and the JSON: CMU 88_06
// (a dance) turns a body faster than 30 rad/s (measured: 21 ticks isolated,
// 27 in contact mode) and never reaches the default 157.
TEST(ContactEval, TheAngularSpeedLimitOptionReachesTheTrackers) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path json = fs::path(PDTRACK_BINARY_DIR) / "test_contact_eval_max_angular.json";
  const std::string clip = (test::shared_dir() / "mocap/cmu/88_06.bvh").string();
  for (const double limit : {157.0, 30.0}) {
    int status = 0;
    const std::string out = run_cli("eval " + clip + " --contact --methods local --scales 1.0 --max-angular-speed " +
                                        std::to_string(limit) + " --force --json " + json.string() + " 2>&1",
                                    status);
    ASSERT_EQ(status, 0) << out;
    const std::vector<long long> counts = clamped_counts(out);
    ASSERT_EQ(counts.size(), 2u) << out;
    for (const long long n : counts) {
      if (limit == 157.0) EXPECT_EQ(n, 0) << out;
      else EXPECT_GT(n, 10) << out;
    }
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["contact_mode"]["config"]["max_angular_speed_rad_s"].get<double>(), limit);
  }
}

// The walk (CMU 02_01, low-passed, x1.0) under `flags` and `option` at
// each of `values`: per value the ticks with a planned contact of each
// method (Local, World, Linear Compensation), the JSON's contact-aware
// config checked to echo the value under `key`.
std::array<std::vector<long long>, 2> planned_ticks_on_the_walk(const std::string& flags, const std::string& option,
                                                                const std::string& key, std::array<double, 2> values) {
  const std::string clip = (test::shared_dir() / "mocap/cmu/02_01.bvh").string();
  const fs::path json = fs::path(PDTRACK_BINARY_DIR) / "test_contact_eval_plan_rules.json";
  std::array<std::vector<long long>, 2> planned;
  for (size_t i = 0; i < 2; ++i) {
    int status = 0;
    const std::string out = run_cli("eval " + clip + " --contact-aware --lowpass --methods local,world,lincomp --scales 1.0 " +
                                        flags + " " + option + " " + std::to_string(values[i]) + " --force --json " +
                                        json.string() + " 2>&1",
                                    status);
    EXPECT_EQ(status, 0) << out;
    if (status != 0) return {};
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["contact_aware"]["config"][key].get<double>(), values[i]) << key;
    for (const auto& r : j["contact_aware"]["results"]) planned[i].push_back(r["contact"]["planned_ticks"].get<long long>());
    EXPECT_EQ(planned[i].size(), 3u);
    if (planned[i].size() != 3u) return {};
  }
  return planned;
}

// --max-sole-tilt reaches the contact-aware plan: on the walk (the solver
// converged) a sole planned while within 15 deg of the ground rather than 5
// is planned on more ticks under every method (measured: Local 170 -> 218
// of 275, World 148 -> 186, Linear Compensation 146 -> 174;
// docs/contact-control.md, "The flat-sole rule").
TEST(ContactEval, TheSoleTiltOptionReachesTheContactAwarePlan) {
  PDTRACK_REQUIRE_SHARED();
  const auto planned = planned_ticks_on_the_walk("--solver-iterations 100", "--max-sole-tilt", "max_sole_tilt_deg", {5.0, 15.0});
  ASSERT_EQ(planned[1].size(), 3u);
  for (size_t m = 0; m < 3; ++m) EXPECT_GT(planned[1][m], planned[0][m]) << m;
  EXPECT_GT(planned[1][0], 1.2 * static_cast<double>(planned[0][0]));  // Local: 1.28x
}

// --still-speed reaches it too: on the walk with the flat-sole rule at
// 15 deg (Bullet's 10 iterations), a sole planned however fast its centre
// moves (1000 m/s) rather than below 0.3 m/s is planned on more ticks
// under every method (measured: Local 222 -> 249 of 275, World 176 -> 250,
// Linear Compensation 168 -> 246: the landing and the pushing-off feet;
// docs/contact-control.md, "The stillness rule").
TEST(ContactEval, TheStillnessOptionReachesTheContactAwarePlan) {
  PDTRACK_REQUIRE_SHARED();
  const auto planned = planned_ticks_on_the_walk("--max-sole-tilt 15", "--still-speed", "still_m_s", {0.3, 1000.0});
  ASSERT_EQ(planned[1].size(), 3u);
  for (size_t m = 0; m < 3; ++m) EXPECT_GT(planned[1][m], planned[0][m]) << m;
  for (size_t m = 1; m < 3; ++m) EXPECT_GT(planned[1][m], 1.3 * static_cast<double>(planned[0][m])) << m;  // 1.42x, 1.46x
}

// --plant-feet reaches the motion the trackers follow and the JSON: on the
// walk the contact-unaware controller tracks the cleaned motion, its feet no
// longer pushed into the floor by their own capture, at 0.86 deg (Local)
// rather than 1.13 (docs/contact-control.md, "Planted feet"); the report
// of the clean-up lands in the contact models.
TEST(ContactEval, ThePlantFeetOptionReachesTheTrackedMotion) {
  PDTRACK_REQUIRE_SHARED();
  const std::string clip = (test::shared_dir() / "mocap/cmu/02_01.bvh").string();
  const fs::path json = fs::path(PDTRACK_BINARY_DIR) / "test_contact_eval_plant_feet.json";
  double angular_deg[2] = {0.0, 0.0};
  for (const bool plant : {false, true}) {
    int status = 0;
    const std::string out = run_cli("eval " + clip + " --contact --lowpass --methods local --scales 1.0" +
                                        (plant ? " --plant-feet" : "") + " --force --json " + json.string() + " 2>&1",
                                    status);
    ASSERT_EQ(status, 0) << out;
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["contact_mode"]["config"]["plant_feet"].get<bool>(), plant);
    const nlohmann::json& model = j["contact_mode"]["contact_models"][0];
    EXPECT_EQ(model.contains("feet_planted"), plant);
    EXPECT_EQ(out.find("feet planted: ") != std::string::npos, plant) << out;
    if (plant) {
      EXPECT_EQ(model["feet_planted"]["stances"], nlohmann::json({2, 3}));
      EXPECT_NEAR(model["feet_planted"]["mean_change_deg"].get<double>(), 0.42, 0.05);  // measured 0.42
    }
    angular_deg[plant] = j["contact_mode"]["results"][0]["all"]["mean_angular_deg"].get<double>();
  }
  EXPECT_GT(angular_deg[0], 1.05);  // measured 1.13
  EXPECT_LT(angular_deg[1], 0.95);  // measured 0.86
}

// The walk (CMU 02_01, low-passed) with the product's defaults (Bullet's 10
// solver iterations, the 5 deg flat-sole rule): the feet carry about half
// the weight, and every method tracks within 1.3x of the contact-unaware
// controller on the same floor (the tracking goal). Measured:
// residual 45.4 / 60.8 / 59.8% of body weight, ratio 1.12 / 1.13 / 1.23
// (Local, World, Linear Compensation). Planning at the contact points as
// the last collision detection left them, before the step moved the feet
// (ContactPointPose::as_detected), and at points up to 1 mm off the ground
// (ContactControl::touching_m at solve_within_m) gave 67-69% at 1.33-2.34x
// (docs/contact-control.md, "Which contacts").
TEST(ContactEval, TheWalksFeetCarryItAtTheUnawareControllersTracking) {
  PDTRACK_REQUIRE_SHARED();
  const AwareRun r = run_aware((test::shared_dir() / "mocap/cmu/02_01.bvh").string(), "test_contact_eval_walk.json");
  ASSERT_EQ(r.residual_ratio.size(), 3u) << r.out;
  for (const auto& [residual, ratio] : r.residual_ratio) {
    EXPECT_LT(residual, 62.0);
    EXPECT_LT(ratio, 1.3);
  }
  const nlohmann::json& j = r.json;
  const std::string& out = r.out;
  // Beside them, what the capture itself asks of the root with forces at its
  // own soles' corners within the plan's desired_contact_m of the floor
  // (tracker/capture_residual.hpp): measured 0.96% of body weight, 6.5 N m.
  const auto& capture = j["contact_aware"]["capture_residual"];
  EXPECT_EQ(capture["within_m"].get<double>(), ContactControl{}.desired_contact_m);
  EXPECT_NEAR(capture["residual_root_force_mean_pct_bw"].get<double>(), 0.96, 0.2);
  EXPECT_NEAR(capture["residual_root_moment_mean_nm"].get<double>(), 6.5, 1.0);
  EXPECT_EQ(capture["frames_without_contact"].get<int>(), 0);
  EXPECT_NE(out.find("The capture's own residual"), std::string::npos) << out;
}

// The 8 CMU clips (low-passed, the defaults): every method tracks within
// 1.3x of the contact-unaware controller on the same floor (the issue's
// goal). Measured: residual 65.0 / 65.7 / 72.3% of body weight, ratio
// 1.10 / 1.07 / 1.08 (Local, World, Linear Compensation). Before the plan
// kept to the points Bullet's coming refresh keeps and to forces the
// ground cannot refuse, a foot the ground refused turned over on five of
// the clips: 69.4 / 75.7 / 75.8% at 1.49 / 1.61 / 1.42x
// (docs/contact-control.md, "Forces the ground cannot refuse").
TEST(ContactEval, OnTheCmuClipsEveryMethodTracksWithin13xOfTheUnawareController) {
  PDTRACK_REQUIRE_SHARED();
  const AwareRun r = run_aware((test::shared_dir() / "mocap/cmu").string(), "test_contact_eval_cmu_aware.json");
  ASSERT_EQ(r.residual_ratio.size(), 3u) << r.out;
  const double residual_below[3] = {67.0, 68.0, 74.5};
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_LT(r.residual_ratio[k].first, residual_below[k]) << k;
    EXPECT_LT(r.residual_ratio[k].second, 1.3) << k;
  }
  for (const int n : divergence_counts(r.out)) EXPECT_EQ(n, 0) << r.out;
  EXPECT_EQ(r.json["contact_aware"]["config"]["min_sink_fraction"].get<double>(), ContactControl{}.min_sink_fraction);
}

TEST(ContactEval, EverySharedClipTracksOnTheGroundAtBothScalesWithoutDivergence) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path json = fs::path(PDTRACK_BINARY_DIR) / "test_contact_eval_all.json";
  int status = 0;
  const std::string out = run_cli("eval " + (test::shared_dir() / "mocap/cmu").string() + " " +
                                      (test::shared_dir() / "mocap/deepmimic").string() +
                                      " --contact --force --json " + json.string() + " 2>&1",
                                  status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_EQ(divergence_counts(out), (std::vector<int>{0, 0})) << out;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.contains("contact_mode"));
  const auto& results = j["contact_mode"]["results"];
  ASSERT_EQ(results.size(), 6u);  // three methods, two scales
  for (const auto& r : results) {
    const auto& c = r["contact"];
    EXPECT_EQ(c["ticks"], r["steps"]);
    EXPECT_GT(c["foot_contact_ticks"].get<long long>(), 0);
    // Measured: 0.05 cm mean at x1.0, 0.15-0.22 at x1.1; the feet stand on the ground.
    EXPECT_LT(c["foot_penetration_mean_cm"].get<double>(), r["scale"].get<double>() == 1.0 ? 0.2 : 0.5);
    // The contact-unaware controller's root carries the whole weight: about 100% on average.
    EXPECT_GT(c["residual_root_force_mean_pct_bw"].get<double>(), 90.0);
  }
}

// The contact-aware controller on every shared clip at both scales, each
// method: it never diverges, and its root does less than the paper's
// (measured at x1.0 on CMU: 69-76% of body weight against 104%).
TEST(ContactEval, TheContactAwareControllerNeverDivergesAndLeavesLessToTheRoot) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path json = fs::path(PDTRACK_BINARY_DIR) / "test_contact_eval_aware.json";
  int status = 0;
  const std::string out = run_cli("eval " + (test::shared_dir() / "mocap/cmu").string() + " " +
                                      (test::shared_dir() / "mocap/deepmimic").string() +
                                      " --contact-aware --lowpass --methods local,world,lincomp,ffcomp --force --json " +
                                      json.string() + " 2>&1",
                                  status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_EQ(divergence_counts(out), (std::vector<int>{0, 0, 0})) << out;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& unaware = j["contact_mode"]["results"];
  const auto& aware = j["contact_aware"]["results"];
  ASSERT_EQ(aware.size(), 8u);  // four methods, two scales
  ASSERT_EQ(unaware.size(), aware.size());
  for (size_t k = 0; k < aware.size(); ++k) {
    ASSERT_EQ(aware[k]["method"], unaware[k]["method"]);
    ASSERT_EQ(aware[k]["scale"], unaware[k]["scale"]);
    const auto& c = aware[k]["contact"];
    EXPECT_GT(c["ground_force_planned_mean_n"].get<double>(), 0.0);
    if (aware[k]["scale"].get<double>() == 1.0) {
      EXPECT_LT(c["residual_root_force_mean_pct_bw"].get<double>(),
                unaware[k]["contact"]["residual_root_force_mean_pct_bw"].get<double>() - 1.0)
          << aware[k]["method"];
    }
  }
}

// Contact mode is an addition: the isolated tables printed beside it are
// the paper's, digit for digit.
TEST(ContactEval, TheIsolatedTablesAreUnchangedBesideContactMode) {
  int status = 0;
  const std::string plain = run_cli("eval --methods local,world --scales 1.0 --end 4 2>/dev/null", status);
  ASSERT_EQ(status, 0);
  const std::string both = run_cli("eval --methods local,world --scales 1.0 --end 4 --contact 2>/dev/null", status);
  ASSERT_EQ(status, 0);
  const auto cut = [](const std::string& s) { return s.substr(0, s.find("Timing:")); };
  EXPECT_EQ(cut(plain), cut(both));
  EXPECT_NE(both.find("## Contact mode"), std::string::npos);
  EXPECT_NE(both.find("| World Space | "), std::string::npos);
}

// The floors and self-collision verdicts of every scale, in the text and in
// the JSON, are the prepared motions' own: the rest-pose overlaps and the
// pairs the clip penetrates, at x1.0 and at x1.1.
TEST(ContactEval, PrintsAndWritesTheFloorAndThePairVerdictsOfEveryScale) {
  const fs::path json = fs::path(PDTRACK_BINARY_DIR) / "test_contact_eval_models.json";
  int status = 0;
  const std::string out = run_cli("eval " + default_motion_file().string() +
                                      " --methods local --scales 1.0,1.1 --end 4 --contact --force --json " +
                                      json.string() + " 2>/dev/null",
                                  status);
  ASSERT_EQ(status, 0) << out;
  std::ifstream in(json);
  const nlohmann::json models = nlohmann::json::parse(in)["contact_mode"]["contact_models"];
  ASSERT_EQ(models.size(), 2u);
  MotionOptions mo;
  mo.end_s = 4.0;
  const RetargetedMotion motion = load_motion(default_motion_file(), mo);
  std::set<std::string> rest_lists;
  for (size_t s = 0; s < 2; ++s) {
    const double scale = s == 0 ? 1.0 : 1.1;
    TrackedMotionOptions options;
    options.scale = scale;
    options.contact.enabled = true;
    const TrackedMotion prepared(motion, options);
    const nlohmann::json& m = models[s];
    EXPECT_EQ(m["scale"].get<double>(), scale);
    EXPECT_EQ(m["floor"]["offset_m"].get<double>(), prepared.floor().offset_m);
    EXPECT_EQ(m["floor"]["fitted"].get<bool>(), prepared.floor().fitted);
    // Every pair that does not collide, with its rule; the text lists the
    // rest-pose overlaps and the clip's own penetrations of this scale.
    std::set<std::tuple<std::string, std::string, std::string>> expected, written;
    std::string rest, own;
    int colliding = 0;
    for (const PairVerdict& v : prepared.self_collision_pairs()) {
      const std::string a(human_body_name(v.body_a)), b(human_body_name(v.body_b));
      if (v.collides()) {
        ++colliding;
        continue;
      }
      const char* rule = v.rule == PairRule::parent_child     ? "parent_child"
                         : v.rule == PairRule::rest_overlap   ? "rest_overlap"
                         : v.rule == PairRule::desired_motion ? "desired_motion"
                                                              : "other";
      expected.insert({a, b, rule});
      if (v.rule == PairRule::rest_overlap) rest += (rest.empty() ? "" : ", ") + a + "-" + b;
      if (v.rule == PairRule::desired_motion && own.empty()) own = a + "-" + b + " (";  // the first, with its scan
    }
    for (const auto& p : m["pairs_not_colliding"])
      written.insert({p["body_a"].get<std::string>(), p["body_b"].get<std::string>(), p["rule"].get<std::string>()});
    EXPECT_EQ(written, expected) << scale;
    EXPECT_EQ(m["colliding_pairs"].get<int>(), colliding);
    ASSERT_FALSE(rest.empty()) << "no rest-pose overlap at x" << scale;
    rest_lists.insert(rest);
    char header[96];
    std::snprintf(header, sizeof header, "Floors and self-collision (contact mode, scale %.1f):\n", scale);
    const size_t at = out.find(header);
    ASSERT_NE(at, std::string::npos) << out;
    const std::string line = out.substr(at + std::strlen(header), out.find('\n', at + std::strlen(header)) - at - std::strlen(header));
    EXPECT_NE(line.find(prepared.floor().describe()), std::string::npos) << line;
    EXPECT_NE(line.find(std::to_string(colliding) + " pairs collide"), std::string::npos) << line;
    EXPECT_NE(line.find("off in the rest pose: " + rest + ";"), std::string::npos) << line;
    if (own.empty())
      EXPECT_NE(line.find("off for its own motion: none"), std::string::npos) << line;
    else
      EXPECT_NE(line.find("off for its own motion: " + own), std::string::npos) << line;
  }
}

}  // namespace
}  // namespace pdtrack
#endif
