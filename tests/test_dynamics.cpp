// Inverse dynamics against Bullet's forward dynamics, and H(q) against ID.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "pdtrack/bullet_character.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/mass_matrix.hpp"
#include "pdtrack/physics_world.hpp"
#include "dynamics/rnea.hpp"
#include "test_support.hpp"
#include "math/rotation.hpp"

namespace pdtrack {
namespace {

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}

// On 100+ random states and accelerations,
// applying our torques through Bullet's articulated-body algorithm gives back
// the desired accelerations to 1e-8.
TEST(Dynamics, RneaTorquesReproduceAccelerationsThroughBulletForwardDynamics) {
  for (double scale : {1.0, 1.1}) {
    const Model model = test::default_human(scale);
    BulletCharacter character(model);
    RneaWorkspace ws(model);
    std::mt19937_64 rng(12345);
    std::vector<double> tau(static_cast<size_t>(model.dof())), qdd_bullet(tau.size());
    double worst = 0;
    for (int trial = 0; trial < 120; ++trial) {
      const State s = test::random_state(model, rng);
      const std::vector<double> qdd = test::random_vector(model.dof(), rng, 20.0);
      rnea(model, s, qdd, ws, tau);
      character.set_state(s);
      character.forward_dynamics(tau, qdd_bullet);
      worst = std::max(worst, max_abs_diff(qdd, qdd_bullet));
    }
    std::printf("scale %.1f: worst |qdd - qdd_bullet| = %.3g\n", scale, worst);
    EXPECT_LT(worst, 1e-8) << "scale " << scale;
  }
}

// With external forces (contacts, pushes) on several bodies at points off
// their origins: tau = ID(q, qdot, qddot) - J^T f, applied through Bullet with
// the same forces, gives back the desired accelerations; and the wrong
// variants (the forces ignored, taken in the world frame as if body-frame,
// or their moment left out) do not.
TEST(Dynamics, RneaWithExternalForcesReproducesAccelerationsThroughBullet) {
  const Model model = test::default_human(1.0);
  BulletCharacter character(model);
  RneaWorkspace ws(model);
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> tau(static_cast<size_t>(model.dof())), qdd_bullet(tau.size());
  std::vector<BodyPose> poses(static_cast<size_t>(model.body_count()));
  double worst = 0, worst_ignored = 1e300, worst_world_frame = 1e300, worst_no_moment = 1e300;
  for (int trial = 0; trial < 60; ++trial) {
    const State s = test::random_state(model, rng);
    const std::vector<double> qdd = test::random_vector(model.dof(), rng, 20.0);
    forward_kinematics(model, s, poses);
    std::vector<BulletCharacter::PointForce> forces;
    std::vector<BodyWrench> wrenches(poses.size()), world_frame(poses.size()), no_moment(poses.size());
    for (int body : {0, 7, 14, 17, 3}) {
      const BodyPose& p = poses[static_cast<size_t>(body)];
      const Vec3 f(300 * u(rng), 300 * u(rng), 600 * u(rng));
      const Vec3 at = world_point(p, Vec3(0.1 * u(rng), 0.1 * u(rng), 0.2 * u(rng)));
      forces.push_back({body, f, at});
      wrenches[static_cast<size_t>(body)] = body_wrench(p.world_from_body, p.origin_world_m, f, at);
      world_frame[static_cast<size_t>(body)] = {f, glm::cross(at - p.origin_world_m, f)};
      no_moment[static_cast<size_t>(body)] = {wrenches[static_cast<size_t>(body)].force_body_n, Vec3(0.0)};
    }
    character.set_state(s);
    auto error_with = [&](std::span<const BodyWrench> w) {
      rnea(model, s, qdd, ws, tau, w);
      character.forward_dynamics(tau, qdd_bullet, forces);
      return max_abs_diff(qdd, qdd_bullet);
    };
    worst = std::max(worst, error_with(wrenches));
    worst_ignored = std::min(worst_ignored, error_with({}));
    worst_world_frame = std::min(worst_world_frame, error_with(world_frame));
    worst_no_moment = std::min(worst_no_moment, error_with(no_moment));
  }
  std::printf("with forces: worst %.3g; wrong variants' best: ignored %.3g, world frame %.3g, no moment %.3g\n", worst,
              worst_ignored, worst_world_frame, worst_no_moment);
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(worst_ignored, 1.0);
  EXPECT_GT(worst_world_frame, 1.0);
  EXPECT_GT(worst_no_moment, 0.1);
}

TEST(Dynamics, StateRoundTripsThroughBullet) {
  const Model model = test::default_human();
  BulletCharacter character(model);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const State s = test::random_state(model, rng);
    character.set_state(s);
    State back;
    character.read_state(back);
    EXPECT_NEAR(glm::length(back.root_position_world_m - s.root_position_world_m), 0.0, 1e-12);
    for (size_t i = 0; i < s.rotation.size(); ++i)
      EXPECT_NEAR(std::abs(glm::dot(back.rotation[i], s.rotation[i])), 1.0, 1e-12) << "body " << i;
    EXPECT_LT(max_abs_diff(back.velocity, s.velocity), 1e-12);
  }
}

