// The controller of eq. (11) (controller.hpp), term by term:
//   tau = ID(q, qdot, thetaddot + kp e + kv edot)
// the feed-forward alone (no error), the proportional term alone (a still
// target, a displaced measured pose at rest), the derivative term alone (the
// target pose, measured moving) and all three at once, each with per-body
// gains, on the 18-body human with the Local method, whose e and edot are
// worked out here in closed form (eq. 3). The commanded acceleration is
// checked, and the torque is inverse dynamics of it at the MEASURED state.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "closed_forms.hpp"
#include "control/controller.hpp"
#include "pdtrack/human.hpp"
#include "test_support.hpp"

namespace pdtrack {
namespace {

using test::kinematics;
using test::log_rotation;
using test::matrix;

constexpr double kp = 150.0, kv = 20.0;              // not critically damped: kp and kv are told apart
constexpr double kp_forearm = 90.0, kv_shank = 7.0;  // per-body overrides

Gains test_gains() {
  Gains g;
  g.kp = kp;
  g.kv = kv;
  g.kp_per_body.assign(18, -1.0);
  g.kv_per_body.assign(18, -1.0);
  g.kp_per_body[left_forearm] = kp_forearm;
  g.kv_per_body[right_shank] = kv_shank;
  return g;
}
double kp_of(int i) { return i == left_forearm ? kp_forearm : kp; }
double kv_of(int i) { return i == right_shank ? kv_shank : kv; }

// The Local error in closed form (eq. 3), every joint: the root
// [log(R_theta R_q^T), p_theta - p_q] and its rates in the world frame; a
// joint log(E), E omega_theta - omega_q with E = Q_q^T Q_theta.
void local_error(const State& d, const State& q, std::vector<double>& e, std::vector<double>& edot) {
  e.assign(d.velocity.size(), 0.0);
  edot.assign(d.velocity.size(), 0.0);
  set_block3(e, 0, log_rotation(matrix(d.rotation[0]) * glm::transpose(matrix(q.rotation[0]))));
  set_block3(e, 3, d.root_position_world_m - q.root_position_world_m);
  set_block3(edot, 0, block3(d.velocity, 0) - block3(q.velocity, 0));
  set_block3(edot, 3, block3(d.velocity, 3) - block3(q.velocity, 3));
  for (size_t i = 1; i < d.rotation.size(); ++i) {
    const int o = Model::dof_offset(static_cast<int>(i));
    const Mat3 E = glm::transpose(matrix(q.rotation[i])) * matrix(d.rotation[i]);
    set_block3(e, o, log_rotation(E));
    set_block3(edot, o, E * block3(d.velocity, o) - block3(q.velocity, o));
  }
}

class ControllerTerms : public ::testing::Test {
 protected:
  Model human = test::default_human();
  std::mt19937_64 rng{91};
  Gains gains = test_gains();
  std::vector<double> tau = std::vector<double>(57);
  ControllerWorkspace workspace{human};

