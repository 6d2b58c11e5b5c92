#pragma once
// Forward kinematics: world poses and velocities of every body from a State.
#include <span>

#include "pdtrack/math.hpp"
#include "pdtrack/state.hpp"

namespace pdtrack {

// poses.size() == model.body_count().
void forward_kinematics(const Model& model, const State& state, std::span<BodyPose> poses);

// Poses must come from forward_kinematics on the same state.
void body_velocities(const Model& model, const State& state, std::span<const BodyPose> poses,
                     std::span<BodyVelocity> velocities);

// The world velocity of the point p_world fixed to a body at `pose` moving with `v`.
inline Vec3 point_velocity(const BodyPose& pose, const BodyVelocity& v, const Vec3& p_world) {
  return v.origin_velocity_world + glm::cross(v.omega_world, p_world - pose.origin_world_m);
}

}  // namespace pdtrack
