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

}  // namespace pdtrack
