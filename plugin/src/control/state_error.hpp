#pragma once
// The state-error methods (the paper's three, sec. 3, and our feed-forward
// compensation): for every joint i the error e_i and its rate edot_i between
// the desired sample and the measured q, expressed in the coordinates of
// joint i (docs/methods.md):
//  - the root (6 DOF): [rotation; translation] in the world frame;
//  - a spherical joint (3 DOF): a rotation vector in the measured child frame,
//    the frame Bullet's joint velocities are expressed in.
#include <span>
#include <string_view>
#include <vector>

#include "control/measurement.hpp"
#include "pdtrack/settings.hpp"
#include "control/trajectory.hpp"

namespace pdtrack {

// What Linear Compensation computed for one body (for display and tests).
struct CompensationTarget {
  Vec3 target_world_m = Vec3(0.0);      // z_i, eq. (6)
  Quat compensated = Quat(1, 0, 0, 0);  // 0theta'_i, eq. (9)
  bool active = false;                  // false for leaves and other methods
};

// `desired` is theta's sample, or theta*'s for the feed-forward compensation
// (whose error is then the World error: TrackedMotion makes theta*).
// `desired` is theta's sample, or theta*'s for the feed-forward compensation,
// whose error is then the World error (TrackedMotion makes theta*).
// e and edot have Model::dof() entries. `compensation` (optional, body_count
// entries) receives Linear Compensation's targets.
void state_error(const Model& model, const Trajectory& trajectory, const TrajectorySample& desired,
                 const Measurement& measured, const ErrorSettings& settings, std::span<double> e,
                 std::span<double> edot, std::span<CompensationTarget> compensation = {});

}  // namespace pdtrack
