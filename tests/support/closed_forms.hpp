#pragma once
// Rotation algebra and forward kinematics written out with 3x3 matrices, apart
// from the library's quaternion code (math/rotation, dynamics/kinematics), so
// that tests can work out the expected value of a quantity from the paper's
// equations instead of calling the code under test a second way.
#include <cmath>
#include <vector>

#include "pdtrack/math.hpp"
#include "pdtrack/model.hpp"
#include "pdtrack/state.hpp"

namespace pdtrack::test {

inline Mat3 matrix(const Quat& q) { return glm::mat3_cast(q); }

// The axial vector of the antisymmetric part: for a rotation matrix,
// sin(angle) * axis. glm is column-major: element (row r, column c) is A[c][r].
inline Vec3 axial(const Mat3& A) {
  return 0.5 * Vec3(A[1][2] - A[2][1], A[2][0] - A[0][2], A[0][1] - A[1][0]);
}

// exp of the skew matrix of w (Rodrigues): the rotation by |w| about w.
inline Mat3 exp_rotation(const Vec3& w) {
  const double angle = glm::length(w);
  if (angle == 0.0) return Mat3(1.0);
  const Vec3 n = w / angle;
  const Mat3 K(Vec3(0.0, n.z, -n.y), Vec3(-n.z, 0.0, n.x), Vec3(n.y, -n.x, 0.0));  // [n]x, column by column
  return Mat3(1.0) + std::sin(angle) * K + (1.0 - std::cos(angle)) * (K * K);
}

// The rotation vector of a rotation matrix (angle in [0, pi), not near pi:
// the tests keep their errors well below it).
inline Vec3 log_rotation(const Mat3& R) {
  const Vec3 s = axial(R);  // sin(angle) n
  const double c = 0.5 * (R[0][0] + R[1][1] + R[2][2] - 1.0);
  const double sin_angle = glm::length(s);
  if (sin_angle == 0.0) return Vec3(0.0);
  return (std::atan2(sin_angle, c) / sin_angle) * s;
}

// Forward kinematics of a state, body by body from the root (regular
// numbering): R_i = R_parent Q_i, p_i = p_parent + R_parent o_i (o_i the
// joint's place in the parent), omega_i = omega_parent + R_i omega_rel,i
// (the joint's rate is in the child frame), v_i = v_parent + omega_parent x (p_i - p_parent).
struct Kinematics {
  std::vector<Mat3> R;  // world_from_body
  std::vector<Vec3> p, omega, v;
  std::vector<BodyPose> poses;          // the same, in the library's types
  std::vector<BodyVelocity> velocities;
};

inline Kinematics kinematics(const Model& model, const State& s) {
  const auto n = static_cast<size_t>(model.body_count());
  Kinematics k{std::vector<Mat3>(n), std::vector<Vec3>(n), std::vector<Vec3>(n), std::vector<Vec3>(n),
               std::vector<BodyPose>(n), std::vector<BodyVelocity>(n)};
  for (size_t i = 0; i < n; ++i) {
    const Vec3 rate(s.velocity[static_cast<size_t>(Model::dof_offset(static_cast<int>(i)))],
                    s.velocity[static_cast<size_t>(Model::dof_offset(static_cast<int>(i))) + 1],
                    s.velocity[static_cast<size_t>(Model::dof_offset(static_cast<int>(i))) + 2]);
    if (i == 0) {
      k.R[0] = matrix(s.rotation[0]);
      k.p[0] = s.root_position_world_m;
      k.omega[0] = rate;  // the root's rate is in the world frame
      k.v[0] = Vec3(s.velocity[3], s.velocity[4], s.velocity[5]);
    } else {
      const auto a = static_cast<size_t>(model.parent(static_cast<int>(i)));
      k.R[i] = k.R[a] * matrix(s.rotation[i]);
      k.p[i] = k.p[a] + k.R[a] * model.body(static_cast<int>(i)).origin_in_parent_m;
      k.omega[i] = k.omega[a] + k.R[i] * rate;
      k.v[i] = k.v[a] + glm::cross(k.omega[a], k.p[i] - k.p[a]);
    }
    k.poses[i].world_from_body = glm::quat_cast(k.R[i]);
    k.poses[i].origin_world_m = k.p[i];
    k.velocities[i] = {k.omega[i], k.v[i]};
  }
  return k;
}

// Largest component of a - b.
inline double max_difference(const Vec3& a, const Vec3& b) {
  const Vec3 d = glm::abs(a - b);
  return std::max(d.x, std::max(d.y, d.z));
}

}  // namespace pdtrack::test
