#include "picking.hpp"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

namespace sandbox {
namespace {

// Moller-Trumbore; returns the ray parameter t > 0 or a negative number.
double ray_triangle(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& p0, const glm::dvec3& p1,
                    const glm::dvec3& p2) {
  const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0, pv = glm::cross(d, e2);
  const double det = glm::dot(e1, pv);
  if (std::abs(det) < 1e-14) return -1;
  const double inv = 1.0 / det;
  const glm::dvec3 tv = o - p0;
  const double u = glm::dot(tv, pv) * inv;
  if (u < 0 || u > 1) return -1;
  const glm::dvec3 qv = glm::cross(tv, e1);
  const double v = glm::dot(d, qv) * inv;
  if (v < 0 || u + v > 1) return -1;
  return glm::dot(e2, qv) * inv;
}

}  // namespace

glm::dmat4 world_from_solid(const pdtrack::BodyPose& pose, const pdtrack::Solid& solid) {
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), pose.origin_world_m) * glm::mat4_cast(pose.world_from_body);
  return glm::translate(m, solid.origin_m) * glm::mat4_cast(solid.body_from_solid);
}

std::optional<BodyHit> pick_body(const Ray& ray, const pdtrack::Model& model, std::span<const Mesh> body_meshes,
                                 std::span<const pdtrack::BodyPose> poses) {
  std::optional<BodyHit> best;
  for (int i = 0; i < model.body_count(); ++i) {
    const glm::dmat4 w = world_from_solid(poses[size_t(i)], model.body(i).solid);
    // The solid transform is rigid, so t along the transformed ray is metres too.
    const glm::dmat4 solid_from_world = glm::inverse(w);
    const glm::dvec3 o = glm::dvec3(solid_from_world * glm::dvec4(ray.origin_world_m, 1.0));
    const glm::dvec3 d = glm::dvec3(solid_from_world * glm::dvec4(ray.direction_world, 0.0));
    const Mesh& mesh = body_meshes[size_t(i)];
    for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
      const double t = ray_triangle(o, d, mesh.vertices[mesh.indices[k]].position_m,
                                    mesh.vertices[mesh.indices[k + 1]].position_m,
                                    mesh.vertices[mesh.indices[k + 2]].position_m);
      if (t > 0 && (!best || t < best->distance_m))
        best = BodyHit{i, t, ray.origin_world_m + t * ray.direction_world};
    }
  }
  return best;
}

}  // namespace sandbox
