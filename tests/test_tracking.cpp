// Computed-torque tracking (eq. 11 with our RNEA, through Bullet) on synthetic
// joint-space motion: it stays on a smooth trajectory of all 57 DOF, tracks
// exactly with aligned differences, decays an offset as a critically damped
// system, takes live setting changes, and each error method tracks at both
// scales without diverging.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "pdtrack/tracker.hpp"
#include "synthetic_motion.hpp"
#include "math/rotation.hpp"
#include "control/trajectory.hpp"

namespace pdtrack {
namespace {

// Largest joint rotation error (rad) and root position error (m) between the
// simulated state and the desired frame.
struct JointSpaceError {
  double rotation_rad = 0, root_m = 0;
};
JointSpaceError joint_space_error(Tracker& tracker) {
  State s;
  tracker.character().read_state(s);
  const State& d = tracker.trajectory().state(tracker.frame());
  JointSpaceError e;
  for (size_t i = 0; i < s.rotation.size(); ++i)
    e.rotation_rad = std::max(e.rotation_rad, angle_between_rad(s.rotation[i], d.rotation[i]));
  e.root_m = glm::length(s.root_position_world_m - d.root_position_world_m);
  return e;
}

// The largest joint-space error over `ticks` steps of the world.
JointSpaceError worst_error_over(PhysicsWorld& world, Tracker& tracker, int ticks) {
  JointSpaceError worst;
  for (int k = 0; k < ticks; ++k) {
    world.step();
    const JointSpaceError e = joint_space_error(tracker);
    worst.rotation_rad = std::max(worst.rotation_rad, e.rotation_rad);
    worst.root_m = std::max(worst.root_m, e.root_m);
  }
  return worst;
}

TEST(Tracking, ComputedTorqueStaysOnASmoothTrajectoryOfAll57Dof) {
  PhysicsWorld world;
  TrackerOptions options;  // Local error = joint-space PD; kp = 200, kv = 2 sqrt(kp)
  Tracker tracker(world, test::synthetic_motion(10.0), options);
  const JointSpaceError worst = worst_error_over(world, tracker, 1000);
  std::printf("10 s at 100 Hz: max joint error %.3g rad, max root error %.3g m\n", worst.rotation_rad, worst.root_m);
  EXPECT_EQ(tracker.status().divergence_events, 0);
  // The paper's forward differences lead the target by half a tick and the
  // backward-differenced measurement lags by another half: for swings of
  // 0.5 rad at up to 1.2 Hz the steady error is ~ (kv h thetaddot_max)/kp ~ 0.02-0.03 rad.
  EXPECT_LT(worst.rotation_rad, 0.05);  // 0.031 measured
  EXPECT_LT(worst.root_m, 0.0015);      // 0.6 mm measured
}

// With differences aligned to Bullet's semi-implicit Euler step and the
// simulator's velocities, an exact model tracks to round-off: the whole chain
// (kinematics, RNEA, coordinates, the adapter) is consistent.
TEST(Tracking, AlignedDifferencesTrackExactly) {
  PhysicsWorld world;
  TrackerOptions options;
  options.motion.differences = Differences::aligned;
  options.settings.velocity = VelocitySource::simulator;
  Tracker tracker(world, test::synthetic_motion(10.0), options);
  const JointSpaceError worst = worst_error_over(world, tracker, 998);
  std::printf("aligned: max joint error %.3g rad, max root error %.3g m\n", worst.rotation_rad, worst.root_m);
  EXPECT_LT(worst.rotation_rad, 1e-9);
  // Bullet integrates the base's centre of mass, not the root origin whose
  // acceleration we command: a sub-millimetre discretisation residual (0.24 mm measured).
  EXPECT_LT(worst.root_m, 5e-4);
}

// From a still pose with one joint displaced, the error decays as the
// critically damped e(t) = e0 (1 + w t) exp(-w t), w = sqrt(kp).
TEST(Tracking, InitialOffsetDecaysLikeACriticallyDampedSystem) {
  PhysicsWorld world;
  TrackerOptions options;
  options.settings.velocity = VelocitySource::simulator;  // the continuous-time law, without the difference's lag
  Tracker tracker(world, test::still_motion(3.0), options);
  State s = tracker.trajectory().state(0);
  const int joint = 9;  // right upper arm
  const double e0 = 0.2;
  s.rotation[joint] = s.rotation[joint] * quat_from_rotation_vector(Vec3(e0, 0, 0));
  tracker.character().set_state(s);
  const double w = std::sqrt(options.settings.gains.kp);
  double worst = 0;
  for (int k = 1; k <= 150; ++k) {
    world.step();
    State now;
    tracker.character().read_state(now);
    const double e = angle_between_rad(now.rotation[joint], tracker.trajectory().state(0).rotation[joint]);
    const double t = k * world.tick_s();
    const double expected = e0 * (1 + w * t) * std::exp(-w * t);
    worst = std::max(worst, std::abs(e - expected));
  }
  std::printf("max |e(t) - e0 (1 + wt) exp(-wt)| = %.3g rad (e0 = %.2f)\n", worst, e0);
  EXPECT_LT(worst, 0.05 * e0);
}

// Method, beta, reference frame and gains change between two ticks without a
// reset: the clip time runs on and the tracking stays bounded.
TEST(Tracking, SettingsChangeLiveWithoutAReset) {
  PhysicsWorld world;
  Tracker tracker(world, test::synthetic_motion(4.0), TrackerOptions{});
  std::vector<BodyPose> poses(18);
  double worst_cm = 0;
  for (int k = 0; k < 300; ++k) {
    if (k == 60) tracker.set_method(ErrorMethod::world);
    if (k == 120) tracker.set_reference(ReferenceFrame::root);
    if (k == 180) {
      tracker.set_method(ErrorMethod::linear_compensation);
      tracker.set_beta(0.5);
    }
    if (k == 240) {
      Gains g = Gains::critically_damped(400);
      g.kp_per_body.assign(18, -1.0);
      g.kp_per_body[head] = 100;  // a per-body override
      tracker.set_gains(g);
    }
    const int before = tracker.frame();
    world.step();
    EXPECT_EQ(tracker.frame(), before + 1);
    tracker.read_poses(poses);
    const auto desired = tracker.trajectory().sample(tracker.frame()).poses;
    for (size_t i = 0; i < poses.size(); ++i)
      worst_cm = std::max(worst_cm, 100 * glm::length(poses[i].origin_world_m - desired[i].origin_world_m));
  }
  EXPECT_EQ(tracker.settings().error.method, ErrorMethod::linear_compensation);
  EXPECT_EQ(tracker.settings().error.beta, 0.5);
  EXPECT_EQ(tracker.settings().gains.kp_of(head), 100);
  EXPECT_EQ(tracker.status().divergence_events, 0);
  EXPECT_LT(worst_cm, 5.0);
  EXPECT_THROW(tracker.set_beta(1.5), std::invalid_argument);
}

// A gain that is not a number (`pdtrack eval --kp nan` passed CLI11's check)
// makes every torque NaN, and the guard then resets the character every
// tick: a run that completes with nothing tracked. Refused by name, and the
// gains in force stay.
TEST(Tracking, BadGainsAreRefusedAndKeepTheOldOnes) {
  PhysicsWorld world;
  Tracker tracker(world, test::synthetic_motion(1.0), TrackerOptions{});
  const double kp = tracker.settings().gains.kp;
  auto refused = [&](auto change) {
    Gains g = tracker.settings().gains;
    change(g);
    try {
      tracker.set_gains(g);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("gains kp and kv"), std::string::npos) << e.what();
    }
    EXPECT_EQ(tracker.settings().gains.kp, kp);
    EXPECT_TRUE(tracker.settings().gains.kp_per_body.empty());
  };
  refused([](Gains& g) { g = Gains::critically_damped(std::nan("")); });
  refused([](Gains& g) { g.kp = -1.0; });
  refused([](Gains& g) { g.kv = std::numeric_limits<double>::infinity(); });
  refused([](Gains& g) { g.kp_per_body.assign(18, std::nan("")); });
  refused([](Gains& g) { g.kv_per_body.assign(18, -std::numeric_limits<double>::infinity()); });
  // Zero is a gain (no feedback), a negative override the default.
  Gains zero = Gains::critically_damped(0.0);
  zero.kp_per_body.assign(18, -1.0);
  EXPECT_NO_THROW(tracker.set_gains(zero));
  // The same for a per-body torque limit (negative: the global one).
  TrackerSettings limited = tracker.settings();
  limited.torque_limit_per_body.assign(18, -1.0);
  limited.torque_limit_per_body[head] = std::nan("");
  EXPECT_THROW(tracker.set_settings(limited), std::invalid_argument);
  EXPECT_TRUE(tracker.settings().torque_limit_per_body.empty());
}

class EveryMethod : public ::testing::TestWithParam<ErrorMethod> {};

TEST_P(EveryMethod, TracksSyntheticMotionWithoutDivergingAtBothScales) {
  for (double scale : {1.0, 1.1}) {
    PhysicsWorld world;
    TrackerOptions options;
    options.settings.error.method = GetParam();
    options.motion.scale = scale;
    Tracker tracker(world, test::synthetic_motion(5.0), options);
    std::vector<BodyPose> poses(18);
    double worst_cm = 0;
    while (!tracker.finished()) {
      world.step();
      tracker.read_poses(poses);
      const auto desired = tracker.trajectory().sample(tracker.frame()).poses;
      for (size_t i = 0; i < poses.size(); ++i)
        worst_cm = std::max(worst_cm, 100 * glm::length(poses[i].origin_world_m - desired[i].origin_world_m));
    }
    std::printf("%s scale %.1f: max linear error %.2f cm\n", std::string(to_string(GetParam())).c_str(), scale,
                worst_cm);
    EXPECT_EQ(tracker.status().divergence_events, 0);
    EXPECT_TRUE(std::isfinite(worst_cm));
    EXPECT_LT(worst_cm, scale == 1.0 ? 5.0 : 15.0);  // 2.8-3.2 cm and 8.3-8.7 cm measured
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, EveryMethod,
                         ::testing::Values(ErrorMethod::local, ErrorMethod::world, ErrorMethod::linear_compensation),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace pdtrack
