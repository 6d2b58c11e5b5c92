#pragma once
// The value types every part of pdtrack speaks in: GLM double vectors and
// quaternions, and a body's world pose and velocity.
//
// Conventions (docs/conventions.md): SI units, right-handed frames, Z up,
// active rotations, quaternions as glm::dquat (constructor order w, x, y, z).
// A rotation named `a_from_b` maps coordinates in frame b to frame a.
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace pdtrack {

using Vec3 = glm::dvec3;
using Mat3 = glm::dmat3;
using Quat = glm::dquat;

inline Quat identity_quat() { return Quat(1.0, 0.0, 0.0, 0.0); }

// A body's frame in the world: origin at its joint (docs/conventions.md).
struct BodyPose {
  Quat world_from_body = Quat(1, 0, 0, 0);
  Vec3 origin_world_m = Vec3(0.0);  // the body's joint
};

struct BodyVelocity {
  Vec3 omega_world = Vec3(0.0);            // rad/s
  Vec3 origin_velocity_world = Vec3(0.0);  // m/s, velocity of the body's origin
};

// World position of a point given in a body's frame.
inline Vec3 world_point(const BodyPose& pose, const Vec3& point_body_m) {
  return pose.origin_world_m + pose.world_from_body * point_body_m;
}

}  // namespace pdtrack
