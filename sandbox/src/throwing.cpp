#include "throwing.hpp"

#include <algorithm>
#include <cmath>

namespace sandbox {

double throw_speed_from_drag(double drag_px) {
  return std::clamp(throw_speed_per_px * drag_px, min_throw_speed_m_s, max_throw_speed_m_s);
}

pdtrack::Vec3 aim_velocity(const pdtrack::Vec3& from, const pdtrack::Vec3& target, double v,
                           const pdtrack::Vec3& gravity) {
  const pdtrack::Vec3 d = target - from;
  const double g = glm::length(gravity);
  const pdtrack::Vec3 straight = glm::length(d) > 0 ? v * glm::normalize(d) : pdtrack::Vec3(0.0);
  if (g == 0) return straight;
  const pdtrack::Vec3 up = -gravity / g;
  const double y = glm::dot(d, up);          // rise to the target
  const pdtrack::Vec3 across = d - y * up;   // the horizontal part
  const double x = glm::length(across);
  if (x < 1e-9) return straight;
  // tan(angle) = (v^2 -+ sqrt(v^4 - g (g x^2 + 2 y v^2))) / (g x): the two
  // arcs through the target; the minus sign is the lower, faster one.
  const double v2 = v * v, disc = v2 * v2 - g * (g * x * x + 2 * y * v2);
  if (disc < 0) return straight;
  const double angle = std::atan((v2 - std::sqrt(disc)) / (g * x));
  return v * (std::cos(angle) * (across / x) + std::sin(angle) * up);
}

}  // namespace sandbox
