#include "math/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace pdtrack {

Vec3 rotation_vector(const Quat& q_in) {
  const Quat q = canonical(q_in);  // w >= 0: the short way round
  const Vec3 v(q.x, q.y, q.z);
  const double s2 = glm::dot(v, v);  // sin^2(angle/2) |q|^2
  const double w = q.w;              // cos(angle/2) |q|
  if (s2 <= 0.01 * w * w && w > 0.0) {
    // Angles up to 2 atan(0.1) = 11.4 degrees, the common case (a tracking
    // error, one tick's rotation): log(q) = v 2 atan(t) / (t w), t = s / w,
    // and atan(t) / t = sum_k (-1)^k x^k / (2k + 1) with x = t^2 <= 0.01
    // reaches double precision at k = 8 (the first term left out,
    // x^9 / 19, is below 6e-20). No atan2: a division and nine terms,
    // summed in Estrin's order to keep the dependency chain short. Neither
    // sees |q|: t and v / w are ratios.
    const double inv_w = 1.0 / w;
    const double x = s2 * inv_w * inv_w;
    const double x2 = x * x, x4 = x2 * x2;
    const double p01 = 1.0 - x * (1.0 / 3.0), p23 = 1.0 / 5.0 - x * (1.0 / 7.0);
    const double p45 = 1.0 / 9.0 - x * (1.0 / 11.0), p67 = 1.0 / 13.0 - x * (1.0 / 15.0);
    const double atan_t_over_t = (p01 + x2 * p23) + x4 * ((p45 + x2 * p67) + x4 * (1.0 / 17.0));
    return v * (2.0 * atan_t_over_t * inv_w);
  }
  // The zero quaternion names no rotation. (Tested as == so that a NaN
  // anywhere goes on to atan2 and comes out NaN: the guard must see it.)
  if (s2 == 0.0 && w == 0.0) return Vec3(0.0);
  // Larger angles: atan2 is accurate over the whole range, unlike acos(w)
  // near w = 1, and it does not see |q| either: atan2(|q| s, |q| w) = atan2(s, w).
  const double s = std::sqrt(s2);
  return v * (2.0 * std::atan2(s, w) / s);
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
