// The measured state q (measurement.hpp): poses by forward kinematics and
// velocities by the paper's first-order backward differences of the measured
// transforms (sec. 4.1), in the joint-space and the world forms, against a
// known smooth motion whose velocities are known in closed form; the
// simulator's own velocities on request and on the first tick; and the
// backward difference as what a tracker runs by default.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "closed_forms.hpp"
#include "control/measurement.hpp"
#include "pdtrack/tracker.hpp"
#include "synthetic_motion.hpp"
#include "test_support.hpp"

namespace pdtrack {
namespace {

using test::kinematics;
using test::Kinematics;
using test::log_rotation;
using test::matrix;
using test::max_difference;

struct Wave {
  double amp, freq, phase;
  double f(double t) const { return amp * std::sin(freq * t + phase); }
  double d1(double t) const { return amp * freq * std::cos(freq * t + phase); }
};

// A known motion of every joint: Q(t) = exp(a(t) u1) exp(b(t) u2), two axes so
// that the rate turns in both frames; the root also translates. Its
// velocities in the layout of state.hpp, in closed form: a joint's relative
// rate in the child frame is a' exp(-b u2) u1 + b' u2; the root's is in the
// world frame, Q (that).
struct KnownMotion {
  std::vector<Vec3> u1, u2;
  std::vector<Wave> a, b;
  std::array<Wave, 3> position;

  explicit KnownMotion(int bodies) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (auto& w : position) w = {0.3 * u(rng), 2 + u(rng), 3 * u(rng)};
    for (int k = 0; k < bodies; ++k) {
      u1.push_back(glm::normalize(Vec3(u(rng), u(rng), u(rng))));
      u2.push_back(glm::normalize(Vec3(u(rng), u(rng), u(rng))));
      a.push_back({0.6 * u(rng), 3 + 2 * u(rng), 3 * u(rng)});
      b.push_back({0.6 * u(rng), 3 + 2 * u(rng), 3 * u(rng)});
    }
  }
  State at(const Model& m, double t) const {
    State s = State::zero(m);
    for (int k = 0; k < 3; ++k) {
      s.root_position_world_m[k] = position[static_cast<size_t>(k)].f(t);
      s.velocity[static_cast<size_t>(3 + k)] = position[static_cast<size_t>(k)].d1(t);
    }
    for (size_t i = 0; i < s.rotation.size(); ++i) {
      const Quat second = glm::angleAxis(b[i].f(t), u2[i]);
      s.rotation[i] = glm::angleAxis(a[i].f(t), u1[i]) * second;
      Vec3 rate_body = a[i].d1(t) * (glm::conjugate(second) * u1[i]) + b[i].d1(t) * u2[i];
      if (i == 0) rate_body = s.rotation[0] * rate_body;  // the root's rate is in the world frame
      set_block3(s.velocity, Model::dof_offset(static_cast<int>(i)), rate_body);
    }
    return s;
  }
};

// The largest difference between two velocity sets, joint space and world.
struct VelocityGap {
  double joint = 0, world = 0;
};
VelocityGap gap(const Model& model, const Measurement& m, const State& s, const Kinematics& k) {
  VelocityGap g;
  for (int i = 0; i < model.body_count(); ++i) {
    const auto u = static_cast<size_t>(i);
    g.joint = std::max(g.joint, max_difference(block3(m.state.velocity, Model::dof_offset(i)),
                                               block3(s.velocity, Model::dof_offset(i))));
    if (i == 0) g.joint = std::max(g.joint, max_difference(block3(m.state.velocity, 3), block3(s.velocity, 3)));
    g.world = std::max(g.world, std::max(max_difference(m.velocities[u].omega_world, k.omega[u]),
                                         max_difference(m.velocities[u].origin_velocity_world, k.v[u])));
  }
  return g;
}

class Measure : public ::testing::Test {
 protected:
  Model human = test::default_human();
  KnownMotion motion{human.body_count()};
  static constexpr double t = 0.37;

