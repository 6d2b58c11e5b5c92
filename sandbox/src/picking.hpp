#pragma once
// Which body a click hits: the camera ray against the same triangle meshes
// the renderer draws, each placed by its body's world pose.
#include <optional>
#include <span>

#include "camera.hpp"
#include "meshes.hpp"
#include "dynamics/kinematics.hpp"
#include "pdtrack/model.hpp"

namespace sandbox {

struct BodyHit {
  int body = -1;
  double distance_m = 0;
  glm::dvec3 point_world_m{0.0};
};

// The world transform of a body's solid: world_from_body, then the solid's
// placement in the body (origin_m, body_from_solid).
glm::dmat4 world_from_solid(const pdtrack::BodyPose& pose, const pdtrack::Solid& solid);

// Nearest hit of `ray` on the bodies' meshes (solid frames), if any.
std::optional<BodyHit> pick_body(const Ray& ray, const pdtrack::Model& model, std::span<const Mesh> body_meshes,
                                 std::span<const pdtrack::BodyPose> poses);

}  // namespace sandbox
