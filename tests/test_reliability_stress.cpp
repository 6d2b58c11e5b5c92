// `pdtrack stress`, short: two real clips at 2x speed, a 500 N push
// on the thorax, 1% garbage frames, both; no non-finite value anywhere, the
// guard catches the corrupt frames, every disturbance recovers. The full run
// over ../shared/mocap is tools/stress.sh (docs/reliability.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "test_support.hpp"

#ifdef PDTRACK_CLI
namespace pdtrack {
namespace {
namespace fs = std::filesystem;

TEST(Stress, TwoClipsAtTwiceTheSpeedPushedAndCorruptedRecoverWithoutANonFiniteValue) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path dir = fs::path(PDTRACK_BINARY_DIR) / "test_reliability_stress";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path json = dir / "stress.json";
  // 135_04's first 4 s at 2x hold 8 frames of garbage; the DeepMimic kick is 1.4 s.
  int status = -1;
  const std::string out = test::run_command(
      std::string(PDTRACK_CLI) + " stress " + (test::shared_dir() / "mocap/cmu/135_04.bvh").string() + " " +
          (test::shared_dir() / "mocap/deepmimic/humanoid3d_kick.txt").string() + " --max-seconds 4 --garbage 0.02 --json " +
          json.string() + " --threads 2",
      status);
  ASSERT_EQ(status, 0) << out;
  std::ifstream in(json);
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["rows"].size(), 2u * 3u * 3u);  // clips x methods x disturbances
  int held = 0;
  for (const auto& r : j["rows"]) {
    const std::string what = r["clip"].get<std::string>() + " " + r["method"].get<std::string>() + " " +
                             r["disturbance"].get<std::string>();
    EXPECT_EQ(r["nonfinite_values"].get<long long>(), 0) << what;
    EXPECT_EQ(r["intervals_not_recovered"].get<int>(), 0) << what;
    EXPECT_GE(r["intervals_recovered"].get<int>(), 1) << what;
    EXPECT_LT(r["worst_recovery_s"].get<double>(), 1.0) << what;
    const std::string d = r["disturbance"];
    if (d == "push") {
      EXPECT_EQ(r["divergence_events"].get<int>(), 0) << what;  // a 500 N push is no divergence
      EXPECT_GT(r["max_linear_cm"].get<double>(), 0.0) << what;
    } else {
      held += r["held_targets"].get<int>();
    }
  }
  EXPECT_GT(held, 0);  // NaN, inf and 1e300 frames were caught as targets
}

}  // namespace
}  // namespace pdtrack
#endif
