// The feed-forward compensation (docs/methods.md): theta*, Linear
// Compensation's geometry on the desired chain, tracked with the World
// error. Fig. 3's property on a chain and on the human, theta* = theta at
// equal dimensions, theta*'s differences, the tracker's use of it, its
// sharing per beta, and the runner's metrics against theta.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>
#include <vector>

#include "control/controller.hpp"
#include "control/measurement.hpp"
#include "control/state_error.hpp"
#include "control/feedforward_compensation.hpp"
#include "control/tracking_metrics.hpp"
#include "math/rotation.hpp"
#include "model/state_difference.hpp"
#include "pdtrack/human.hpp"
#include "pdtrack/tracker.hpp"
#include "synthetic_motion.hpp"
#include "test_support.hpp"
#include "tracker/desired_motion.hpp"

// Every allocation of this test binary, counted while `counting` is set (the
// tick's, below).
namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace
// Out of line: inlined, g++ 12 takes the free() below for a mismatch with
// the new-expressions it sees (-Wmismatched-new-delete).
[[gnu::noinline]] void* operator new(std::size_t n) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace pdtrack {
namespace {

// A chain: a free root and `links` spherical links along their parent's +z,
// link k (k = 0 the root) `scale` * (0.3 + 0.1 k) m long.
Model chain(int links, double scale) {
  std::vector<Body> bodies(static_cast<size_t>(links + 1));
  for (int i = 0; i <= links; ++i) {
    Body& b = bodies[static_cast<size_t>(i)];
    char name[16];
    std::snprintf(name, sizeof name, "b%d", i);  // (not "b" + to_string: g++ 12's -Wrestrict false positive)
    b.name = name;
    b.parent = i - 1;
    b.length_m = scale * (0.3 + 0.1 * i);
    b.origin_in_parent_m = i == 0 ? Vec3(0) : Vec3(0, 0, bodies[static_cast<size_t>(i - 1)].length_m);
    b.mass_kg = 1.0;
    b.com_m = Vec3(0, 0, 0.5 * b.length_m);
    b.inertia_com_kgm2 = Vec3(0.09, 0.09, 0.01);
  }
  return Model(std::move(bodies));
}

double angle_rad(const Vec3& a, const Vec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

struct Compensated {
  State state;
  std::vector<BodyPose> walk;  // the poses the walk reports
  std::vector<BodyPose> fk;    // theta*'s forward kinematics on the simulated model
};

Compensated compensate(const Model& simulated, std::span<const BodyPose> desired, double beta) {
  Compensated c;
  c.walk.resize(desired.size());
  c.fk.resize(desired.size());
  c.state = feedforward_compensated_configuration(simulated, desired, beta, c.walk);
  forward_kinematics(simulated, c.state, c.fk);
  return c;
}

// Fig. 3's property, checked on theta*'s own forward kinematics on the
// simulated model (not on what the walk says it did): the root keeps its
// desired pose; every non-leaf body's axis, drawn from its compensated
// origin, points at its primary child's desired origin (beta = 1), or is
// turned by beta times that angle; each segment is the simulated model's;
// leaves keep their desired orientation. Returns the largest compensation
// angle, so that a test can require the check not to be vacuous, and the
// largest residual of the checks.
struct Fig3 {
  double largest_rad = 0, worst_residual = 0;
};
Fig3 expect_fig3(const Model& simulated, std::span<const BodyPose> desired, double beta) {
  const Compensated c = compensate(simulated, desired, beta);
  Fig3 r;
  auto residual = [&r](double x) {
    r.worst_residual = std::max(r.worst_residual, std::abs(x));
    return std::abs(x);
  };
  EXPECT_EQ(c.fk[0].origin_world_m, desired[0].origin_world_m);
  EXPECT_EQ(c.fk[0].world_from_body, desired[0].world_from_body);
  constexpr double tol = 3e-14;  // rounding: the residuals measure up to 1e-14 (a wrong walk: 1e-2)
  for (int i = 0; i < simulated.body_count(); ++i) {
    const auto u = static_cast<size_t>(i);
    // The walk and the forward kinematics agree: the walk used the model's offsets.
    EXPECT_LT(residual(glm::length(c.walk[u].origin_world_m - c.fk[u].origin_world_m)), tol) << "body " << i;
    EXPECT_LT(residual(angle_between_rad(c.walk[u].world_from_body, c.fk[u].world_from_body)), tol) << "body " << i;
    if (i > 0) {
      const Vec3 segment = c.fk[u].origin_world_m - c.fk[static_cast<size_t>(simulated.parent(i))].origin_world_m;
      EXPECT_LT(residual(glm::length(segment) - glm::length(simulated.body(i).origin_in_parent_m)), tol) << i;
    }
    if (simulated.is_leaf(i)) {
      EXPECT_LT(residual(angle_between_rad(c.fk[u].world_from_body, desired[u].world_from_body)), tol) << "leaf " << i;
      continue;
    }
    const int child = simulated.primary_child(i);
    const Vec3 axis_star = rotated_unit_z(c.fk[u].world_from_body);
    const Vec3 axis_theta = rotated_unit_z(desired[u].world_from_body);
    const Vec3 to_child = desired[static_cast<size_t>(child)].origin_world_m - c.fk[u].origin_world_m;
    const double full = angle_rad(axis_theta, to_child);
    r.largest_rad = std::max(r.largest_rad, full);
    EXPECT_LT(residual(angle_rad(axis_star, to_child) - (1 - beta) * full), tol) << "body " << i;
    EXPECT_LT(residual(angle_rad(axis_theta, axis_star) - beta * full), tol) << "body " << i;
    if (beta == 1.0 && i > 0) {
      // The compensated child's joint lies on the line from the compensated
      // origin to the desired child, at the model's distance (Fig. 3's dotted line).
      const Vec3 along = c.fk[static_cast<size_t>(child)].origin_world_m - c.fk[u].origin_world_m;
      EXPECT_LT(residual(glm::length(glm::cross(along, glm::normalize(to_child)))), tol) << "body " << i;
      EXPECT_GT(glm::dot(along, to_child), 0.0) << "body " << i;
    }
  }
  return r;
}

std::vector<BodyPose> poses_of(const Model& m, const State& s) {
  std::vector<BodyPose> p(static_cast<size_t>(m.body_count()));
  forward_kinematics(m, s, p);
  return p;
}

TEST(FeedforwardCompensation, Fig3OnAChainAtScale1_1) {
  const Model original = chain(5, 1.0), simulated = chain(5, 1.1);
  std::mt19937_64 rng(17);
  Fig3 all;
  for (int trial = 0; trial < 20; ++trial) {
    const auto desired = poses_of(original, test::random_state(original, rng, 0.8));
    for (double beta : {1.0, 0.5}) {
      SCOPED_TRACE("trial " + std::to_string(trial) + ", beta " + std::to_string(beta));
      const Fig3 f = expect_fig3(simulated, desired, beta);
      EXPECT_GT(f.largest_rad, 0.01);  // something was compensated
      all.largest_rad = std::max(all.largest_rad, f.largest_rad);
      all.worst_residual = std::max(all.worst_residual, f.worst_residual);
    }
  }
  std::printf("chain: compensation angles up to %.3f rad, residuals up to %.2g\n", all.largest_rad, all.worst_residual);
}

// The human: a tree, whose non-primary children (clavicles, thighs) follow
// from their parent's compensated pose.
TEST(FeedforwardCompensation, Fig3OnTheHumanAtScale1_1AndTheRootKeepsItsPose) {
  const Model original = test::default_human(1.0), simulated = test::default_human(1.1);
  for (int i = 0; i < simulated.body_count(); ++i)
    if (!simulated.is_leaf(i)) {
      const Vec3 o = simulated.body(simulated.primary_child(i)).origin_in_parent_m;
      ASSERT_NEAR(o.z, simulated.body(i).length_m, 1e-12) << "the primary child lies on +z: body " << i;
      ASSERT_NEAR(std::hypot(o.x, o.y), 0.0, 1e-12) << "body " << i;
    }
  std::mt19937_64 rng(5);
  Fig3 all;
  for (int trial = 0; trial < 10; ++trial) {
    const auto desired = poses_of(original, test::random_state(original, rng, 0.8));
    const Fig3 f = expect_fig3(simulated, desired, 1.0);
    EXPECT_GT(f.largest_rad, 0.01);
    all.largest_rad = std::max(all.largest_rad, f.largest_rad);
    all.worst_residual = std::max(all.worst_residual, f.worst_residual);
  }
  std::printf("human: compensation angles up to %.3f rad, residuals up to %.2g\n", all.largest_rad, all.worst_residual);
}

// theta* = theta where the dimensions agree: by the geometry (no body is
// turned), which is why TrackedMotion then hands out theta itself.
TEST(FeedforwardCompensation, AtEqualDimensionsThetaStarIsTheta) {
  const Model human = test::default_human(1.0);
  std::mt19937_64 rng(9);
  double worst_m = 0, worst_rad = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const State theta = test::random_state(human, rng, 1.2);
    const Compensated c = compensate(human, poses_of(human, theta), 1.0);
    const auto desired = poses_of(human, theta);
    for (size_t i = 0; i < desired.size(); ++i) {
      worst_m = std::max(worst_m, glm::length(c.fk[i].origin_world_m - desired[i].origin_world_m));
      worst_rad = std::max(worst_rad, angle_between_rad(c.fk[i].world_from_body, desired[i].world_from_body));
    }
  }
  std::printf("scale 1: theta* - theta up to %.2g m, %.2g rad\n", worst_m, worst_rad);
  EXPECT_LT(worst_m, 5e-15);
  EXPECT_LT(worst_rad, 2e-15);
}

// theta* is Linear Compensation's fixed point: measured exactly at theta*,
// the paper's theta' (eq. 6-9, computed by state_error from the measured
// origins) is theta* itself, at any beta. Two implementations of the
// geometry, one aiming from the measured and one from the compensated
// origins, agree where the two origins coincide.
TEST(FeedforwardCompensation, ThetaStarIsLinearCompensationsFixedPoint) {
  TrackedMotionOptions options;
  options.scale = 1.1;
  const TrackedMotion prepared(test::synthetic_motion(1.0, 0.6), options);
  const Model& sim = prepared.simulated_model();
  const Trajectory& theta = prepared.trajectory();
  double worst = 0, largest = 0;
  for (double beta : {1.0, 0.5})
    for (int n = 0; n < theta.frame_count(); n += 10) {
      Compensated c = compensate(sim, theta.sample(n).poses, beta);
      c.state.velocity.assign(static_cast<size_t>(sim.dof()), 0.0);
      Measurement at_star(sim);
      measure(sim, c.state, VelocitySource::simulator, nullptr, theta.step_s(), at_star);
      ErrorSettings lincomp;
      lincomp.method = ErrorMethod::linear_compensation;
      lincomp.beta = beta;
      std::vector<double> e(static_cast<size_t>(sim.dof())), edot(e.size());
      std::vector<CompensationTarget> targets(static_cast<size_t>(sim.body_count()));
      state_error(sim, theta, theta.sample(n), at_star, lincomp, e, edot, targets);
      for (int i = 0; i < sim.body_count(); ++i) {
        if (!targets[static_cast<size_t>(i)].active) continue;  // leaves
        const Quat& star = c.fk[static_cast<size_t>(i)].world_from_body;
        worst = std::max(worst, angle_between_rad(targets[static_cast<size_t>(i)].compensated, star));
        largest = std::max(largest, angle_between_rad(star, theta.sample(n).poses[static_cast<size_t>(i)].world_from_body));
      }
    }
  std::printf("theta' at theta* against theta*: %.2g rad (theta* turns bodies by up to %.3f rad)\n", worst, largest);
  EXPECT_LT(worst, 1e-14);  // rounding: measured 4.6e-15
  EXPECT_GT(largest, 0.05);
}

// theta*'s velocities and feed-forward acceleration are eq. (13)'s
// differences of theta* itself (made here frame by frame from theta's
// poses), not theta's: both forms, both kinds of differences.
TEST(FeedforwardCompensation, ThetaStarsVelocitiesAreItsOwnFiniteDifferences) {
  const RetargetedMotion motion = test::synthetic_motion(1.0, 0.6);
  for (Differences differences : {Differences::paper, Differences::aligned}) {
    TrackedMotionOptions options;
    options.scale = 1.1;
    options.differences = differences;
    const TrackedMotion prepared(motion, options);
    const Trajectory& theta = prepared.trajectory();
    const auto held = prepared.feedforward_compensated(1.0);  // the cache keeps it only while held
    const Trajectory& star = held->trajectory();
    const Model& sim = prepared.simulated_model();
    const double h = theta.step_s();
    const int lag = differences == Differences::paper ? 0 : -1;
    // theta* at frame k, from theta's poses.
    auto frame = [&](int k) { return compensate(sim, theta.sample(k).poses, 1.0); };
    double worst_v = 0, worst_a = 0, worst_world = 0, star_vs_theta = 0;
    for (int n = 2; n + 3 < theta.frame_count(); n += 7) {
      const Compensated a = frame(n + lag), b = frame(n + lag + 1), c = frame(n + lag + 2);
      std::vector<double> v(static_cast<size_t>(sim.dof())), v_next(v.size());
      configuration_difference(sim, a.state, b.state, h, v);
      configuration_difference(sim, b.state, c.state, h, v_next);
      const TrajectorySample s = star.sample(n);
      for (size_t j = 0; j < v.size(); ++j) {
        worst_v = std::max(worst_v, std::abs(s.state->velocity[j] - v[j]));
        worst_a = std::max(worst_a, std::abs(s.acceleration[j] - (v_next[j] - v[j]) / h));
        star_vs_theta = std::max(star_vs_theta, std::abs(s.state->velocity[j] - theta.sample(n).state->velocity[j]));
      }
      for (size_t i = 0; i < a.fk.size(); ++i) {
        const Vec3 omega = rotation_vector(b.fk[i].world_from_body * glm::conjugate(a.fk[i].world_from_body)) / h;
        const Vec3 vel = (b.fk[i].origin_world_m - a.fk[i].origin_world_m) / h;
        worst_world = std::max({worst_world, glm::length(s.velocities[i].omega_world - omega),
                                glm::length(s.velocities[i].origin_velocity_world - vel)});
        EXPECT_LT(glm::length(s.poses[i].origin_world_m - frame(n).fk[i].origin_world_m), 1e-12);
      }
    }
    SCOPED_TRACE(std::string(to_string(differences)));
    std::printf("%s: |v - dq/h| %.2g, |a - dv/h| %.2g, world %.2g; theta* - theta rates up to %.3g\n",
                std::string(to_string(differences)).c_str(), worst_v, worst_a, worst_world, star_vs_theta);
    // Rounding (measured 2.3e-14, 2.3e-12, 2e-13); theta's rates would be off by ~0.9.
    EXPECT_LT(worst_v, 6e-14);
    EXPECT_LT(worst_a, 6e-12);
    EXPECT_LT(worst_world, 5e-13);
    EXPECT_GT(star_vs_theta, 1e-3);  // theta*'s rates are not theta's
  }
}

// Every generalised coordinate and velocity of the character, as read from Bullet.
std::vector<double> snapshot(Tracker& tracker) {
  State s;
  tracker.character().read_state(s);
  std::vector<double> out(s.velocity);
  for (const Quat& q : s.rotation) out.insert(out.end(), {q.w, q.x, q.y, q.z});
  out.insert(out.end(), {s.root_position_world_m.x, s.root_position_world_m.y, s.root_position_world_m.z});
  return out;
}

// Two trackers on one prepared motion, World and feed-forward compensation
// at `beta`, 250 ticks in separate worlds; true when they stayed bit for bit
// the same.
bool same_as_world(double scale, double beta) {
  TrackedMotionOptions options;
  options.scale = scale;
  const auto prepared = prepare_motion(test::synthetic_motion(2.5, 0.6), options);
  TrackerSettings world_settings, ffcomp_settings;
  world_settings.error.method = ErrorMethod::world;
  world_settings.error.beta = ffcomp_settings.error.beta = beta;
  ffcomp_settings.error.method = ErrorMethod::feedforward_compensation;
  PhysicsWorld a, b;
  Tracker world(a, prepared, world_settings), ffcomp(b, prepared, ffcomp_settings);
  bool same = true;
  for (int tick = 0; tick < 250; ++tick) {
    a.step();
    b.step();
    same &= snapshot(world) == snapshot(ffcomp);
    const auto ta = world.last_torques(), tb = ffcomp.last_torques();
    same &= std::equal(ta.begin(), ta.end(), tb.begin(), tb.end());
  }
  EXPECT_EQ(world.status().divergence_events + ffcomp.status().divergence_events, 0);
  return same;
}

TEST(FeedforwardCompensation, AtScale1OrBeta0ItIsTheWorldMethodBitForBit) {
  EXPECT_TRUE(same_as_world(1.0, 1.0));
  EXPECT_TRUE(same_as_world(1.0, 0.5));
  EXPECT_TRUE(same_as_world(1.1, 0.0));
  EXPECT_FALSE(same_as_world(1.1, 1.0));  // the comparison can tell them apart
}

// At scale 1.1 the tracker starts on theta* and feeds the controller
// theta*'s sample (its world poses and velocities, its joint-space
// acceleration as feed-forward) with the World error, tick after tick.
TEST(FeedforwardCompensation, TheTrackerFollowsThetaStarWithTheWorldError) {
  TrackedMotionOptions options;
  options.scale = 1.1;
  const auto prepared = prepare_motion(test::synthetic_motion(2.0, 0.6), options);
  TrackerSettings settings;
  settings.error.method = ErrorMethod::feedforward_compensation;
  PhysicsWorld world;
  Tracker tracker(world, prepared, settings);
  const Trajectory& star = tracker.tracked_trajectory();
  ASSERT_NE(&star, &tracker.trajectory());
  State start;
  tracker.character().read_state(start);
  EXPECT_LT(std::abs(start.root_position_world_m.z - star.state(0).root_position_world_m.z), 1e-12);
  for (size_t i = 0; i < start.rotation.size(); ++i)
    EXPECT_LT(angle_between_rad(start.rotation[i], star.state(0).rotation[i]), 1e-9) << "starts on theta*: " << i;

  const Model& model = tracker.controller_model();
  ErrorSettings world_error;
  world_error.method = ErrorMethod::world;
  ControllerWorkspace ws(model);
  std::vector<double> tau(static_cast<size_t>(model.dof())), tau_theta(tau.size());
  int same = 0, differs_from_theta = 0;
  for (int tick = 0; tick < 150; ++tick) {
    world.step();
    const int n = tracker.last_tracked_frame();
    tracking_torques(model, star, star.sample(n), tracker.last_measurement(), world_error, Gains{}, ws, tau);
    const auto applied = tracker.last_torques();
    same += std::equal(tau.begin(), tau.end(), applied.begin(), applied.end()) ? 1 : 0;
    tracking_torques(model, tracker.trajectory(), tracker.trajectory().sample(n), tracker.last_measurement(),
                     world_error, Gains{}, ws, tau_theta);
    differs_from_theta += std::equal(tau_theta.begin(), tau_theta.end(), applied.begin(), applied.end()) ? 0 : 1;
  }
  EXPECT_EQ(same, 150);
  EXPECT_EQ(differs_from_theta, 150);
  EXPECT_EQ(tracker.status().divergence_events, 0);
}

// The guard under the feed-forward compensation works on theta*: a NaN in a
// desired frame holds theta*'s last valid frame, and a reset (non-finite
// gains) puts the character on that held theta* configuration, not theta's.
TEST(FeedforwardCompensation, TheGuardHoldsAndResetsOnThetaStar) {
  RetargetedMotion motion = test::synthetic_motion(1.5, 0.6);
  motion.frames[60].rotation[6].x = std::numeric_limits<double>::quiet_NaN();
  TrackerOptions options;
  options.motion.scale = 1.1;
  options.settings.error.method = ErrorMethod::feedforward_compensation;
  options.log = [](const std::string&) {};
  PhysicsWorld world;
  Tracker tracker(world, motion, options);
  const Trajectory& star = tracker.tracked_trajectory();
  EXPECT_FALSE(tracker.motion().feedforward_compensated(1.0)->frame_valid(60));
  for (int k = 0; k < 58; ++k) world.step();
  EXPECT_EQ(tracker.status().held_targets, 0);
  tracker.set_gains(Gains::critically_damped(1e30));  // every torque past the guard's limit
  world.step();  // frame 58: its velocity reads frame 60, so the target of frame 57 is held, and reset to
  ASSERT_EQ(tracker.status().held_targets, 1);
  ASSERT_EQ(tracker.status().resets, 1);
  State s;
  tracker.character().read_state(s);
  double to_star = 0, to_theta = 0;
  for (size_t i = 1; i < s.rotation.size(); ++i) {
    to_star = std::max(to_star, angle_between_rad(s.rotation[i], star.state(57).rotation[i]));
    to_theta = std::max(to_theta, angle_between_rad(s.rotation[i], tracker.trajectory().state(57).rotation[i]));
  }
  std::printf("after the reset: %.2g rad from theta*'s held frame, %.2g from theta's\n", to_star, to_theta);
  EXPECT_LT(to_star, 1e-12);  // a free fall from rest: no relative motion of the joints (measured 1e-16)
  EXPECT_GT(to_theta, 0.3);   // measured 0.68 rad
}

// The end of a non-looping clip is held at rest; a switch to the
// feed-forward compensation then holds theta*'s last frame, not theta's.
TEST(FeedforwardCompensation, ASwitchWhileHoldingTheEndHoldsThetaStarsLastFrame) {
  TrackerOptions options;
  options.motion.scale = 1.1;
  options.settings.error.method = ErrorMethod::world;
  options.log = [](const std::string&) {};
  PhysicsWorld world;
  Tracker tracker(world, test::synthetic_motion(0.5, 0.6), options);
  while (!tracker.finished()) world.step();
  for (int k = 0; k < 5; ++k) world.step();  // holding theta's last frame
  tracker.set_method(ErrorMethod::feedforward_compensation);
  tracker.set_gains(Gains::critically_damped(1e30));  // every torque past the guard's limit
  world.step();  // reset to the held target
  ASSERT_EQ(tracker.status().resets, 1);
  const int last = tracker.trajectory().frame_count() - 1;
  State s;
  tracker.character().read_state(s);
  double to_star = 0;
  for (size_t i = 1; i < s.rotation.size(); ++i)
    to_star = std::max(to_star, angle_between_rad(s.rotation[i], tracker.tracked_trajectory().state(last).rotation[i]));
  EXPECT_LT(to_star, 1e-12);
}

// theta* is made when a setting asks for it and shared per beta: trackers
// of a crowd hold one; a new beta makes another; theta itself at scale 1;
// switching methods back and forth keeps it; concurrent requests get one.
TEST(FeedforwardCompensation, ThetaStarIsSharedPerBetaAndMadeWhenSet) {
  TrackedMotionOptions options;
  options.scale = 1.1;
  const auto prepared = prepare_motion(test::synthetic_motion(1.0), options);
  TrackerSettings ff;
  ff.error.method = ErrorMethod::feedforward_compensation;
  PhysicsWorld world;
  Tracker a(world, prepared, ff), b(world, prepared, ff), c(world, prepared, TrackerSettings{});
  EXPECT_EQ(&a.tracked_trajectory(), &b.tracked_trajectory());
  EXPECT_EQ(&c.tracked_trajectory(), &c.trajectory());  // Local follows theta
  c.set_method(ErrorMethod::feedforward_compensation);
  EXPECT_EQ(&c.tracked_trajectory(), &a.tracked_trajectory());
  c.set_beta(0.5);
  const Trajectory* half = &c.tracked_trajectory();
  EXPECT_NE(half, &a.tracked_trajectory());
  EXPECT_NE(half, &c.trajectory());
  c.set_method(ErrorMethod::world);
  EXPECT_EQ(&c.tracked_trajectory(), &c.trajectory());
  c.set_method(ErrorMethod::feedforward_compensation);
  EXPECT_EQ(&c.tracked_trajectory(), half);  // kept while beta is unchanged
  c.set_beta(1.0);
  EXPECT_EQ(&c.tracked_trajectory(), &a.tracked_trajectory());
  c.set_beta(0.0);
  EXPECT_EQ(&c.tracked_trajectory(), &c.trajectory());  // beta = 0: theta* = theta
  EXPECT_THROW(c.set_beta(-0.1), std::invalid_argument);
  EXPECT_EQ(c.settings().error.beta, 0.0);

  const auto same_size = prepare_motion(test::synthetic_motion(1.0));
  EXPECT_EQ(same_size->feedforward_compensated(1.0), same_size->desired());
  EXPECT_TRUE(same_size->same_dimensions());
  EXPECT_FALSE(prepared->same_dimensions());

  const auto fresh = prepare_motion(test::synthetic_motion(1.0), options);
  std::vector<std::shared_ptr<const DesiredMotion>> got(4);
  std::vector<std::thread> threads;
  for (auto& g : got) threads.emplace_back([&] { g = fresh->feedforward_compensated(0.75); });
  for (auto& t : threads) t.join();
  for (const auto& g : got) EXPECT_EQ(g, got[0]);
  EXPECT_NE(got[0], fresh->desired());
}

// theta* is made at set time: the tracker's tick allocates nothing under the
// feed-forward compensation (nor under World, for comparison), counted
// between a callback before the tracker's (clear_forces) and one after it.
TEST(FeedforwardCompensation, TheTickAllocatesNothing) {
  for (ErrorMethod method : {ErrorMethod::feedforward_compensation, ErrorMethod::world}) {
    TrackerOptions options;
    options.motion.scale = 1.1;
    options.settings.error.method = method;
    PhysicsWorld world;
    Tracker tracker(world, test::synthetic_motion(2.0, 0.6), options);
    const int start = world.pre_tick().add([](double) { counting = true; }, TickPhase::clear_forces);
    const int stop = world.pre_tick().add([](double) { counting = false; });
    for (int k = 0; k < 5; ++k) world.step();  // the first ticks (no previous measurement yet)
    // The count works: a new beta makes a new theta*, here, at set time.
    allocations = 0;
    counting = true;
    tracker.set_beta(0.9);
    counting = false;
    const long at_set = allocations.exchange(0);
    for (int k = 0; k < 100; ++k) world.step();
    counting = false;
    world.pre_tick().remove(start);
    world.pre_tick().remove(stop);
    EXPECT_EQ(allocations.load(), 0) << to_string(method);
    EXPECT_EQ(tracker.status().divergence_events, 0);
    if (method == ErrorMethod::feedforward_compensation) {
      EXPECT_GT(at_set, 0);
    } else {
      EXPECT_EQ(at_set, 0);  // World makes nothing for a new beta
    }
  }
}

// A live switch between all four methods, and back: bounded, never diverging.
TEST(FeedforwardCompensation, SwitchesLiveAmongTheMethodsAtScale1_1) {
  PhysicsWorld world;
  TrackerOptions options;
  options.motion.scale = 1.1;
  Tracker tracker(world, test::synthetic_motion(4.0), options);
  const ErrorMethod order[] = {ErrorMethod::feedforward_compensation, ErrorMethod::world,
                               ErrorMethod::feedforward_compensation, ErrorMethod::linear_compensation,
                               ErrorMethod::feedforward_compensation};
  std::vector<BodyPose> poses(18);
  double worst_cm = 0;
  for (int k = 0; k < 350; ++k) {
    if (k % 70 == 0) tracker.set_method(order[k / 70]);
    world.step();
    tracker.read_poses(poses);
    const auto desired = tracker.trajectory().sample(tracker.frame()).poses;
    for (size_t i = 0; i < poses.size(); ++i)
      worst_cm = std::max(worst_cm, 100 * glm::length(poses[i].origin_world_m - desired[i].origin_world_m));
  }
  std::printf("max linear error against theta %.2f cm\n", worst_cm);
  EXPECT_EQ(tracker.status().divergence_events, 0);
  EXPECT_LT(worst_cm, 17.0);  // measured 8.45 cm
}

TEST(FeedforwardCompensation, NamesParseBothWays) {
  EXPECT_EQ(parse_error_method("ffcomp"), ErrorMethod::feedforward_compensation);
  EXPECT_EQ(parse_error_method("feedforward_compensation"), ErrorMethod::feedforward_compensation);
  EXPECT_EQ(to_string(ErrorMethod::feedforward_compensation), "ffcomp");
  EXPECT_THROW(parse_error_method("ff"), std::invalid_argument);
}

#ifdef PDTRACK_CLI
// The runner measures against theta, never theta*: its ffcomp numbers at
// 1.1 are those of a tracker measured against theta here, and at 1.0 the
// World method's to the last bit.
TEST(FeedforwardCompensation, TheRunnerMeasuresAgainstTheta) {
  PDTRACK_REQUIRE_SHARED();
  const std::filesystem::path clip = test::shared_dir() / "mocap/deepmimic/humanoid3d_kick.txt";
  const std::filesystem::path dir = std::filesystem::path(PDTRACK_BINARY_DIR) / "test_ffcomp_runner";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  int status = 0;
  const std::string out = test::run_command(std::string(PDTRACK_CLI) + " eval " + clip.string() +
                                                " --methods world,ffcomp --json " + (dir / "out.json").string(),
                                            status);
  ASSERT_EQ(status, 0) << out;
  std::ifstream in(dir / "out.json");
  const auto j = nlohmann::json::parse(in);
  auto result = [&](const std::string& method, double scale) {
    for (const auto& r : j["results"])
      if (r["method"] == method && r["scale"] == scale) return r;
    return nlohmann::json();
  };
  EXPECT_EQ(result("world", 1.0)["all"].dump(), result("ffcomp", 1.0)["all"].dump());
  EXPECT_EQ(result("world", 1.0)["leaf"].dump(), result("ffcomp", 1.0)["leaf"].dump());

  // The run, here: against theta and against theta*.
  const RetargetedMotion motion = load_motion(clip);
  TrackerOptions options;
  options.motion.scale = 1.1;
  options.settings.error.method = ErrorMethod::feedforward_compensation;
  PhysicsWorld world;
  Tracker tracker(world, motion, options);
  const auto bodies = static_cast<size_t>(tracker.simulated_model().body_count());
  std::vector<BodyPose> actual(bodies);
  std::vector<double> angular(bodies), linear(bodies);
  TrackingStats theta, star;
  for (int s = 0; s + 1 < tracker.trajectory().frame_count(); ++s) {
    world.step();
    tracker.read_poses(actual);
    body_errors(tracker.trajectory().sample(tracker.frame()).poses, actual, angular, linear);
    accumulate(tracker.simulated_model(), angular, linear, theta);
    body_errors(tracker.tracked_trajectory().sample(tracker.frame()).poses, actual, angular, linear);
    accumulate(tracker.simulated_model(), angular, linear, star);
  }
  const auto printed = result("ffcomp", 1.1);
  EXPECT_DOUBLE_EQ(printed["all"]["mean_linear_cm"].get<double>(), theta.all.mean_linear_cm());
  EXPECT_DOUBLE_EQ(printed["all"]["mean_angular_deg"].get<double>(), theta.all.mean_angular_deg());
  EXPECT_DOUBLE_EQ(printed["leaf"]["max_linear_cm"].get<double>(), theta.leaf.max_linear_cm);
  // ... which theta* would not give: it differs by far more than rounding.
  EXPECT_GT(std::abs(star.all.mean_angular_deg() - theta.all.mean_angular_deg()), 0.5);
}
#endif

}  // namespace
}  // namespace pdtrack
