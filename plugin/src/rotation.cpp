#include "pdtrack/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace pdtrack {

Vec3 rotation_vector(const Quat& q_in) {
  const Quat q = canonical(q_in);
  const Vec3 v(q.x, q.y, q.z);
  const double s2 = glm::dot(v, v);
  const double n2 = s2 + q.w * q.w;  // |q|^2: 1 for a unit quaternion
  if (s2 <= 1e-24 * n2) {
    // Small angle: log(q / |q|) ~ 2 v / |q| (first order; exact to O(s^3)).
    return n2 > 0.0 ? v * (2.0 / std::sqrt(n2)) : Vec3(0.0);
  }
  // atan2 is accurate over the whole range, unlike acos(w) near w = 1, and
  // it does not see |q|: atan2(|q| s, |q| w) = atan2(s, w).
  const double s = std::sqrt(s2);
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

Quat rotation_between(const Vec3& from, const Vec3& to, double fraction) {
  if (fraction == 0.0) return identity_quat();
  if (fraction == 1.0) return glm::normalize(half_way_quaternion(from, to));
  const Vec3 axis = glm::cross(from, to);  // |from| |to| sin(angle) n
  const double sin_scaled = glm::length(axis);
  if (!(sin_scaled >= 1e-12 * std::sqrt(glm::dot(from, from) * glm::dot(to, to)))) return identity_quat();
  const double angle = std::atan2(sin_scaled, glm::dot(from, to));
  return quat_from_rotation_vector(axis * (fraction * angle / sin_scaled));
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
