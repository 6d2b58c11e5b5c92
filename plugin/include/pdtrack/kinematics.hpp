#pragma once
// Forward kinematics: world poses and velocities of every body from a State.
#include <span>

#include "pdtrack/state.hpp"

namespace pdtrack {

struct BodyPose {
  Quat world_from_body = Quat(1, 0, 0, 0);
  Vec3 origin_world_m = Vec3(0.0);  // the body's joint
};

struct BodyVelocity {
  Vec3 omega_world = Vec3(0.0);            // rad/s
  Vec3 origin_velocity_world = Vec3(0.0);  // m/s, velocity of the body's origin
};

// poses.size() == model.body_count().
void forward_kinematics(const Model& model, const State& state, std::span<BodyPose> poses);

// Poses must come from forward_kinematics on the same state.
void body_velocities(const Model& model, const State& state, std::span<const BodyPose> poses,
                     std::span<BodyVelocity> velocities);

// World position of a point given in a body's frame.
inline Vec3 world_point(const BodyPose& pose, const Vec3& point_body_m) {
  return pose.origin_world_m + pose.world_from_body * point_body_m;
}

}  // namespace pdtrack
