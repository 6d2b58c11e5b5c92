// The inverse inertia a contact point sees (dynamics/contact_inertia.hpp),
// A = J H^-1 J^T by the LTL factorisation, against Bullet's own forward
// dynamics: a force f at a point changes the point's acceleration by A f.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "dynamics/contact_inertia.hpp"
#include "dynamics/kinematics.hpp"
#include "pdtrack/bullet_character.hpp"
#include "pdtrack/human.hpp"
#include "test_support.hpp"

namespace pdtrack {
namespace {

// A point's acceleration under joint accelerations `qdd` at zero velocity:
// the world-frame recursion from the root (state.hpp's coordinates: the
// root's angular then linear blocks in the world, each joint's relative
// angular acceleration in its body's frame).
Vec3 point_acceleration(const Model& model, std::span<const BodyPose> poses, std::span<const double> qdd, int body,
                        const Vec3& point_world_m) {
  std::vector<Vec3> alpha(poses.size()), accel(poses.size());
  alpha[0] = block3(qdd, 0);
  accel[0] = block3(qdd, 3);
  for (int i = 1; i < model.body_count(); ++i) {
    const int p = model.parent(i);
    const size_t ui = static_cast<size_t>(i), up = static_cast<size_t>(p);
    accel[ui] = accel[up] + glm::cross(alpha[up], poses[ui].origin_world_m - poses[up].origin_world_m);
    alpha[ui] = alpha[up] + poses[ui].world_from_body * block3(qdd, Model::dof_offset(i));
  }
  const size_t ub = static_cast<size_t>(body);
  return accel[ub] + glm::cross(alpha[ub], point_world_m - poses[ub].origin_world_m);
}

// At random states, points on the feet, a hand, the head and the root:
// Bullet's articulated-body forward dynamics with and without a force at the
// point give an acceleration change that A f reproduces to round-off.
TEST(ContactInertia, APointsInverseInertiaIsBulletsResponseToAForceThere) {
  const Model model = test::default_human(1.0);
  BulletCharacter character(model);
  ContactInertiaWorkspace inertia(model);
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const size_t n = static_cast<size_t>(model.dof());
  std::vector<double> tau(n, 0.0), qdd_free(n), qdd_pushed(n), dqdd(n);
  std::vector<BodyPose> poses(static_cast<size_t>(model.body_count()));
  double worst_relative = 0.0, largest = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    const State s = test::random_state(model, rng);
    forward_kinematics(model, s, poses);
    ASSERT_TRUE(factor_contact_inertia(model, s, inertia));
    character.set_state(s);
    character.forward_dynamics(tau, qdd_free);
    for (int body : {int(left_foot), int(right_foot), 7, 3, 0}) {
      const Vec3 point = world_point(poses[static_cast<size_t>(body)], Vec3(0.1 * u(rng), 0.1 * u(rng), 0.2 * u(rng)));
      const Mat3 A = point_inverse_inertia(model, poses, inertia, body, point);
      for (int axis = 0; axis < 3; ++axis) {
        Vec3 f(0.0);
        f[axis] = 100.0;  // N
        const BulletCharacter::PointForce push{body, f, point};
        character.forward_dynamics(tau, qdd_pushed, std::span(&push, 1));
        for (size_t i = 0; i < n; ++i) dqdd[i] = qdd_pushed[i] - qdd_free[i];
        const Vec3 bullet = point_acceleration(model, poses, dqdd, body, point);
        const Vec3 ours = A * f;
        worst_relative = std::max(worst_relative, glm::length(ours - bullet) / glm::length(bullet));
        largest = std::max(largest, glm::length(bullet));
      }
      // Symmetric positive definite, as J H^-1 J^T must be.
      EXPECT_NEAR(A[0][1], A[1][0], 1e-9 * glm::length(A[0]));
      EXPECT_GT(glm::determinant(A), 0.0);
    }
  }
  std::printf("worst relative difference from Bullet %.3g (largest response %.3g m/s^2 to 100 N)\n", worst_relative,
              largest);
  EXPECT_LT(worst_relative, 1e-8);
}

}  // namespace
}  // namespace pdtrack
