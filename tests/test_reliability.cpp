// The tracker's divergence guard, its torque limit and run-to-run determinism
// (docs/reliability.md). Every test here can fail: a NaN that
// reached Bullet shows up as a non-finite state read back after the step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "pdtrack/tracker.hpp"
#include "control/tracking_metrics.hpp"
#include "synthetic_motion.hpp"
#include "math/rotation.hpp"
#include "control/trajectory.hpp"

namespace pdtrack {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

bool finite_state(const State& s) {
  bool ok = std::isfinite(s.root_position_world_m.x) && std::isfinite(s.root_position_world_m.y) &&
            std::isfinite(s.root_position_world_m.z);
  for (const Quat& q : s.rotation) ok = ok && std::isfinite(q.w + q.x + q.y + q.z);
  for (double v : s.velocity) ok = ok && std::isfinite(v);
  return ok;
}

// Steps `ticks` times; after every step reads Bullet's state back and checks
// it, and returns the number of steps that left a non-finite value in Bullet.
int step_and_count_nonfinite(PhysicsWorld& world, Tracker& tracker, int ticks) {
  int bad = 0;
  State s;
  for (int k = 0; k < ticks; ++k) {
    world.step();
    tracker.character().read_state(s);
    bad += finite_state(s) ? 0 : 1;
    for (double t : tracker.last_torques()) bad += std::isfinite(t) ? 0 : 1;
  }
  return bad;
}

// Mean angular error (deg) over the bodies against the desired frame now.
double mean_error_deg(Tracker& tracker) {
  const int n = tracker.simulated_model().body_count();
  std::vector<BodyPose> actual(static_cast<size_t>(n));
  std::vector<double> ang(actual.size()), lin(actual.size());
  tracker.read_poses(actual);
  body_errors(tracker.trajectory().sample(tracker.frame()).poses, actual, ang, lin);
  double sum = 0;
  for (double a : ang) sum += a;
  return sum / n;
}

// The error of an undisturbed run at tick `ticks`, for comparison.
double clean_error_after(int ticks, const RetargetedMotion& motion) {
  PhysicsWorld world;
  Tracker tracker(world, motion);
  for (int k = 0; k < ticks; ++k) world.step();
  return mean_error_deg(tracker);
}

TEST(Guard, NanInADesiredFrameHoldsTheLastValidTargetAndNeverReachesBullet) {
  RetargetedMotion motion = test::synthetic_motion(4.0);
  motion.frames[150].rotation[6].x = nan;  // the left forearm of frame 150
  PhysicsWorld world;
  std::vector<std::string> lines;
  TrackerOptions options;
  options.log = [&](const std::string& l) { lines.push_back(l); };
  Tracker tracker(world, motion, options);
  EXPECT_EQ(step_and_count_nonfinite(world, tracker, 140), 0);
  EXPECT_EQ(tracker.status().divergence_events, 0);
  EXPECT_EQ(step_and_count_nonfinite(world, tracker, 20), 0);
  // The paper's forward differences carry frame 150 into the velocities of
  // frames 149-150 and the accelerations of 148-150: three bad samples.
  EXPECT_EQ(tracker.status().held_targets, 3);
  EXPECT_EQ(tracker.status().resets, 0);
  EXPECT_EQ(tracker.status().divergence_events, 3);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[0].find("frame 148"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("target"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("holding the target of frame 147"), std::string::npos) << lines[0];
  EXPECT_NE(tracker.status().last_event.find("frame 150"), std::string::npos) << tracker.status().last_event;
  // Recovered: a second later the error is back to that of a clean run.
  EXPECT_EQ(step_and_count_nonfinite(world, tracker, 100), 0);
  const double clean = clean_error_after(260, test::synthetic_motion(4.0));
  EXPECT_NEAR(mean_error_deg(tracker), clean, 0.05 + 0.05 * clean);
}

TEST(Guard, CorruptFirstFramesStartOnTheFirstValidOne) {
  RetargetedMotion motion = test::synthetic_motion(2.0);
  motion.frames[0].root_position_world_m.z = inf;
  motion.frames[1].rotation[0].y = nan;
  PhysicsWorld world;
  std::vector<std::string> lines;
  TrackerOptions options;
  options.log = [&](const std::string& l) { lines.push_back(l); };
  Tracker tracker(world, motion, options);
  State s;
  tracker.character().read_state(s);
  ASSERT_TRUE(finite_state(s));
  // Frame 0 is bad, frame 1 too, and so is frame 0's acceleration and frame
  // 1's velocity (both read frame 1): the character starts on frame 2.
  for (int i = 0; i < 18; ++i)
    EXPECT_LT(angle_between_rad(s.rotation[static_cast<size_t>(i)], tracker.trajectory().state(2).rotation[static_cast<size_t>(i)]), 1e-9);
  EXPECT_EQ(tracker.frame(), 0);
  EXPECT_EQ(step_and_count_nonfinite(world, tracker, 150), 0);
  EXPECT_EQ(tracker.status().held_targets, 2);
  EXPECT_EQ(tracker.status().resets, 0);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[0].find("target root position[2] = inf"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("target rotation[0] = (nan"), std::string::npos) << lines[1];
}

TEST(Guard, AMotionWithNoValidFrameIsRejectedAtConstruction) {
  RetargetedMotion motion = test::still_motion(1.0);
  for (State& s : motion.frames) s.root_position_world_m.x = nan;
  PhysicsWorld world;
  EXPECT_THROW(Tracker(world, motion), std::invalid_argument);
}

TEST(Guard, AbsurdTargetValuesAreCaughtNotOnlyNaN) {
  RetargetedMotion motion = test::synthetic_motion(3.0);
  motion.frames[100].root_position_world_m.x = 1e300;         // finite, absurd
  motion.frames[200].rotation[3] = Quat(1e300, 0, 0, 1e300);  // normalises to zero
  PhysicsWorld world;
  std::vector<std::string> lines;
  TrackerOptions options;
  options.log = [&](const std::string& l) { lines.push_back(l); };
  Tracker tracker(world, motion, options);
  EXPECT_EQ(step_and_count_nonfinite(world, tracker, 290), 0);
  // Frame 100's jump reaches the differences of frames 98-100; a zero
  // rotation differences to zero, so only frame 200 itself is bad.
  EXPECT_EQ(tracker.status().held_targets, 4);
  EXPECT_EQ(tracker.status().resets, 0);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_NE(lines[0].find("frame 98: target acceleration[3]"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("frame 99: target velocity[3]"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find("frame 100: target root position[0] = 1e+300"), std::string::npos) << lines[2];
  EXPECT_NE(lines[3].find("frame 200: target rotation[3] = (0, 0, 0, 0)"), std::string::npos) << lines[3];
}

// A game's push, registered after the tracker so that it survives the
// tracker's begin_tick(): Bullet steps with it, and the guard sees the
// resulting state at the next tick.
struct Push {
  Tracker& tracker;
  int body;
  Vec3 force;
  long long from_tick, to_tick;  // PhysicsWorld ticks [from, to)
  long long tick = 0;
  void operator()(double) {
    if (tick >= from_tick && tick < to_tick) {
      std::vector<BodyPose> poses(18);
      tracker.read_poses(poses);
      tracker.character().add_external_force(body, force, poses[static_cast<size_t>(body)].origin_world_m);
    }
    ++tick;
  }
};

TEST(Guard, AnAbsurdExternalForceIsCaughtTheNextTickAndTheCharacterReset) {
  const RetargetedMotion motion = test::synthetic_motion(3.0);
  PhysicsWorld world;
  std::vector<std::string> lines;
  TrackerOptions options;
  options.log = [&](const std::string& l) { lines.push_back(l); };
  Tracker tracker(world, motion, options);
  Push push{tracker, thorax, Vec3(1e12, 0, 0), 100, 101};
  const int handle = world.pre_tick().add([&](double s) { push(s); });
  EXPECT_EQ(step_and_count_nonfinite(world, tracker, 101), 0);  // the push is in Bullet's step 101
  EXPECT_EQ(tracker.status().resets, 0);
  EXPECT_EQ(step_and_count_nonfinite(world, tracker, 1), 0);  // caught at tick 102, before the torques
  EXPECT_EQ(tracker.status().resets, 1);
  EXPECT_EQ(tracker.status().last_event_tick, 102);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("state velocity"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("reset"), std::string::npos) << lines[0];
  EXPECT_EQ(step_and_count_nonfinite(world, tracker, 100), 0);
  EXPECT_EQ(tracker.status().divergence_events, 1);
  EXPECT_LT(mean_error_deg(tracker), 2.0);
  world.pre_tick().remove(handle);
}

TEST(Guard, ANanExternalForceNeverStaysInTheSimulation) {
  const RetargetedMotion motion = test::synthetic_motion(3.0);
  PhysicsWorld world;
  TrackerOptions options;
  options.log = [](const std::string&) {};
  Tracker tracker(world, motion, options);
  Push push{tracker, left_hand, Vec3(nan, 0, 0), 50, 53};
  const int handle = world.pre_tick().add([&](double s) { push(s); });
  // The game's NaN reaches Bullet in its own steps (51-53, after the
  // tracker's callback); each following tick finds it and resets.
  int nonfinite_after_step = 0;
  State s;
  for (int k = 0; k < 200; ++k) {
    world.step();
    tracker.character().read_state(s);
    if (!finite_state(s)) ++nonfinite_after_step;
  }
  EXPECT_EQ(nonfinite_after_step, 3);
  EXPECT_EQ(tracker.status().resets, 3);
  for (double t : tracker.last_torques()) EXPECT_TRUE(std::isfinite(t));
  tracker.character().read_state(s);
  EXPECT_TRUE(finite_state(s));
  EXPECT_LT(mean_error_deg(tracker), 2.0);
  world.pre_tick().remove(handle);
}

// Gains so large that every tick's torque passes the guard's limit (a NaN
// gain, which did the same, is now refused: Tracking.BadGainsAre...).
TEST(Guard, AbsurdGainsResetEveryTickAndTheLogIsRateLimited) {
  PhysicsWorld world;
  int lines = 0;
  TrackerOptions options;
  options.log = [&](const std::string&) { ++lines; };
  Tracker tracker(world, test::synthetic_motion(6.0), options);
  world.step();  // off the first frame: from here no tick's error is zero
  tracker.set_gains(Gains::critically_damped(1e30));
  EXPECT_EQ(step_and_count_nonfinite(world, tracker, 500), 0);
  EXPECT_EQ(tracker.status().resets, 500);
  EXPECT_EQ(tracker.status().divergence_events, 500);
  // 20 lines, then one a second (100 ticks): 20 + 4 over ticks 21-500.
  EXPECT_EQ(lines, 24);
  EXPECT_NE(tracker.status().last_event.find("torque"), std::string::npos) << tracker.status().last_event;
  // Back to sane gains, the tracker carries on from the desired motion.
  tracker.set_gains(Gains{});
  EXPECT_EQ(step_and_count_nonfinite(world, tracker, 50), 0);
  EXPECT_EQ(tracker.status().resets, 500);
}

TEST(TorqueLimit, IsOffByDefault) {
  PhysicsWorld world;
  Tracker tracker(world, test::synthetic_motion(3.0, 0.8));
  EXPECT_EQ(tracker.settings().torque_limit, 0.0);
  double largest = 0;
  for (int k = 0; k < 290; ++k) {
    world.step();
    for (int i = 1; i < 18; ++i) largest = std::max(largest, glm::length(block3(tracker.last_torques(), Model::dof_offset(i))));
  }
  EXPECT_EQ(tracker.status().torque_limited_ticks, 0);
  EXPECT_GT(largest, 150.0);  // the swings need more than the limit of BoundsEveryJointTorque
}

// The largest joint-space error of each body (rad) over `ticks`, and the
// tracker's status, for a synthetic swing of 0.8 rad.
struct LimitRun {
  std::vector<double> worst = std::vector<double>(18, 0.0);
  double largest_torque[18] = {};
  TrackerStatus status;
};
LimitRun run_with_limits(double limit, double hand_limit, int ticks = 290) {
  PhysicsWorld world;
  TrackerOptions options;
  options.settings.torque_limit = limit;
  options.settings.torque_limit_per_body.assign(18, -1.0);
  options.settings.torque_limit_per_body[left_hand] = hand_limit;
  options.settings.torque_limit_per_body[0] = 0.0;  // the root unlimited
  Tracker tracker(world, test::synthetic_motion(3.0, 0.8), options);
  LimitRun r;
  State s;
  for (int k = 0; k < ticks; ++k) {
    world.step();
    tracker.character().read_state(s);
    const State& d = tracker.trajectory().state(tracker.frame());
    for (size_t i = 0; i < 18; ++i) {
      r.worst[i] = std::max(r.worst[i], angle_between_rad(s.rotation[i], d.rotation[i]));
      r.largest_torque[i] = std::max(r.largest_torque[i], glm::length(block3(tracker.last_torques(), Model::dof_offset(static_cast<int>(i)))));
    }
  }
  r.status = tracker.status();
  return r;
}

// A saturated joint is an actuator at its limit; the others still get the
// torques for their commanded accelerations given how the saturated one
// moves. Plain clipping leaves the forearm's torque computed for a hand that
// does not move that way: its error then grows from 0.018 to 1.0 rad.
TEST(TorqueLimit, ASaturatedHandLeavesTheRestOfTheBodyTrackingAsBefore) {
  const LimitRun free = run_with_limits(0.0, 0.0);
  const LimitRun weak = run_with_limits(0.0, 0.5);  // the left hand only: 0.5 N m
  EXPECT_EQ(free.status.torque_limited_ticks, 0);
  EXPECT_GT(weak.status.torque_limited_ticks, 100);
  EXPECT_EQ(weak.status.divergence_events, 0);
  EXPECT_LE(weak.largest_torque[left_hand], 0.5 * (1 + 1e-12));
  EXPECT_GT(free.largest_torque[left_hand], 1.0);  // the limit binds
  EXPECT_GT(weak.worst[left_hand], 0.5);          // the hand lags (it hangs, nearly)
  for (size_t i = 0; i < 18; ++i) {
    if (i != left_hand) {
      EXPECT_NEAR(weak.worst[i], free.worst[i], 2e-3) << "body " << i;
    }
  }
}

TEST(TorqueLimit, BoundsEveryJointTorque) {
  const LimitRun r = run_with_limits(150.0, -1.0);
  EXPECT_GT(r.status.torque_limited_ticks, 50);
  EXPECT_EQ(r.status.divergence_events, 0);
  for (size_t i = 1; i < 18; ++i) EXPECT_LE(r.largest_torque[i], 150.0 * (1 + 1e-12)) << "body " << i;
  EXPECT_GT(r.largest_torque[0], 150.0);  // the root unlimited
}

TEST(TorqueLimit, NegativeIsRejected) {
  PhysicsWorld world;
  TrackerOptions options;
  options.settings.torque_limit = -1;
  EXPECT_THROW(Tracker(world, test::still_motion(1.0), options), std::invalid_argument);
}

// One simulation's every state, bit for bit.
std::vector<unsigned char> run_bits(const RetargetedMotion& motion, ErrorMethod method) {
  PhysicsWorld world;
  TrackerOptions options;
  options.settings.error.method = method;
  options.settings.torque_limit = 150;  // the limit's solve is part of what must repeat
  options.settings.torque_limit_per_body.assign(18, -1.0);
  options.settings.torque_limit_per_body[0] = 0.0;
  Tracker tracker(world, motion, options);
  Push push{tracker, thorax, Vec3(500, 0, 0), 100, 110};
  world.pre_tick().add([&](double s) { push(s); });
  std::vector<unsigned char> bits;
  State s;
  auto append = [&](const void* p, size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    bits.insert(bits.end(), c, c + n);
  };
  for (int k = 0; k < 300; ++k) {
    world.step();
    tracker.character().read_state(s);
    append(&s.root_position_world_m, sizeof s.root_position_world_m);
    append(s.rotation.data(), s.rotation.size() * sizeof(Quat));
    append(s.velocity.data(), s.velocity.size() * sizeof(double));
    append(tracker.last_torques().data(), tracker.last_torques().size_bytes());
  }
  return bits;
}

TEST(Determinism, TwoIdenticalSimulationsGiveBitIdenticalStates) {
  const RetargetedMotion motion = test::synthetic_motion(3.0, 0.8);
  for (ErrorMethod m : {ErrorMethod::local, ErrorMethod::world, ErrorMethod::linear_compensation}) {
    const auto a = run_bits(motion, m);
    const auto b = run_bits(motion, m);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size()), 0) << to_string(m);
  }
}

TEST(Determinism, SimulationsOnOtherThreadsGiveTheSameBits) {
  const RetargetedMotion motion = test::synthetic_motion(3.0, 0.8);
  const auto reference = run_bits(motion, ErrorMethod::linear_compensation);
  std::vector<std::vector<unsigned char>> out(3);
  std::vector<std::thread> threads;
  for (auto& o : out) threads.emplace_back([&] { o = run_bits(motion, ErrorMethod::linear_compensation); });
  for (auto& t : threads) t.join();
  for (const auto& o : out) EXPECT_TRUE(o == reference);
}

}  // namespace
}  // namespace pdtrack