  // Runs the controller on (desired sample, measured state) with the Local
  // method and checks: the commanded acceleration is `expected_qdd`; the
  // torques are ID of it at the measured state (and not at the desired one).
  void check(const TrajectorySample& desired, const Trajectory& t, const State& measured,
             const std::vector<double>& expected_qdd, const char* what) {
    const test::Kinematics k = kinematics(human, measured);
    Measurement m(human);
    m.state = measured;
    m.poses = k.poses;
    m.velocities = k.velocities;
    tracking_torques(human, t, desired, m, ErrorSettings{}, gains, workspace, tau);
    const auto qdd = workspace.commanded_acceleration();
    double worst = 0, size = 0;
    for (size_t n = 0; n < expected_qdd.size(); ++n) {
      worst = std::max(worst, std::abs(qdd[n] - expected_qdd[n]));
      size = std::max(size, std::abs(expected_qdd[n]));
    }
    EXPECT_LT(worst, 1e-10 * (1 + size)) << what << ": commanded acceleration";
    EXPECT_GT(size, 1.0) << what << ": the term under test must be felt";
    std::vector<double> id(57), id_desired(57);
    RneaWorkspace r(human);
    rnea(human, measured, expected_qdd, r, id);
    rnea(human, *desired.state, expected_qdd, r, id_desired);
    double tau_gap = 0, state_gap = 0, tau_size = 0;
    for (size_t n = 0; n < id.size(); ++n) {
      tau_gap = std::max(tau_gap, std::abs(tau[n] - id[n]));
      state_gap = std::max(state_gap, std::abs(id_desired[n] - id[n]));
      tau_size = std::max(tau_size, std::abs(id[n]));
    }
    EXPECT_LT(tau_gap, 1e-9 * tau_size) << what << ": torques";
    EXPECT_GT(state_gap, 1e-3 * tau_size) << what << ": ID at the desired state would be told apart";
  }
};

// No error (the measured state is the desired one): thetaddot alone.
TEST_F(ControllerTerms, FeedForwardAloneWhenThereIsNoError) {
  std::vector<State> frames;
  for (int k = 0; k < 4; ++k) frames.push_back(test::random_state(human, rng, 0.8, 0.0));
  const Trajectory t(human, frames, 100.0);
  const TrajectorySample d = t.sample(1);
  const std::vector<double> expected(d.acceleration.begin(), d.acceleration.end());
  // The measured state is the desired one (so check()'s last test, ID at the
  // measured state rather than the desired, is the other tests' to make).
  State measured = *d.state;
  Measurement m(human);
  const test::Kinematics k = kinematics(human, measured);
  m.state = measured;
  m.poses = k.poses;
  m.velocities = k.velocities;
  tracking_torques(human, t, d, m, ErrorSettings{}, gains, workspace, tau);
  double worst = 0, size = 0;
  for (size_t n = 0; n < expected.size(); ++n) {
    worst = std::max(worst, std::abs(workspace.commanded_acceleration()[n] - expected[n]));
    size = std::max(size, std::abs(expected[n]));
  }
  EXPECT_GT(size, 100.0);  // 0.01 s between random frames: large accelerations
  EXPECT_LT(worst, 1e-9 * size);
  std::vector<double> id(57);
  RneaWorkspace r(human);
  rnea(human, measured, expected, r, id);
  for (size_t n = 0; n < id.size(); ++n) EXPECT_NEAR(tau[n], id[n], 1e-9 * (1 + std::abs(id[n]))) << n;
}

// A still target and a displaced pose at rest: kp e alone, per body.
TEST_F(ControllerTerms, ProportionalTermAloneForADisplacedPoseAtRest) {
  const State target = test::random_state(human, rng, 0.8, 0.0);
  const Trajectory t(human, {target, target, target}, 100.0);
  State measured = test::random_state(human, rng, 0.8, 0.0);
  measured.rotation[0] = glm::angleAxis(0.4, glm::normalize(Vec3(1, -2, 1))) * target.rotation[0];
  std::vector<double> e, edot;
  local_error(target, measured, e, edot);
  std::vector<double> expected(57);
  for (int i = 0; i < 18; ++i)
    for (int n = Model::dof_offset(i); n < Model::dof_offset(i) + (i == 0 ? 6 : 3); ++n)
      expected[static_cast<size_t>(n)] = kp_of(i) * e[static_cast<size_t>(n)];
  check(t.sample(1), t, measured, expected, "kp e");
}

// The target pose, measured moving, a still target: kv edot = -kv qdot alone.
TEST_F(ControllerTerms, DerivativeTermAloneForTheTargetPoseMoving) {
  const State target = test::random_state(human, rng, 0.8, 0.0);
  const Trajectory t(human, {target, target, target}, 100.0);
  State measured = target;
  measured.velocity = test::random_vector(57, rng, 2.0);
  std::vector<double> expected(57);
  for (int i = 0; i < 18; ++i)
    for (int n = Model::dof_offset(i); n < Model::dof_offset(i) + (i == 0 ? 6 : 3); ++n)
      expected[static_cast<size_t>(n)] = -kv_of(i) * measured.velocity[static_cast<size_t>(n)];
  check(t.sample(1), t, measured, expected, "kv edot");
}

// Everything at once: a moving target, a displaced and moving measured state.
TEST_F(ControllerTerms, AllThreeTermsTogether) {
  std::vector<State> frames;
  for (int k = 0; k < 4; ++k) frames.push_back(test::random_state(human, rng, 0.5, 0.0));
  const Trajectory t(human, frames, 100.0);
  const TrajectorySample d = t.sample(1);
  State measured = *d.state;
  for (size_t i = 0; i < measured.rotation.size(); ++i)
    measured.rotation[i] = measured.rotation[i] * glm::angleAxis(0.2, glm::normalize(Vec3(1.0, 0.5, -0.3 * double(i))));
  measured.root_position_world_m += Vec3(0.03, -0.02, 0.01);
  const std::vector<double> dv = test::random_vector(57, rng, 2.0);
  for (size_t n = 0; n < dv.size(); ++n) measured.velocity[n] += dv[n];
  std::vector<double> e, edot;
  local_error(*d.state, measured, e, edot);
  std::vector<double> expected(57);
  double p = 0, v = 0;
  for (int i = 0; i < 18; ++i)
    for (int n = Model::dof_offset(i); n < Model::dof_offset(i) + (i == 0 ? 6 : 3); ++n) {
      const auto u = static_cast<size_t>(n);
      expected[u] = d.acceleration[u] + kp_of(i) * e[u] + kv_of(i) * edot[u];
      p = std::max(p, std::abs(kp_of(i) * e[u]));
      v = std::max(v, std::abs(kv_of(i) * edot[u]));
    }
  EXPECT_GT(p, 10.0);
  EXPECT_GT(v, 10.0);
  check(d, t, measured, expected, "thetaddot + kp e + kv edot");
}

}  // namespace
}  // namespace pdtrack
