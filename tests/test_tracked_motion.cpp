// A TrackedMotion shared by many trackers (tracked_motion.hpp): the same
// numbers as one each, a clear error when the options disagree with it, and
// the end of a non-looping clip held at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "pdtrack/tracker.hpp"
#include "synthetic_motion.hpp"
#include "math/rotation.hpp"
#include "control/trajectory.hpp"

namespace pdtrack {
namespace {

// Every generalised coordinate and velocity of the character, as read from Bullet.
std::vector<double> snapshot(Tracker& tracker) {
  State s;
  tracker.character().read_state(s);
  std::vector<double> out(s.velocity);
  for (const Quat& q : s.rotation) out.insert(out.end(), {q.w, q.x, q.y, q.z});
  out.insert(out.end(), {s.root_position_world_m.x, s.root_position_world_m.y, s.root_position_world_m.z});
  return out;
}

TEST(TrackedMotion, SharedAndOwnMotionsGiveBitIdenticalCharacters) {
  const RetargetedMotion motion = test::synthetic_motion(3.0);
  TrackerOptions options;
  options.settings.error.method = ErrorMethod::linear_compensation;
  options.motion.scale = 1.1;
  options.motion.model_error_fraction = 0.1;

  // Four characters on one shared motion, from different frames, beside four
  // that each prepared their own; the two groups live in separate worlds.
  PhysicsWorld shared_world, own_world;
  const auto prepared = prepare_motion(motion, options.motion);
  std::vector<std::unique_ptr<Tracker>> shared, own;
  for (int k = 0; k < 4; ++k) {
    shared.push_back(std::make_unique<Tracker>(shared_world, prepared, options.settings));
    own.push_back(std::make_unique<Tracker>(own_world, motion, options));
    shared.back()->restart(37 * k);
    own.back()->restart(37 * k);
  }
  EXPECT_EQ(prepared.use_count(), 5);  // ours and the four trackers'
  EXPECT_EQ(&shared[0]->trajectory(), &shared[3]->trajectory());
  EXPECT_NE(&own[0]->trajectory(), &own[1]->trajectory());
  for (int tick = 0; tick < 200; ++tick) {
    shared_world.step();
    own_world.step();
  }
  for (size_t k = 0; k < shared.size(); ++k) {
    EXPECT_EQ(snapshot(*shared[k]), snapshot(*own[k])) << "character " << k;
    EXPECT_EQ(shared[k]->status().divergence_events, 0);
  }
}

// The world is the one source of gravity: a tracker that prepares its own
// motion takes the world's, and a shared motion made for another gravity is
// refused by name (it would track with the wrong weight).
TEST(TrackedMotion, AMotionPreparedForAnotherGravityIsRefused) {
  const RetargetedMotion motion = test::synthetic_motion(1.0);
  PhysicsWorld moon(0.01, Vec3(0.0, 0.0, -1.62));
  const auto earth_motion = prepare_motion(motion);
  try {
    Tracker tracker(moon, earth_motion);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the world's gravity (0, 0, -1.62) m/s^2 differs from the TrackedMotion's "
                                         "(0, 0, -9.81)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(Tracker(moon, std::shared_ptr<const TrackedMotion>{}), std::invalid_argument);
  Tracker own(moon, motion);
  EXPECT_EQ(own.simulated_model().gravity_world(), Vec3(0.0, 0.0, -1.62));
  EXPECT_EQ(own.controller_model().gravity_world(), Vec3(0.0, 0.0, -1.62));
  TrackedMotionOptions lunar;
  lunar.gravity_world_m_s2 = Vec3(0.0, 0.0, -1.62);
  EXPECT_NO_THROW(Tracker(moon, prepare_motion(motion, lunar)));
}

TEST(TrackedMotion, EveryFrameIsCheckedOnceAtBuild) {
  RetargetedMotion motion = test::synthetic_motion(1.0);
  motion.frames[40].rotation[6].x = std::numeric_limits<double>::quiet_NaN();  // the left forearm
  const TrackedMotion prepared(motion);
  int invalid = 0;
  for (int n = 0; n < prepared.trajectory().frame_count(); ++n) invalid += prepared.frame_valid(n) ? 0 : 1;
  // The NaN spoils its frame and, through the differences, the velocities
  // and accelerations of its neighbours.
  EXPECT_GE(invalid, 1);
  EXPECT_FALSE(prepared.frame_valid(40));
  EXPECT_NE(prepared.frame_problem(40).find("target rotation[6] = (nan"), std::string::npos) << prepared.frame_problem(40);
  EXPECT_EQ(prepared.frame_problem(0), "");
  EXPECT_TRUE(prepared.frame_valid(prepared.nearest_valid_frame(40)));
  EXPECT_EQ(prepared.nearest_valid_frame(0), 0);
}

// A non-looping clip that ends in mid-swing: after its last frame the
// character must come to rest on the last pose, not strain after the
// velocity that frame had.
TEST(TrackedMotion, TheEndOfANonLoopingClipIsHeldAtRest) {
  const RetargetedMotion motion = test::synthetic_motion(2.0, 0.5);
  PhysicsWorld world;
  TrackerOptions options;
  options.settings.error.method = ErrorMethod::world;
  Tracker tracker(world, motion, options);
  const int last = tracker.trajectory().frame_count() - 1;
  // The motion is still moving at its end: a frozen target with its velocity would be felt.
  const std::span<const double> v_last = tracker.trajectory().state(last).velocity;
  double v_max = 0;
  for (double v : v_last) v_max = std::max(v_max, std::abs(v));
  ASSERT_GT(v_max, 0.5);

  EXPECT_EQ(tracker.last_tracked_frame(), -1);
  while (!tracker.finished()) world.step();
  EXPECT_EQ(tracker.last_tracked_frame(), last - 1);
  for (int k = 0; k < 300; ++k) world.step();  // 3 s after the end
  EXPECT_EQ(tracker.frame(), last);
  EXPECT_EQ(tracker.last_tracked_frame(), last);

  State s;
  tracker.character().read_state(s);
  double rate_max = 0, rotation_error = 0;
  for (double v : s.velocity) rate_max = std::max(rate_max, std::abs(v));
  const State& target = tracker.trajectory().state(last);
  for (size_t i = 0; i < s.rotation.size(); ++i)
    rotation_error = std::max(rotation_error, angle_between_rad(s.rotation[i], target.rotation[i]));
  const double root_error = glm::length(s.root_position_world_m - target.root_position_world_m);
  std::printf("3 s after the end: max rate %.2e, max joint error %.2e rad, root error %.2e m\n", rate_max,
              rotation_error, root_error);
  // kp = 200, kv = 2 sqrt(kp): 3 s is 21 time constants, so the residue is round-off.
  EXPECT_LT(rate_max, 1e-6);
  EXPECT_LT(rotation_error, 1e-6);
  EXPECT_LT(root_error, 1e-6);
  EXPECT_EQ(tracker.status().divergence_events, 0);
}

}  // namespace
}  // namespace pdtrack
