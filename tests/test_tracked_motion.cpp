// A TrackedMotion shared by many trackers (tracked_motion.hpp): the same
// numbers as one each, a clear error when the options disagree with it, and
// the end of a non-looping clip held at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "pdtrack/tracker.hpp"
#include "closed_forms.hpp"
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

// The desired motion stays that of the original dimensions whatever the
// simulated model's scale (the paper's Table 2): the trajectory's world
// poses are its own model's forward kinematics, worked out here body by
// body, and Linear Compensation's d_i are that model's lengths.
TEST(TrackedMotion, TheTrajectoryIsTheOriginalModelsAtEveryScale) {
  const RetargetedMotion motion = test::synthetic_motion(0.5);
  TrackedMotionOptions options;
  options.scale = 1.1;
  const TrackedMotion prepared(motion, options);
  const Model& original = prepared.trajectory_model();
  const Model& scaled = prepared.simulated_model();
  for (int n = 0; n < prepared.frame_count(); n += 7) {
    const test::Kinematics k = test::kinematics(original, motion.frames[static_cast<size_t>(n)]);
    const auto poses = prepared.trajectory().sample(n).poses;
    for (int i = 0; i < original.body_count(); ++i)
      EXPECT_LT(test::max_difference(poses[static_cast<size_t>(i)].origin_world_m, k.p[static_cast<size_t>(i)]), 1e-12)
          << "frame " << n << ", body " << i;
  }
  for (int i = 0; i < original.body_count(); ++i) {
    EXPECT_EQ(prepared.trajectory().length_m(i), original.body(i).length_m) << i;
    EXPECT_DOUBLE_EQ(scaled.body(i).length_m, 1.1 * original.body(i).length_m) << i;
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

// The guard's verdict on every desired frame is made when the motion is
// built and kept with it: a NaN in one frame's rotation spoils exactly the
// frames whose sample reads it (with the paper's forward differences, its
// own pose and velocity, the velocity of the frame before, and the
// accelerations of the two before that), each named with what is wrong; a
// motion with no frame left to track is refused at build; and a tracker
// running the clip holds its target on exactly those frames, once each.
TEST(TrackedMotion, TheGuardsVerdictOnEveryFrameIsMadeAtBuild) {
  RetargetedMotion motion = test::synthetic_motion(1.0);
  motion.frames[40].rotation[6].x = std::numeric_limits<double>::quiet_NaN();  // the left forearm
  const auto prepared = prepare_motion(motion);
  std::vector<int> invalid;
  for (int n = 0; n < prepared->frame_count(); ++n) {
    if (!prepared->frame_valid(n)) invalid.push_back(n);
    EXPECT_EQ(prepared->frame_valid(n), prepared->frame_problem(n).empty()) << n;
  }
  EXPECT_EQ(invalid, (std::vector<int>{38, 39, 40}));
  EXPECT_NE(prepared->frame_problem(40).find("target rotation[6] = (nan"), std::string::npos) << prepared->frame_problem(40);
  EXPECT_NE(prepared->frame_problem(39).find("velocity"), std::string::npos) << prepared->frame_problem(39);
  EXPECT_NE(prepared->frame_problem(38).find("acceleration"), std::string::npos) << prepared->frame_problem(38);
  EXPECT_EQ(prepared->nearest_valid_frame(39), 41);  // the later one on a tie
  EXPECT_EQ(prepared->nearest_valid_frame(38), 37);
  EXPECT_EQ(prepared->nearest_valid_frame(0), 0);

  // Aligned differences read the frame after instead: 39 (acceleration), 40, 41 (velocity).
  TrackedMotionOptions aligned;
  aligned.differences = Differences::aligned;
  const TrackedMotion prepared_aligned(motion, aligned);
  invalid.clear();
  for (int n = 0; n < prepared_aligned.frame_count(); ++n)
    if (!prepared_aligned.frame_valid(n)) invalid.push_back(n);
  EXPECT_EQ(invalid, (std::vector<int>{39, 40, 41}));

  RetargetedMotion all_bad = motion;
  for (State& s : all_bad.frames) s.rotation[6].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(TrackedMotion{all_bad}, std::invalid_argument);

  PhysicsWorld world;
  std::vector<std::string> log;
  Tracker tracker(world, prepared, TrackerSettings{}, [&log](const std::string& line) { log.push_back(line); });
  while (!tracker.finished()) world.step();
  EXPECT_EQ(tracker.status().held_targets, 3);
  EXPECT_EQ(tracker.status().divergence_events, 3);
  EXPECT_EQ(tracker.status().resets, 0);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_NE(log[0].find("frame 38"), std::string::npos) << log[0];
  EXPECT_NE(log[2].find("frame 40"), std::string::npos) << log[2];
  EXPECT_NE(log[2].find("holding the target of frame 37"), std::string::npos) << log[2];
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