  // measure() at t with a previous measurement at t - h. The simulator
  // reports the exact velocity at t (a distinct value, to tell it apart).
  Measurement backward(double h, VelocitySource source = VelocitySource::backward_difference) const {
    Measurement previous(human), current(human);
    measure(human, motion.at(human, t - h), VelocitySource::simulator, nullptr, h, previous);
    measure(human, motion.at(human, t), source, &previous, h, current);
    return current;
  }
};

// The definition, term by term: joints log(Q_{n-1}^T Q_n) / h (child frame),
// the root log(R_n R_{n-1}^T) / h and (p_n - p_{n-1}) / h (world), every
// body's world rate log(R_n R_{n-1}^T) / h and origin velocity (p_n - p_{n-1}) / h.
TEST_F(Measure, BackwardDifferencesAreThoseOfTheMeasuredTransforms) {
  const double h = 0.01;
  const State before = motion.at(human, t - h), now = motion.at(human, t);
  const Kinematics k0 = kinematics(human, before), k1 = kinematics(human, now);
  const Measurement m = backward(h);
  EXPECT_EQ(m.state.rotation, now.rotation);
  EXPECT_EQ(m.state.root_position_world_m, now.root_position_world_m);
  for (int i = 0; i < human.body_count(); ++i) {
    const auto u = static_cast<size_t>(i);
    EXPECT_LT(max_difference(matrix(m.poses[u].world_from_body) * Vec3(1, 2, 3), k1.R[u] * Vec3(1, 2, 3)), 1e-12) << i;
    EXPECT_LT(max_difference(m.poses[u].origin_world_m, k1.p[u]), 1e-12) << i;
    const Vec3 joint_rate = i == 0 ? log_rotation(k1.R[0] * glm::transpose(k0.R[0])) / h
                                   : log_rotation(glm::transpose(matrix(before.rotation[u])) * matrix(now.rotation[u])) / h;
    EXPECT_LT(max_difference(block3(m.state.velocity, Model::dof_offset(i)), joint_rate), 1e-10) << i;
    EXPECT_LT(max_difference(m.velocities[u].omega_world, log_rotation(k1.R[u] * glm::transpose(k0.R[u])) / h), 1e-10) << i;
    EXPECT_LT(max_difference(m.velocities[u].origin_velocity_world, (k1.p[u] - k0.p[u]) / h), 1e-10) << i;
  }
  EXPECT_LT(max_difference(block3(m.state.velocity, 3), (k1.p[0] - k0.p[0]) / h), 1e-10);
}

// Against the known motion: a backward difference over [t - h, t] is the
// velocity at t - h/2 to second order (halving h quarters the error) and the
// velocity at t to first order only; so it differs from what the simulator
// reports (the exact velocity at t) by about h/2 times the acceleration.
TEST_F(Measure, BackwardDifferencesAreTheVelocitiesHalfATickBack) {
  VelocityGap mid[2], end[2];
  for (int k = 0; k < 2; ++k) {
    const double h = k == 0 ? 0.01 : 0.005;
    const Measurement m = backward(h);
    const State at_mid = motion.at(human, t - h / 2), at_end = motion.at(human, t);
    mid[k] = gap(human, m, at_mid, kinematics(human, at_mid));
    end[k] = gap(human, m, at_end, kinematics(human, at_end));
    std::printf("h = %.3f s: joint-space gap %.2e at t - h/2, %.2e at t; world %.2e, %.2e\n", h, mid[k].joint,
                end[k].joint, mid[k].world, end[k].world);
  }
  EXPECT_GT(mid[0].joint / mid[1].joint, 3.4);  // second order: 4
  EXPECT_LT(mid[0].joint / mid[1].joint, 4.6);
  EXPECT_GT(mid[0].world / mid[1].world, 3.4);
  EXPECT_LT(mid[0].world / mid[1].world, 4.6);
  EXPECT_GT(end[0].joint / end[1].joint, 1.7);  // first order: 2
  EXPECT_LT(end[0].joint / end[1].joint, 2.3);
  EXPECT_GT(end[0].world / end[1].world, 1.7);
  EXPECT_LT(end[0].world / end[1].world, 2.3);
  // At the paper's 0.01 s, the difference from the exact velocity at t is
  // tens of times the difference from the one at t - h/2.
  EXPECT_GT(end[0].joint, 20 * mid[0].joint);
  EXPECT_GT(end[0].world, 20 * mid[0].world);
  EXPECT_GT(end[0].joint, 0.01);
}

// VelocitySource::simulator, and the first tick of either (no previous
// measurement): the simulator's generalised velocities as given, and the
// world velocities of the bodies that they imply.
TEST_F(Measure, TheSimulatorsVelocitiesWhenAskedAndOnTheFirstTick) {
  const State now = motion.at(human, t);
  const Kinematics k = kinematics(human, now);
  Measurement first(human);
  measure(human, now, VelocitySource::backward_difference, nullptr, 0.01, first);
  const Measurement asked = backward(0.01, VelocitySource::simulator);
  for (const Measurement* m : {static_cast<const Measurement*>(&first), &asked}) {
    EXPECT_EQ(m->state.velocity, now.velocity);
    const VelocityGap g = gap(human, *m, now, k);
    EXPECT_LT(g.world, 1e-12);
  }
}

// The paper's backward differences are what a tracker runs unless told
// otherwise: its second tick's measurement is the difference of the first two
// measured states, not Bullet's velocity of the second; asked for the
// simulator's, it is Bullet's.
TEST(MeasureInATracker, BackwardDifferencesByDefaultAndTheSimulatorsWhenAsked) {
  EXPECT_EQ(TrackerSettings{}.velocity, VelocitySource::backward_difference);
  const RetargetedMotion clip = test::synthetic_motion(1.0, 0.5);
  for (VelocitySource source : {VelocitySource::backward_difference, VelocitySource::simulator}) {
    PhysicsWorld world;
    TrackerSettings s;
    if (source == VelocitySource::simulator) s.velocity = source;
    Tracker tracker(world, prepare_motion(clip), s);
    world.step();  // measures the start state (the simulator's velocities: no previous one)
    const Measurement first = tracker.last_measurement();
    State bullet;
    tracker.character().read_state(bullet);  // what the second tick will read
    world.step();
    const Measurement& second = tracker.last_measurement();
    ASSERT_EQ(second.state.rotation, bullet.rotation);
    const double h = world.tick_s();
    double to_difference = 0, to_bullet = 0;
    const Kinematics kb = kinematics(tracker.simulated_model(), bullet);
    for (int i = 0; i < tracker.simulated_model().body_count(); ++i) {
      const auto u = static_cast<size_t>(i);
      const Vec3 omega = log_rotation(matrix(second.poses[u].world_from_body) *
                                      glm::transpose(matrix(first.poses[u].world_from_body))) / h;
      const Vec3 v = (second.poses[u].origin_world_m - first.poses[u].origin_world_m) / h;
      to_difference = std::max(to_difference, std::max(max_difference(second.velocities[u].omega_world, omega),
                                                       max_difference(second.velocities[u].origin_velocity_world, v)));
      to_bullet = std::max(to_bullet, std::max(max_difference(second.velocities[u].omega_world, kb.omega[u]),
                                               max_difference(second.velocities[u].origin_velocity_world, kb.v[u])));
    }
    std::printf("%s: world velocities within %.2e of the backward difference, %.2e of Bullet's\n",
                std::string(to_string(source)).c_str(), to_difference, to_bullet);
    if (source == VelocitySource::backward_difference) {
      EXPECT_LT(to_difference, 1e-9);
      EXPECT_GT(to_bullet, 1e-4);
    } else {
      EXPECT_EQ(second.state.velocity, bullet.velocity);
      EXPECT_LT(to_bullet, 1e-12);
      EXPECT_GT(to_difference, 1e-4);
    }
  }
}

}  // namespace
}  // namespace pdtrack
