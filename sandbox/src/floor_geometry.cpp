#include "floor_geometry.hpp"

#include <cmath>

namespace sandbox {

double FloorPlane::height_at(double x, double y) const {
  return (offset_m - normal_world.x * x - normal_world.y * y) / normal_world.z;
}

glm::dmat4 world_from_floor(const FloorPlane& floor) {
  const glm::dvec3 n = floor.normal_world;
  // Any unit vector across the normal (the world's x for a level floor).
  const glm::dvec3 seed = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  const glm::dvec3 x = glm::normalize(seed - glm::dot(seed, n) * n), y = glm::cross(n, x);
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(x, 0.0);
  m[1] = glm::dvec4(y, 0.0);
  m[2] = glm::dvec4(n, 0.0);
  m[3] = glm::dvec4(floor.offset_m * n, 1.0);
  return m;
}

glm::dmat4 planar_shadow(const FloorPlane& floor, const glm::dvec3& l, double lift_m) {
  // p' = p - l (n . p - d) / (n . l) + lift n.
  const glm::dvec3 n = floor.normal_world;
  const double nl = glm::dot(n, l);
  glm::dmat4 m(1.0);
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) m[col][row] -= l[row] * n[col] / nl;
  m[3] = glm::dvec4(l * (floor.offset_m / nl) + lift_m * n, 1.0);
  return m;
}

}  // namespace sandbox
