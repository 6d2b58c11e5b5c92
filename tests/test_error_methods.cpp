// The paper's figures as tests on small chains (Fig. 1-3), and the
// properties that pin down the error methods' frames and signs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "control/controller.hpp"
#include "control/state_error.hpp"
#include "test_support.hpp"
#include "math/rotation.hpp"

namespace pdtrack {
namespace {

// A vertical chain: a free root and `links` spherical links, each 1 m long
// along its parent's +z, light uniform rods.
Model chain(int links) {
  std::vector<Body> bodies(static_cast<size_t>(links + 1));
  for (int i = 0; i <= links; ++i) {
    Body& b = bodies[static_cast<size_t>(i)];
    b.name = "b";
    b.name += std::to_string(i);
    b.parent = i - 1;
    b.origin_in_parent_m = i == 0 ? Vec3(0) : Vec3(0, 0, 1);
    b.length_m = 1.0;
    b.mass_kg = 1.0;
    b.com_m = Vec3(0, 0, 0.5);
    b.inertia_com_kgm2 = Vec3(0.09, 0.09, 0.01);
  }
  return Model(std::move(bodies));
}

// The desired motion held at `desired` (three identical frames).
Trajectory still(const Model& m, const State& desired) { return Trajectory(m, {desired, desired, desired}, 100.0); }

Measurement measured_at(const Model& m, const State& s) {
  Measurement out(m);
  measure(m, s, VelocitySource::simulator, nullptr, 0.01, out);
  return out;
}

struct Errors {
  std::vector<double> e, edot;
};
Errors errors(const Model& m, const Trajectory& t, const TrajectorySample& d, const Measurement& q,
              ErrorSettings settings, std::span<CompensationTarget> comp = {}) {
  Errors r{std::vector<double>(static_cast<size_t>(m.dof())), std::vector<double>(static_cast<size_t>(m.dof()))};
  state_error(m, t, d, q, settings, r.e, r.edot, comp);
  return r;
}
ErrorSettings method(ErrorMethod m) {
  ErrorSettings s;
  s.method = m;
  return s;
}

constexpr double tol = 1e-12;

// Fig. 1: error only at the supporting joint j1. The local error of the
// supported joint j2 is zero; its world error is not.
TEST(PaperFigures, Figure1LocalErrorIgnoresErrorAtSupportingJoints) {
  const Model m = chain(2);
  const State desired = State::zero(m);
  State q = desired;
  q.rotation[1] = quat_from_rotation_vector(Vec3(0.3, 0, 0));  // joint 1 off by 0.3 rad
  const Trajectory t = still(m, desired);
  const Measurement meas = measured_at(m, q);
  const Errors local = errors(m, t, t.sample(0), meas, method(ErrorMethod::local));
  const Errors world = errors(m, t, t.sample(0), meas, method(ErrorMethod::world));
  const int j2 = Model::dof_offset(2);
  EXPECT_NEAR(glm::length(block3(local.e, j2)), 0.0, tol);
  EXPECT_NEAR(glm::length(block3(world.e, j2)), 0.3, tol);
  // Both see the same error at j1 itself (its parent, the root, is exact).
  EXPECT_NEAR(glm::length(block3(local.e, Model::dof_offset(1)) - block3(world.e, Model::dof_offset(1))), 0.0, tol);
}

// Fig. 2: the World error counter-rotates joint 2 against the rotation it
// accumulated from j1, and is zero once body 2's world orientation matches,
// although its origin then still carries a linear error.
TEST(PaperFigures, Figure2WorldErrorRemovesAccumulatedRotation) {
  const Model m = chain(2);
  const State desired = State::zero(m);
  const Trajectory t = still(m, desired);
  State q = desired;
  q.rotation[1] = quat_from_rotation_vector(Vec3(0.3, 0, 0));
  const Errors before = errors(m, t, t.sample(0), measured_at(m, q), method(ErrorMethod::world));
  // Joint 2's command turns it by -0.3 rad about x (in its own frame).
  EXPECT_NEAR(glm::length(block3(before.e, Model::dof_offset(2)) - Vec3(-0.3, 0, 0)), 0.0, tol);
  q.rotation[2] = quat_from_rotation_vector(Vec3(-0.3, 0, 0));  // j2 compensates, as in the figure
  const Measurement meas = measured_at(m, q);
  const Errors after = errors(m, t, t.sample(0), meas, method(ErrorMethod::world));
  EXPECT_NEAR(glm::length(block3(after.e, Model::dof_offset(2))), 0.0, tol);
  EXPECT_GT(glm::length(meas.poses[2].origin_world_m - t.sample(0).poses[2].origin_world_m), 0.2);
}

// Fig. 3: with the origin of body 1 displaced (an error at j1), Linear
// Compensation's theta'_2 drawn from the measured origin of body 2 points
// its +z at z_2, the desired origin of body 3, at the distance d_2.
TEST(PaperFigures, Figure3CompensatedAxisPointsAtTheTargetPoint) {
  const Model m = chain(3);
  const State desired = State::zero(m);
  const Trajectory t = still(m, desired);
  State q = desired;
  q.rotation[1] = quat_from_rotation_vector(Vec3(0.25, 0.1, 0));
  const Measurement meas = measured_at(m, q);
  std::vector<CompensationTarget> comp(4);
  errors(m, t, t.sample(0), meas, method(ErrorMethod::linear_compensation), comp);
  const BodyPose& theta2 = t.sample(0).poses[2];
  ASSERT_TRUE(comp[2].active);
  EXPECT_NEAR(glm::length(comp[2].target_world_m - t.sample(0).poses[3].origin_world_m), 0.0, tol);
  EXPECT_NEAR(glm::length(comp[2].target_world_m - theta2.origin_world_m), m.body(2).length_m, tol);
  const Vec3 axis = comp[2].compensated * Vec3(0, 0, 1);
  const Vec3 to_target = glm::normalize(comp[2].target_world_m - meas.poses[2].origin_world_m);
  EXPECT_NEAR(glm::length(axis - to_target), 0.0, 1e-12);
  // Leaves keep the World error: no compensation at body 3.
  EXPECT_FALSE(comp[3].active);
}

class RandomStates : public ::testing::Test {
 protected:
  Model model = test::default_human();
  std::mt19937_64 rng{2024};
};

TEST_F(RandomStates, BetaZeroMakesLinearCompensationEqualWorldOnEveryJoint) {
  for (int trial = 0; trial < 20; ++trial) {
    const State d = test::random_state(model, rng, 0.8, 2.0);
    const State q = test::random_state(model, rng, 0.8, 2.0);
    const Trajectory t(model, {d, d, d}, 100.0);
    const Measurement meas = measured_at(model, q);
    ErrorSettings lc = method(ErrorMethod::linear_compensation);
    lc.beta = 0.0;
    const Errors a = errors(model, t, t.sample(0), meas, lc);
    const Errors b = errors(model, t, t.sample(0), meas, method(ErrorMethod::world));
    for (size_t k = 0; k < a.e.size(); ++k) {
      EXPECT_EQ(a.e[k], b.e[k]) << k;  // bit for bit
      EXPECT_EQ(a.edot[k], b.edot[k]) << k;
    }
  }
}

TEST_F(RandomStates, ZeroErrorGivesInverseDynamicsOfTheFeedForwardForEveryMethod) {
  std::vector<State> frames;
  for (int k = 0; k < 4; ++k) frames.push_back(test::random_state(model, rng, 0.8, 0.0));
  const Trajectory t(model, frames, 100.0);
  const TrajectorySample d = t.sample(1);
  // The measurement is the desired state itself, in every form.
  Measurement meas(model);
  meas.state = *d.state;
  meas.poses.assign(d.poses.begin(), d.poses.end());
  meas.velocities.assign(d.velocities.begin(), d.velocities.end());
  std::vector<double> tau(static_cast<size_t>(model.dof())), tau_id(tau.size());
  RneaWorkspace rws(model);
  rnea(model, *d.state, d.acceleration, rws, tau_id);
  ControllerWorkspace cws(model);
  for (ErrorMethod m : {ErrorMethod::local, ErrorMethod::world, ErrorMethod::linear_compensation}) {
    for (ReferenceFrame ref : {ReferenceFrame::world, ReferenceFrame::root}) {
      ErrorSettings s = method(m);
      s.reference = ref;
      tracking_torques(model, t, d, meas, s, Gains{}, cws, tau);
      double worst_e = 0;
      for (double x : cws.error()) worst_e = std::max(worst_e, std::abs(x));
      for (double x : cws.error_rate()) worst_e = std::max(worst_e, std::abs(x));
      EXPECT_LT(worst_e, 1e-9) << to_string(m);
      for (size_t k = 0; k < tau.size(); ++k) EXPECT_NEAR(tau[k], tau_id[k], 1e-6 * (1 + std::abs(tau_id[k]))) << k;
    }
  }
}

// The error of a joint is expressed in its own (child) frame, the frame of
// Bullet's spherical joint coordinates; the root's in the world frame.
TEST(ErrorFrames, JointErrorIsInTheChildFrameAndRootErrorInTheWorld) {
  const Model m = chain(2);
  State desired = State::zero(m);
  desired.rotation[0] = quat_from_rotation_vector(Vec3(0, 0, 1.5707963267948966));  // root turned 90 deg about z
  State q = desired;
  q.rotation[2] = quat_from_rotation_vector(Vec3(0.2, 0, 0));  // child off about ITS OWN x axis
  const Trajectory t = still(m, desired);
  for (ErrorMethod meth : {ErrorMethod::local, ErrorMethod::world}) {
    const Errors r = errors(m, t, t.sample(0), measured_at(m, q), method(meth));
    // In the child frame the error is about -x; in world coordinates it would be about -y.
    EXPECT_NEAR(glm::length(block3(r.e, Model::dof_offset(2)) - Vec3(-0.2, 0, 0)), 0.0, tol) << to_string(meth);
  }
  State q_root = desired;
  q_root.rotation[0] = quat_from_rotation_vector(Vec3(0, 0, 1.5707963267948966 + 0.1));
  q_root.root_position_world_m = Vec3(0.05, 0, 0);
  const Errors r = errors(m, t, t.sample(0), measured_at(m, q_root), method(ErrorMethod::local));
  EXPECT_NEAR(glm::length(block3(r.e, 0) - Vec3(0, 0, -0.1)), 0.0, tol);     // world z
  EXPECT_NEAR(glm::length(block3(r.e, 3) - Vec3(-0.05, 0, 0)), 0.0, tol);    // world x
}

// Eq. (10)'s extra term, as implemented, is the rate of change of theta'
// (checked by finite differences of theta' itself); the term as printed
// (opposite sign) is not.
TEST(LinearCompensation, ExtraVelocityTermIsTheRateOfThetaPrime) {
  const Model m = chain(1);  // root (non-leaf, compensated) + a leaf
  const Trajectory t = still(m, State::zero(m));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    // Desired root pose and motion; measured origin displaced by ~1 mm and moving differently.
    std::vector<BodyPose> dp(2);
    std::vector<BodyVelocity> dv(2);
    dp[0].world_from_body = quat_from_rotation_vector(Vec3(u(rng), u(rng), u(rng)));
    dp[0].origin_world_m = Vec3(u(rng), u(rng), 1 + u(rng));
    dv[0].omega_world = Vec3(u(rng), u(rng), u(rng));
    dv[0].origin_velocity_world = Vec3(u(rng), u(rng), u(rng));
    const Vec3 offset = 0.001 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 v_q = dv[0].origin_velocity_world + Vec3(u(rng), u(rng), u(rng));
    auto error_at = [&](double dt, std::vector<CompensationTarget>& comp) {
      std::vector<BodyPose> p = dp;
      p[0].origin_world_m += dt * dv[0].origin_velocity_world;
      p[0].world_from_body = quat_from_rotation_vector(dt * dv[0].omega_world) * p[0].world_from_body;
      p[1].world_from_body = p[0].world_from_body;
      p[1].origin_world_m = world_point(p[0], Vec3(0, 0, 1));
      State s = State::zero(m);
      TrajectorySample d{&s, std::span<const double>(), p, dv};
      Measurement meas(m);
      meas.poses = p;
      meas.poses[0].origin_world_m = dp[0].origin_world_m + offset + dt * v_q;
      meas.velocities[0].origin_velocity_world = v_q;
      meas.velocities[1] = dv[1];
      return errors(m, t, d, meas, method(ErrorMethod::linear_compensation), comp);
    };
    std::vector<CompensationTarget> c0(2), c1(2), c_minus(2);
    const Errors e0 = error_at(0.0, c0);
    const double h = 1e-6;
    error_at(h, c1);
    error_at(-h, c_minus);
    const Vec3 omega_theta_prime = rotation_vector(c1[0].compensated * glm::conjugate(c_minus[0].compensated)) / (2 * h);
    const Vec3 implemented_term = block3(e0.edot, 0) - dv[0].omega_world;  // omega_q = 0
    const Vec3 true_term = omega_theta_prime - dv[0].omega_world;
    // The term is the rate of theta' to first order in the position error:
    // the neglected terms scale with offset / d_i (here ~1e-3) times the
    // desired rates, so agreement within a few per cent of the term.
    EXPECT_LT(glm::length(implemented_term - true_term), 0.03 * glm::length(true_term)) << trial;
    EXPECT_GT(glm::length(-implemented_term - true_term), 1.5 * glm::length(true_term)) << trial;
  }
}

}  // namespace
}  // namespace pdtrack
