#pragma once
// Where the ground is drawn: the plane {p : normal . p = offset} of the
// clip's fitted floor (pdtrack::FloorFit, in contact mode) or z = 0 (the
// paper's isolation), and the planar shadows cast onto it.
#include <glm/glm.hpp>

namespace sandbox {

struct FloorPlane {
  glm::dvec3 normal_world{0.0, 0.0, 1.0};  // unit, up
  double offset_m = 0.0;
  // The height of the plane above (x, y) along the world's z.
  double height_at(double x_m, double y_m) const;
};

// The ground's frame: its x, y span the plane, z is the normal, its origin
// the plane's point nearest the world origin. The ground and grid meshes
// (drawn on z = 0 in this frame) are placed by it.
glm::dmat4 world_from_floor(const FloorPlane& floor);

// Projects world points onto the plane along `to_light_world` (unit, the
// direction towards a distant light), then lifts them `lift_m` along the
// normal so that the shadow wins the depth test against the ground.
glm::dmat4 planar_shadow(const FloorPlane& floor, const glm::dvec3& to_light_world, double lift_m);

}  // namespace sandbox
