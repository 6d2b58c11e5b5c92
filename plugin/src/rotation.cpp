#include "pdtrack/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace pdtrack {

Vec3 rotation_vector(const Quat& q_in) {
  Quat q = canonical(q_in);
  const Vec3 v(q.x, q.y, q.z);
  const double s = glm::length(v);
  if (s < 1e-12) {
    // Small angle: log(q) ~ 2 v (first order; exact to O(s^3)).
    return 2.0 * v;
  }
  // atan2 is accurate over the whole range, unlike acos(w) near w = 1.
  const double angle = 2.0 * std::atan2(s, q.w);
  return v * (angle / s);
}

Quat quat_from_rotation_vector(const Vec3& r) {
  const double angle = glm::length(r);
  if (angle < 1e-12) {
    return glm::normalize(Quat(1.0, 0.5 * r.x, 0.5 * r.y, 0.5 * r.z));
  }
  const double half = 0.5 * angle;
  const Vec3 axis = r / angle;
  const double s = std::sin(half);
  return Quat(std::cos(half), axis.x * s, axis.y * s, axis.z * s);
}

double angle_between_rad(const Quat& a, const Quat& b) {
  return glm::length(rotation_vector(glm::conjugate(a) * b));
}

Quat rotation_between_unit_vectors(const Vec3& from, const Vec3& to, double fraction) {
  const Vec3 axis = glm::cross(from, to);
  const double sin_angle = glm::length(axis);
  const double cos_angle = glm::dot(from, to);
  if (sin_angle < 1e-12) return identity_quat();
  const double angle = std::atan2(sin_angle, cos_angle);
  return quat_from_rotation_vector(axis * (fraction * angle / sin_angle));
}

Quat canonical(const Quat& q) {
  return q.w < 0.0 ? Quat(-q.w, -q.x, -q.y, -q.z) : q;
}

Quat slerp_short(const Quat& a, const Quat& b, double t) {
  Quat bb = b;
  if (glm::dot(a, b) < 0.0) bb = -b;
  // Interpolate the relative rotation vector: exact slerp, robust near identity.
  const Vec3 r = rotation_vector(glm::conjugate(a) * bb);
  return glm::normalize(a * quat_from_rotation_vector(t * r));
}

}  // namespace pdtrack
