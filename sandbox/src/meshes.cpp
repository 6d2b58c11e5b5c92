#include "meshes.hpp"

#include <cmath>
#include <numbers>

namespace sandbox {
namespace {

constexpr float pi = std::numbers::pi_v<float>;

std::uint32_t add_vertex(Mesh& m, glm::vec3 p, glm::vec3 n) {
  m.vertices.push_back({p, glm::normalize(n)});
  return static_cast<std::uint32_t>(m.vertices.size() - 1);
}

void add_triangle(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

// A flat convex polygon (points in order, counter-clockwise seen along
// `normal`) as a triangle fan with its own vertices (hard edge to the sides).
void add_flat_polygon(Mesh& m, const std::vector<glm::vec3>& points, glm::vec3 normal) {
  const auto first = static_cast<std::uint32_t>(m.vertices.size());
  for (const auto& p : points) add_vertex(m, p, normal);
  for (std::uint32_t k = 1; k + 1 < points.size(); ++k) add_triangle(m, first, first + k, first + k + 1);
}

// One strip of side wall between two polylines of equal length (bottom at
// z = 0, top at z = L), normals per point; the polylines run counter-clockwise
// seen from +z so that the wall faces outward.
void add_wall(Mesh& m, const std::vector<glm::vec3>& bottom, const std::vector<glm::vec3>& top,
              const std::vector<glm::vec3>& normals) {
  const auto first = static_cast<std::uint32_t>(m.vertices.size());
  for (size_t k = 0; k < bottom.size(); ++k) {
    add_vertex(m, bottom[k], normals[k]);
    add_vertex(m, top[k], normals[k]);
  }
  for (std::uint32_t k = 0; k + 1 < bottom.size(); ++k) {
    const std::uint32_t b0 = first + 2 * k, t0 = b0 + 1, b1 = b0 + 2, t1 = b0 + 3;
    add_triangle(m, b0, b1, t1);
    add_triangle(m, b0, t1, t0);
  }
}

Mesh frustum_mesh(const pdtrack::Solid& s, int around) {
  const float a0 = float(s.a0_m), b0 = float(s.b0_m), a1 = float(s.a1_m), b1 = float(s.b1_m);
  const float L = float(s.length_m);
  Mesh m;
  std::vector<glm::vec3> bottom, top, normals;
  for (int k = 0; k <= around; ++k) {
    const float phi = 2 * pi * float(k) / float(around);
    const float c = std::cos(phi), si = std::sin(phi);
    bottom.emplace_back(a0 * c, b0 * si, 0.0f);
    top.emplace_back(a1 * c, b1 * si, L);
    // Surface P(phi, z) = (a(z) cos, b(z) sin, z): n = dP/dphi x dP/dz, taken
    // at mid-height (a and b are linear, so the normal is nearly constant).
    const float a = 0.5f * (a0 + a1), b = 0.5f * (b0 + b1);
    const glm::vec3 dphi(-a * si, b * c, 0.0f), dz((a1 - a0) / L * c, (b1 - b0) / L * si, 1.0f);
    normals.push_back(glm::cross(dphi, dz));
  }
  add_wall(m, bottom, top, normals);
  std::vector<glm::vec3> bottom_cap(bottom.rbegin() + 1, bottom.rend());  // clockwise from +z: faces -z
  add_flat_polygon(m, bottom_cap, {0, 0, -1});
  std::vector<glm::vec3> top_cap(top.begin(), top.end() - 1);
  add_flat_polygon(m, top_cap, {0, 0, 1});
  return m;
}

Mesh ellipsoid_mesh(const pdtrack::Solid& s, int around, int rings) {
  const float a = float(s.a0_m), b = float(s.b0_m), c = float(s.length_m) / 2;
  Mesh m;
  for (int r = 0; r <= rings; ++r) {
    const float theta = pi * float(r) / float(rings);  // 0 at the -z pole
    const float z = -std::cos(theta), rho = std::sin(theta);
    for (int k = 0; k <= around; ++k) {
      const float phi = 2 * pi * float(k) / float(around);
      const glm::vec3 unit(rho * std::cos(phi), rho * std::sin(phi), z);
      add_vertex(m, glm::vec3(a * unit.x, b * unit.y, c + c * unit.z),
                 glm::vec3(unit.x / a, unit.y / b, unit.z / c));
    }
  }
  const auto row = static_cast<std::uint32_t>(around + 1);
  for (std::uint32_t r = 0; r < std::uint32_t(rings); ++r)
    for (std::uint32_t k = 0; k < std::uint32_t(around); ++k) {
      const std::uint32_t p = r * row + k, q = p + row;  // q is one band nearer +z
      add_triangle(m, p, p + 1, q + 1);
      add_triangle(m, p, q + 1, q);
    }
  return m;
}

// A convex cross-section of the elliptical cylinder x^2/a^2 + y^2/b^2 <= 1
// cut by |x| <= h a (core) or x >= h a (cap), extruded along z: pieces of
// elliptical arc (smooth) and straight chords (flat), counter-clockwise.
Mesh cut_cylinder_mesh(const pdtrack::Solid& s, int around, bool core) {
  const float a = float(s.a0_m), b = float(s.b0_m), L = float(s.length_m), h = float(s.cut);
  const float phi_cut = std::acos(h);  // where the chord x = h a meets the ellipse
  Mesh m;
  std::vector<glm::vec3> outline;  // for the end faces
  auto arc = [&](float from, float to) {
    const int n = std::max(2, int(std::ceil(float(around) * (to - from) / (2 * pi))));
    std::vector<glm::vec3> bottom, top, normals;
    for (int k = 0; k <= n; ++k) {
      const float phi = from + (to - from) * float(k) / float(n);
      const glm::vec3 p(a * std::cos(phi), b * std::sin(phi), 0.0f);
      bottom.push_back(p);
      top.push_back(p + glm::vec3(0, 0, L));
      normals.emplace_back(std::cos(phi) / a, std::sin(phi) / b, 0.0f);
      if (k < n) outline.push_back(p);
    }
    add_wall(m, bottom, top, normals);
  };
  auto chord = [&](glm::vec3 from, glm::vec3 to, glm::vec3 normal) {
    add_wall(m, {from, to}, {from + glm::vec3(0, 0, L), to + glm::vec3(0, 0, L)}, {normal, normal});
    outline.push_back(from);
  };
  const float yc = b * std::sin(phi_cut);
  if (core) {
    arc(phi_cut, pi - phi_cut);
    chord({-h * a, yc, 0}, {-h * a, -yc, 0}, {-1, 0, 0});
    arc(pi + phi_cut, 2 * pi - phi_cut);
    chord({h * a, -yc, 0}, {h * a, yc, 0}, {1, 0, 0});
  } else {
    arc(-phi_cut, phi_cut);
    chord({h * a, yc, 0}, {h * a, -yc, 0}, {-1, 0, 0});
  }
  std::vector<glm::vec3> bottom_face(outline.rbegin(), outline.rend());
  add_flat_polygon(m, bottom_face, {0, 0, -1});
  std::vector<glm::vec3> top_face;
  for (const auto& p : outline) top_face.push_back(p + glm::vec3(0, 0, L));
  add_flat_polygon(m, top_face, {0, 0, 1});
  return m;
}

}  // namespace

Mesh solid_mesh(const pdtrack::Solid& solid, const Tessellation& t) {
  switch (solid.kind) {
    case pdtrack::SolidKind::elliptical_frustum: return frustum_mesh(solid, t.around);
    case pdtrack::SolidKind::ellipsoid: return ellipsoid_mesh(solid, t.around, t.rings);
    case pdtrack::SolidKind::elliptical_cylinder_cap: return cut_cylinder_mesh(solid, t.around, false);
    case pdtrack::SolidKind::elliptical_cylinder_core: return cut_cylinder_mesh(solid, t.around, true);
  }
  return {};
}

Mesh unit_cylinder_mesh(int around) {
  pdtrack::Solid s;
  s.a0_m = s.b0_m = s.a1_m = s.b1_m = 1.0;
  s.length_m = 1.0;
  return frustum_mesh(s, around);
}

Mesh unit_sphere_mesh(int around, int rings) {
  pdtrack::Solid s;
  s.kind = pdtrack::SolidKind::ellipsoid;
  s.a0_m = s.b0_m = 1.0;
  s.length_m = 2.0;
  Mesh m = ellipsoid_mesh(s, around, rings);
  for (auto& v : m.vertices) v.position_m.z -= 1.0f;  // centre it on the origin
  return m;
}

Mesh unit_box_mesh() {
  Mesh m;
  // Each face its own four vertices (flat normals), counter-clockwise from outside.
  for (int axis = 0; axis < 3; ++axis)
    for (float sign : {-1.0f, 1.0f}) {
      glm::vec3 n(0.0f), u(0.0f), v(0.0f);
      n[axis] = sign;
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = sign;  // u x v = sign * n-axis: outward
      const auto base = std::uint32_t(m.vertices.size());
      for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
        m.vertices.push_back({n + c.x * u + c.y * v, n});
      m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  return m;
}

std::vector<glm::vec3> ground_grid_lines(float half_extent_m, float spacing_m) {
  std::vector<glm::vec3> lines;
  const int n = int(std::floor(half_extent_m / spacing_m));
  for (int k = -n; k <= n; ++k) {
    const float u = float(k) * spacing_m;
    lines.insert(lines.end(), {{u, -half_extent_m, 0}, {u, half_extent_m, 0}});
    lines.insert(lines.end(), {{-half_extent_m, u, 0}, {half_extent_m, u, 0}});
  }
  return lines;
}

double mesh_volume_m3(const Mesh& mesh) {
  double six_v = 0;
  for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
    const glm::dvec3 p0 = mesh.vertices[mesh.indices[k]].position_m;
    const glm::dvec3 p1 = mesh.vertices[mesh.indices[k + 1]].position_m;
    const glm::dvec3 p2 = mesh.vertices[mesh.indices[k + 2]].position_m;
    six_v += glm::dot(p0, glm::cross(p1, p2));
  }
  return six_v / 6.0;
}

}  // namespace sandbox
