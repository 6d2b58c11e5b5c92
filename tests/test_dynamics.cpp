// Inverse dynamics against Bullet's forward dynamics, and H(q) against ID.
#include <gtest/gtest.h>

#include <algorithm>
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

// Every body's world angular speed is held to the limit: from the root to
// the leaves, a body turning faster has its joint's velocity scaled down
// along its own axis just enough (the body ends at the limit, no slower),
// the root's linear velocity untouched, unless that would raise the kinetic
// energy (1/2 qd^T H qd, by the mass matrix: an independent check of the
// character's own energy); then every velocity is scaled by one factor.
// Either way the energy never grows and no body turns faster than the
// limit (world velocities by our kinematics). Wrong variants caught: the
// joints' relative speeds held instead of the bodies' (the old rule), a
// parent's unclamped velocity used for its children, each component
// clamped (the axis changes), no energy check, the fallback's factor wrong.
TEST(Dynamics, AngularSpeedsAreHeldInTheWorldAlongTheJointsAxesAndNeverGainEnergy) {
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
  std::vector<BodyPose> poses(18);
  std::vector<BodyVelocity> velocities(18);
  auto world_speeds = [&](const State& s) {
    forward_kinematics(model, s, poses);
    body_velocities(model, s, poses, velocities);
    std::vector<double> w;
    for (const BodyVelocity& v : velocities) w.push_back(glm::length(v.omega_world));
    return w;
  };
  auto block = [](const State& s, int b) { return block3(std::span<const double>(s.velocity), Model::dof_offset(b)); };
  constexpr double limit = 30.0;
  std::mt19937_64 rng(11);
  int per_joint = 0, uniform = 0, untouched = 0;
  for (int trial = 0; trial < 60; ++trial) {
    State s = test::random_state(model, rng);
    const double gain = trial % 3 == 0 ? 25.0 : trial % 3 == 1 ? 8.0 : 2.0;  // some bodies past 30 rad/s, some not
    for (double& v : s.velocity) v *= gain;
    const std::vector<double> before = world_speeds(s);
    const double fastest = *std::max_element(before.begin(), before.end());
    character.set_state(s);
    const int slowed = character.clamp_angular_speeds(limit);
    State held;
    character.read_state(held);
    const std::vector<double> after = world_speeds(held);
    EXPECT_LE(kinetic_j(held), kinetic_j(s) * (1.0 + 1e-12)) << trial;
    for (int b = 0; b < model.body_count(); ++b) EXPECT_LE(after[static_cast<size_t>(b)], limit + 1e-9) << trial << " body " << b;
    if (fastest <= limit) {
      EXPECT_EQ(slowed, 0);
      EXPECT_LT(max_abs_diff(held.velocity, s.velocity), 1e-12) << trial;
      ++untouched;
      continue;
    }
    EXPECT_GT(slowed, 0) << trial;
    // Which branch: one factor for every velocity, or each joint its own.
    const double f = limit / fastest;
    bool one_factor = true;
    for (size_t k = 0; k < s.velocity.size(); ++k) one_factor &= std::abs(held.velocity[k] - f * s.velocity[k]) < 1e-9;
    if (one_factor) {
      ++uniform;
      continue;
    }
    ++per_joint;
    EXPECT_LT(glm::length(Vec3(held.velocity[3], held.velocity[4], held.velocity[5]) -
                          Vec3(s.velocity[3], s.velocity[4], s.velocity[5])), 1e-12) << trial;  // the root's linear velocity
    int scaled = 0;
    for (int b = 0; b < model.body_count(); ++b) {
      const Vec3 u = block(s, b), v = block(held, b);
      const double k = glm::length(u) > 0 ? glm::dot(v, u) / glm::dot(u, u) : 1.0;
      EXPECT_LT(glm::length(v - k * u), 1e-9) << trial << " body " << b;  // along its own axis
      EXPECT_GE(k, -1e-12);
      EXPECT_LE(k, 1.0 + 1e-12);
      if (k < 1.0 - 1e-12) {
        ++scaled;
        EXPECT_NEAR(after[static_cast<size_t>(b)], limit, 1e-9) << trial << " body " << b;  // just enough
      }
    }
    EXPECT_EQ(scaled, slowed) << trial;
  }
  EXPECT_GT(per_joint, 0);  // every branch taken
  EXPECT_GT(uniform, 0);
  EXPECT_GT(untouched, 0);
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
