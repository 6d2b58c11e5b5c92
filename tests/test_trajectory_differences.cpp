// The desired motion's finite differences (paper eq. 13; trajectory.hpp)
// reproduce analytic velocities and accelerations of a synthetic rotation and
// translation to the expected order of accuracy, in the joint-space and the
// world forms, for both difference schemes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "dynamics/kinematics.hpp"
#include "control/trajectory.hpp"
#include "model/state_difference.hpp"
#include "test_support.hpp"
#include "math/rotation.hpp"

namespace pdtrack {
namespace {

// A scalar signal and its first two derivatives.
struct Wave {
  double amp, freq, phase, drift = 0;
  double f(double t) const { return amp * std::sin(freq * t + phase) + drift * t * t; }
  double d1(double t) const { return amp * freq * std::cos(freq * t + phase) + 2 * drift * t; }
  double d2(double t) const { return -amp * freq * freq * std::sin(freq * t + phase) + 2 * drift; }
};

Vec3 unit(double x, double y, double z) { return glm::normalize(Vec3(x, y, z)); }

// Every rotation is exp(phi1 u1) exp(phi2 u2): two axes, so the angular
// velocity turns in both frames and a frame mix-up would show.
struct TwoAxis {
  Vec3 u1, u2;
  Wave p1, p2;
  Quat q(double t) const { return quat_from_rotation_vector(p1.f(t) * u1) * quat_from_rotation_vector(p2.f(t) * u2); }
  // Angular velocity in the rotated (child) frame and its component derivative.
  Vec3 omega_body(double t) const {
    const Quat r2 = quat_from_rotation_vector(p2.f(t) * u2);
    return p1.d1(t) * (glm::conjugate(r2) * u1) + p2.d1(t) * u2;
  }
  Vec3 omega_body_dot(double t) const {
    const Quat r2 = quat_from_rotation_vector(p2.f(t) * u2);
    const Vec3 a = glm::conjugate(r2) * u1;
    return p1.d2(t) * a - p1.d1(t) * glm::cross(p2.d1(t) * u2, a) + p2.d2(t) * u2;
  }
  // In the parent (world, for the root) frame: R omega_body; its derivative R (omega_body_dot), as omega x omega = 0.
  Vec3 omega_world(double t) const { return q(t) * omega_body(t); }
  Vec3 omega_world_dot(double t) const { return q(t) * omega_body_dot(t); }
};

struct Synthetic {
  std::array<Wave, 3> position;
  std::vector<TwoAxis> rotation;  // per body

