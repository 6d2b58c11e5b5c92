#pragma once
// Triangle meshes of the body model's solids (pdtrack/solid.hpp), generated
// on the CPU in the solid's own frame (axis along +z from z = 0 to L, a along
// x, b along y) in metres, so that the renderer and the picker share them and
// a test can check their volume against solid_moments().
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "model/solid.hpp"

namespace sandbox {

struct MeshVertex {
  glm::vec3 position_m;
  glm::vec3 normal;  // unit, outward
};

// Indexed triangles, counter-clockwise seen from outside (front faces for GL).
struct Mesh {
  std::vector<MeshVertex> vertices;
  std::vector<std::uint32_t> indices;
};

// Angular resolution of the generated solids: enough for a smooth silhouette
// at the sandbox's sizes, cheap for software GL.
struct Tessellation {
  int around = 32;  // segments around the axis
  int rings = 12;   // ellipsoid latitude bands
};

Mesh solid_mesh(const pdtrack::Solid& solid, const Tessellation& t = {});

// A unit cylinder (radius 1, z from 0 to 1) for the compensation frames' axes
// and a unit sphere (radius 1, centred) for target points.
Mesh unit_cylinder_mesh(int around = 12);
Mesh unit_sphere_mesh(int around = 16, int rings = 8);
// A cube of half extent 1 centred on the origin (props' boxes).
Mesh unit_box_mesh();

// Line segments (pairs of points) of a square grid on the ground z = 0.
std::vector<glm::vec3> ground_grid_lines(float half_extent_m, float spacing_m);

// Signed volume enclosed by a closed mesh (divergence theorem): positive when
// the triangles face outward, so it checks the winding too.
double mesh_volume_m3(const Mesh& mesh);

}  // namespace sandbox
