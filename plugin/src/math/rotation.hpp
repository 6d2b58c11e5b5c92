#pragma once
// Rotation helpers shared by kinematics, error methods and importers
// (conventions and the value types: pdtrack/math.hpp).
#include <cmath>

#include "pdtrack/math.hpp"

namespace pdtrack {

// Skew-symmetric matrix [v]x such that skew(v) * w == cross(v, w).
inline Mat3 skew(const Vec3& v) {
  // glm is column-major: Mat3(col0, col1, col2).
  return Mat3(Vec3(0.0, v.z, -v.y), Vec3(-v.z, 0.0, v.x), Vec3(v.y, -v.x, 0.0));
}

// Rotation vector (axis * angle, angle in [0, pi]) of a quaternion: the
// logarithm map. Picks the short way round (q and -q are the same rotation).
// Any non-zero norm: the result is that of q / |q| (Linear Compensation
// feeds it an unnormalised half-way quaternion's product, state_error.cpp).
Vec3 rotation_vector(const Quat& q);

// Unit quaternion of a rotation vector (axis * angle in radians): the exponential map.
Quat quat_from_rotation_vector(const Vec3& rotation_vector_rad);

// Rotation angle in [0, pi] between two orientations (the paper's angular error).
double angle_between_rad(const Quat& a, const Quat& b);

// The shortest rotation taking the direction of `from` onto the direction of
// `to` (vectors of any non-zero length), scaled in angle by `fraction` in
// [0, 1] (Linear Compensation's R'^beta, eq. 7-9). Parallel directions give
// the identity; antiparallel ones have no unique axis and also give the
// identity (no information which way to turn); so does fraction 0, exactly.
Quat rotation_between(const Vec3& from, const Vec3& to, double fraction = 1.0);

// rotation_between(from, to) times a positive number, |from| |to| (1 + cos
// angle) or so: the half-way quaternion (|from| |to| + from . to, from x to),
// which needs no angle and no trigonometry, and for the users that normalise
// later (or never: rotation_vector does not need it), no square root of its
// own. Past 90 degrees its scalar part cancels; there it is written as
// |from x to|^2 / (|from| |to| - from . to), the same number, which keeps its
// relative accuracy up to angle = pi. The identity where rotation_between
// gives it.
inline Quat half_way_quaternion(const Vec3& from, const Vec3& to) {
  const Vec3 axis = glm::cross(from, to);  // |from| |to| sin(angle) n
  const double axis2 = glm::dot(axis, axis);
  const double product = std::sqrt(glm::dot(from, from) * glm::dot(to, to));  // |from| |to|
  if (!(axis2 >= 1e-24 * product * product)) return identity_quat();
  const double cos_scaled = glm::dot(from, to);  // |from| |to| cos(angle)
  const double w = cos_scaled >= 0.0 ? product + cos_scaled : axis2 / (product - cos_scaled);
  return Quat(w, axis.x, axis.y, axis.z);
}

// The body's +z axis in the world, R e_z, for a unit quaternion R: the third
// column of its matrix, without the rest of it.
inline Vec3 rotated_unit_z(const Quat& q) {
  return Vec3(2.0 * (q.x * q.z + q.w * q.y), 2.0 * (q.y * q.z - q.w * q.x), 1.0 - 2.0 * (q.x * q.x + q.y * q.y));
}

// Unit quaternion with non-negative w (a canonical sign for output and comparison).
Quat canonical(const Quat& q);

// Spherical linear interpolation along the shorter arc.
Quat slerp_short(const Quat& a, const Quat& b, double t);

}  // namespace pdtrack
