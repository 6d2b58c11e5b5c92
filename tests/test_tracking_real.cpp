// Closed loop on real motion capture: every method tracks a
// retargeted CMU clip at original dimensions without diverging, and recovers
// from a 20-degree offset at a shoulder.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "pdtrack/tracker.hpp"
#include "control/tracking_metrics.hpp"
#include "test_support.hpp"
#include "math/rotation.hpp"
#include "control/trajectory.hpp"

namespace pdtrack {
namespace {

RetargetedMotion walk() {
  MotionOptions o;
  o.start_s = 0.1;  // past the converter's T-pose frame 0
  return load_motion(test::shared_dir() / "mocap/cmu/02_01.bvh", o);
}

class RealClip : public ::testing::TestWithParam<ErrorMethod> {};

TEST_P(RealClip, TracksTheWholeClipWithBoundedError) {
  PDTRACK_REQUIRE_SHARED();
  PhysicsWorld world;
  TrackerOptions options;
  options.settings.error.method = GetParam();
  Tracker tracker(world, walk(), options);
  std::vector<BodyPose> poses(18);
  std::vector<double> ang(18), lin(18);
  TrackingStats stats;
  while (!tracker.finished()) {
    world.step();
    tracker.read_poses(poses);
    body_errors(tracker.trajectory().sample(tracker.frame()).poses, poses, ang, lin);
    accumulate(tracker.simulated_model(), ang, lin, stats);
  }
  std::printf("%s: mean %.2f deg %.2f cm, max %.2f deg %.2f cm over %lld samples\n",
              std::string(to_string(GetParam())).c_str(), stats.all.mean_angular_deg(), stats.all.mean_linear_cm(),
              stats.all.max_angular_deg, stats.all.max_linear_cm, stats.all.n);
  EXPECT_EQ(tracker.status().divergence_events, 0);
  EXPECT_TRUE(std::isfinite(stats.all.sum_angular_deg) && std::isfinite(stats.all.sum_linear_cm));
  // About twice what each method measures (0.86-0.92 deg and 0.32-0.34 cm
  // mean, 5.7-5.8 deg and 2.4-2.6 cm max); what tells the methods apart is
  // test_headline_results.cpp's.
  EXPECT_LT(stats.all.mean_angular_deg(), 1.8);
  EXPECT_LT(stats.all.mean_linear_cm(), 0.7);
  EXPECT_LT(stats.all.max_linear_cm, 5.0);
  EXPECT_LT(stats.all.max_angular_deg, 12.0);
}

TEST_P(RealClip, ConvergesBackFromATwentyDegreeShoulderOffset) {
  PDTRACK_REQUIRE_SHARED();
  const RetargetedMotion motion = walk();
  TrackerOptions options;
  options.settings.error.method = GetParam();
  // The same run twice: unperturbed, and with the right shoulder joint
  // turned 20 degrees off at the start.
  double error_deg[2][3] = {};  // at 0.0 s, 0.5 s, 1.0 s
  for (int perturbed = 0; perturbed < 2; ++perturbed) {
    PhysicsWorld world;
    Tracker tracker(world, motion, options);
    if (perturbed) {
      State s = tracker.trajectory().state(0);
      s.rotation[right_upper_arm] =
          s.rotation[right_upper_arm] * quat_from_rotation_vector(Vec3(20.0 * std::numbers::pi / 180, 0, 0));
      tracker.character().set_state(s);
    }
    std::vector<BodyPose> poses(18);
    for (int k = 0; k <= 100; ++k) {
      if (k % 50 == 0) {
        tracker.read_poses(poses);
        const auto desired = tracker.trajectory().sample(tracker.frame()).poses;
        error_deg[perturbed][k / 50] = angle_between_rad(desired[right_upper_arm].world_from_body,
                                                         poses[right_upper_arm].world_from_body) * 180 / std::numbers::pi;
      }
      world.step();
    }
    EXPECT_EQ(tracker.status().divergence_events, 0);
  }
  std::printf("%s: right upper arm error %.2f -> %.2f -> %.2f deg (unperturbed %.2f, %.2f, %.2f)\n",
              std::string(to_string(GetParam())).c_str(), error_deg[1][0], error_deg[1][1], error_deg[1][2],
              error_deg[0][0], error_deg[0][1], error_deg[0][2]);
  EXPECT_NEAR(error_deg[1][0], 20.0, 1.0);
  // Critically damped at sqrt(200) = 14.1/s: (1 + 7.1) exp(-7.1) ~ 0.7% left after 0.5 s.
  EXPECT_LT(std::abs(error_deg[1][1] - error_deg[0][1]), 1.0);
  EXPECT_LT(std::abs(error_deg[1][2] - error_deg[0][2]), 0.2);
}

INSTANTIATE_TEST_SUITE_P(Methods, RealClip,
                         ::testing::Values(ErrorMethod::local, ErrorMethod::world, ErrorMethod::linear_compensation),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace pdtrack