// Joints (and the root's angular velocity) faster than the limit are scaled
// down to it along their own axis, the others and the root's linear
// velocity untouched, unless that would raise the kinetic
// energy (1/2 qd^T H qd, by the mass matrix: an independent check of the
// character's own energy); then every velocity is scaled by one factor.
// Either way the energy never grows and no joint stays past the limit.
// Wrong variants caught: each component clamped (the axis changes), the
// root clamped too, no energy check, the factor of the fastest joint wrong.
TEST(Dynamics, JointSpeedsAreHeldAlongTheirAxesAndNeverGainEnergy) {
  const Model model = test::default_human();
  BulletCharacter character(model);
  MassMatrixWorkspace mw(model);
  std::vector<double> H(static_cast<size_t>(model.dof() * model.dof()));
  auto kinetic_j = [&](const State& s) {
    mass_matrix(model, s, mw, H);
    double e = 0.0;
    for (int r = 0; r < model.dof(); ++r)
      for (int c = 0; c < model.dof(); ++c)
        e += 0.5 * s.velocity[static_cast<size_t>(r)] * H[static_cast<size_t>(r * model.dof() + c)] * s.velocity[static_cast<size_t>(c)];
    return e;
  };
  constexpr double limit = 30.0;
  std::mt19937_64 rng(11);
  int per_joint = 0, uniform = 0;
  for (int trial = 0; trial < 40; ++trial) {
    State s = test::random_state(model, rng);
    for (double& v : s.velocity) v *= trial % 2 == 0 ? 40.0 : 12.0;  // some joints past 30 rad/s, some not
    State joint_clamped = s;
    double fastest = 0.0;
    int past = 0;
    for (int b = 0; b < model.body_count(); ++b) {  // b = 0: the root's omega
      const auto o = static_cast<size_t>(Model::dof_offset(b));
      const double speed = glm::length(Vec3(s.velocity[o], s.velocity[o + 1], s.velocity[o + 2]));
      fastest = std::max(fastest, speed);
      if (speed <= limit) continue;
      ++past;
      for (size_t d = 0; d < 3; ++d) joint_clamped.velocity[o + d] *= limit / speed;
    }
    State expected = joint_clamped;
    if (kinetic_j(joint_clamped) > kinetic_j(s)) {
      for (size_t k = 0; k < s.velocity.size(); ++k) expected.velocity[k] = s.velocity[k] * limit / fastest;
      ++uniform;
    } else if (past > 0) {
      ++per_joint;
    }
    character.set_state(s);
    EXPECT_EQ(character.clamp_joint_speeds(limit), past);
    State held;
    character.read_state(held);
    EXPECT_LT(max_abs_diff(held.velocity, expected.velocity), 1e-9) << trial;
    EXPECT_LE(kinetic_j(held), kinetic_j(s) * (1.0 + 1e-12)) << trial;
    for (int b = 0; b < model.body_count(); ++b) {
      const auto o = static_cast<size_t>(Model::dof_offset(b));
      EXPECT_LE(glm::length(Vec3(held.velocity[o], held.velocity[o + 1], held.velocity[o + 2])), limit + 1e-9);
    }
  }
  EXPECT_GT(per_joint, 0);  // both branches taken
  EXPECT_GT(uniform, 0);
}

// Bullet's own transforms, read after a step, are those of the state it
// holds now (not the step-old cache), and agree with our kinematics.
TEST(Dynamics, BulletPosesAfterAStepMatchOurForwardKinematics) {
  const Model model = test::default_human();
  PhysicsWorld world;
  BulletCharacter character(model);
  character.add_to(world.bullet());
  std::mt19937_64 rng(11);
  std::vector<BodyPose> ours(18), bullets(18);
  double worst = 0;
  for (int trial = 0; trial < 10; ++trial) {
    character.set_state(test::random_state(model, rng));
    world.step();
    State s;
    character.read_state(s);
    forward_kinematics(model, s, ours);
    character.read_poses(bullets);
    for (size_t i = 0; i < ours.size(); ++i) {
      worst = std::max(worst, glm::length(ours[i].origin_world_m - bullets[i].origin_world_m));
      worst = std::max(worst, angle_between_rad(ours[i].world_from_body, bullets[i].world_from_body));
    }
  }
  character.remove_from(world.bullet());
  EXPECT_LT(worst, 1e-12);
}

TEST(Dynamics, MassMatrixMatchesInverseDynamicsColumnByColumn) {
  const Model model = test::default_human();
  RneaWorkspace rws(model);
  MassMatrixWorkspace mws(model);
  const int n = model.dof();
  std::mt19937_64 rng(99);
  std::vector<double> H(static_cast<size_t>(n * n)), bias(static_cast<size_t>(n)), col(bias.size()),
      unit(bias.size());
  for (int trial = 0; trial < 10; ++trial) {
    State s = test::random_state(model, rng);
    mass_matrix(model, s, mws, H);
    // With zero velocity, ID(q, 0, e_j) - ID(q, 0, 0) = H e_j.
    std::fill(s.velocity.begin(), s.velocity.end(), 0.0);
    std::fill(unit.begin(), unit.end(), 0.0);
    rnea(model, s, unit, rws, bias);
    double worst = 0, asym = 0;
    for (int j = 0; j < n; ++j) {
      unit[static_cast<size_t>(j)] = 1.0;
      rnea(model, s, unit, rws, col);
      unit[static_cast<size_t>(j)] = 0.0;
      for (int i = 0; i < n; ++i) {
        const double h = col[static_cast<size_t>(i)] - bias[static_cast<size_t>(i)];
        worst = std::max(worst, std::abs(h - H[static_cast<size_t>(i * n + j)]));
        asym = std::max(asym, std::abs(H[static_cast<size_t>(i * n + j)] - H[static_cast<size_t>(j * n + i)]));
      }
    }
    std::printf("worst |H - ID column| = %.3g\n", worst);
    EXPECT_LT(worst, 1e-10);
    EXPECT_LT(asym, 1e-12);
  }
}

}  // namespace
}  // namespace pdtrack