  explicit Synthetic(int bodies) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (auto& w : position) w = {0.3 * u(rng), 2 + u(rng), 3 * u(rng), 0.2 * u(rng)};
    for (int b = 0; b < bodies; ++b)
      rotation.push_back({unit(u(rng), u(rng), u(rng)), unit(u(rng), u(rng), u(rng)),
                          {0.6 * u(rng), 2 + 2 * u(rng), 3 * u(rng), 0.1 * u(rng)},
                          {0.6 * u(rng), 2 + 2 * u(rng), 3 * u(rng), 0.0}});
  }
  State state(const Model& m, double t) const {
    State s = State::zero(m);
    for (int k = 0; k < 3; ++k) s.root_position_world_m[k] = position[static_cast<size_t>(k)].f(t);
    for (int b = 0; b < m.body_count(); ++b) s.rotation[static_cast<size_t>(b)] = rotation[static_cast<size_t>(b)].q(t);
    return s;
  }
  // Joint-space velocity and acceleration (state.hpp layout).
  std::vector<double> velocity(const Model& m, double t) const {
    std::vector<double> v(static_cast<size_t>(m.dof()));
    set_block3(v, 0, rotation[0].omega_world(t));
    set_block3(v, 3, Vec3(position[0].d1(t), position[1].d1(t), position[2].d1(t)));
    for (int b = 1; b < m.body_count(); ++b) set_block3(v, Model::dof_offset(b), rotation[static_cast<size_t>(b)].omega_body(t));
    return v;
  }
  std::vector<double> acceleration(const Model& m, double t) const {
    std::vector<double> a(static_cast<size_t>(m.dof()));
    set_block3(a, 0, rotation[0].omega_world_dot(t));
    set_block3(a, 3, Vec3(position[0].d2(t), position[1].d2(t), position[2].d2(t)));
    for (int b = 1; b < m.body_count(); ++b) set_block3(a, Model::dof_offset(b), rotation[static_cast<size_t>(b)].omega_body_dot(t));
    return a;
  }
};

double max_abs_diff(std::span<const double> a, std::span<const double> b) {
  double m = 0;
  for (size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}

// Largest errors over the interior frames against the analytic values at
// t_n + shift * h (shift: where the difference is centred).
struct Errors {
  double velocity = 0, acceleration = 0, world_omega = 0, world_velocity = 0;
};
Errors errors(const Model& model, const Synthetic& s, double rate, Differences d, double v_shift, double a_shift) {
  const double h = 1.0 / rate, T = 2.0;
  std::vector<State> frames;
  for (int n = 0; n * h <= T + 1e-12; ++n) frames.push_back(s.state(model, n * h));
  const Trajectory traj(model, frames, rate, d);
  Errors e;
  std::vector<BodyPose> poses(static_cast<size_t>(model.body_count()));
  std::vector<BodyVelocity> vel(poses.size());
  for (int n = 3; n + 4 < traj.frame_count(); ++n) {
    const TrajectorySample x = traj.sample(n);
    const double tv = (n + v_shift) * h, ta = (n + a_shift) * h;
    e.velocity = std::max(e.velocity, max_abs_diff(x.state->velocity, s.velocity(model, tv)));
    e.acceleration = std::max(e.acceleration, max_abs_diff(x.acceleration, s.acceleration(model, ta)));
    // World form: the analytic world velocities at tv, from the analytic joint velocities.
    State at = s.state(model, tv);
    at.velocity = s.velocity(model, tv);
    forward_kinematics(model, at, poses);
    body_velocities(model, at, poses, vel);
    for (size_t b = 0; b < poses.size(); ++b) {
      e.world_omega = std::max(e.world_omega, glm::length(x.velocities[b].omega_world - vel[b].omega_world));
      e.world_velocity = std::max(e.world_velocity, glm::length(x.velocities[b].origin_velocity_world - vel[b].origin_velocity_world));
    }
  }
  return e;
}

// Halving the step divides a p-th order error by 2^p.
void expect_order(double coarse, double fine, double p, const char* what) {
  const double ratio = coarse / fine;
  EXPECT_GT(ratio, 0.85 * std::pow(2.0, p)) << what << ": errors " << coarse << " -> " << fine;
  EXPECT_LT(ratio, 1.15 * std::pow(2.0, p)) << what << ": errors " << coarse << " -> " << fine;
}

TEST(TrajectoryDifferences, PaperForwardDifferencesAreFirstOrderAtTheFrameAndSecondOrderAtTheMidpoint) {
  const Model model = test::default_human();
  const Synthetic s(model.body_count());
  // Against the values at t_n: first order.
  const Errors a = errors(model, s, 100, Differences::paper, 0.0, 0.0), b = errors(model, s, 200, Differences::paper, 0.0, 0.0);
  expect_order(a.velocity, b.velocity, 1, "velocity at t_n");
  expect_order(a.acceleration, b.acceleration, 1, "acceleration at t_n");
  expect_order(a.world_omega, b.world_omega, 1, "world angular velocity at t_n");
  expect_order(a.world_velocity, b.world_velocity, 1, "world origin velocity at t_n");
  // (theta_{n+1} - theta_n) / h is theta' at t_n + h/2 to second order;
  // (theta_{n+2} - 2 theta_{n+1} + theta_n) / h^2 is theta'' at t_n + h.
  const Errors c = errors(model, s, 100, Differences::paper, 0.5, 1.0), d = errors(model, s, 200, Differences::paper, 0.5, 1.0);
  expect_order(c.velocity, d.velocity, 2, "velocity at t_n + h/2");
  expect_order(c.acceleration, d.acceleration, 2, "acceleration at t_n + h");
  expect_order(c.world_omega, d.world_omega, 2, "world angular velocity at t_n + h/2");
  expect_order(c.world_velocity, d.world_velocity, 2, "world origin velocity at t_n + h/2");
  // And small in absolute terms at the paper's 0.01 s.
  EXPECT_LT(c.velocity, 0.01);
  EXPECT_LT(c.acceleration, 0.05);
}

TEST(TrajectoryDifferences, AlignedDifferencesAreBackwardVelocitiesAndCentralAccelerations) {
  const Model model = test::default_human();
  const Synthetic s(model.body_count());
  // Backward velocity: theta' at t_n - h/2 to second order; central second difference at t_n.
  const Errors a = errors(model, s, 100, Differences::aligned, -0.5, 0.0), b = errors(model, s, 200, Differences::aligned, -0.5, 0.0);
  expect_order(a.velocity, b.velocity, 2, "velocity at t_n - h/2");
  expect_order(a.acceleration, b.acceleration, 2, "acceleration at t_n");
  expect_order(a.world_omega, b.world_omega, 2, "world angular velocity at t_n - h/2");
  expect_order(a.world_velocity, b.world_velocity, 2, "world origin velocity at t_n - h/2");
  const Errors c = errors(model, s, 100, Differences::aligned, 0.0, 0.0), d = errors(model, s, 200, Differences::aligned, 0.0, 0.0);
  expect_order(c.velocity, d.velocity, 1, "velocity at t_n");
}

TEST(TrajectoryDifferences, ConfigurationDifferenceInvertsTheExponentialStep) {
  // b = a (+) h v with the conventions of state.hpp: the root turns in the
  // world frame, the joints in the child frame.
  const Model model = test::default_human();
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const State a = test::random_state(model, rng);
    const std::vector<double> v = test::random_vector(model.dof(), rng, 4.0);
    const double h = 0.01 * (1 + trial);
    State b = a;
    b.rotation[0] = quat_from_rotation_vector(h * block3(v, 0)) * a.rotation[0];
    b.root_position_world_m = a.root_position_world_m + h * block3(v, 3);
    for (int i = 1; i < model.body_count(); ++i)
      b.rotation[static_cast<size_t>(i)] = a.rotation[static_cast<size_t>(i)] * quat_from_rotation_vector(h * block3(v, Model::dof_offset(i)));
    std::vector<double> got(static_cast<size_t>(model.dof()));
    configuration_difference(model, a, b, h, got);
    EXPECT_LT(max_abs_diff(got, v), 1e-9) << "h = " << h;
  }
}

}  // namespace
}  // namespace pdtrack
