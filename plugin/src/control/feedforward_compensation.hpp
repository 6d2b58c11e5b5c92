#pragma once
// Feed-forward compensation (docs/methods.md): Linear Compensation's
// geometry (paper sec. 3.3, Fig. 3, eq. 7-9) applied to the desired motion
// instead of the measured state. Walking the tree from the root down the
// *simulated* model, each non-leaf body is turned so that its primary
// child's joint, drawn from the body's compensated origin, points at that
// child's desired origin; the result theta* is the desired motion
// retargeted to the simulated dimensions, tracked with the World Space
// Error (eq. 4). It depends on the desired motion, the model and beta only,
// so it is computed once per motion (TrackedMotion), never per tick.
#include <span>
#include <vector>

#include "control/trajectory.hpp"
#include "dynamics/kinematics.hpp"
#include "pdtrack/model.hpp"
#include "pdtrack/state.hpp"

namespace pdtrack {

// One frame. `desired` are theta's world poses (the trajectory model's
// forward kinematics), `simulated` the model that tracks them (same bodies
// and tree, its own offsets). Writes the compensated world poses (theta*'s,
// `compensated`, body_count entries) and returns theta* as a configuration
// of `simulated` (velocity empty):
//  - the root keeps its desired pose (its origin is the desired one, so
//    there is nothing to aim; its translation is actuated);
//  - body i > 0: origin = compensated parent pose * the simulated model's
//    offset of joint i;
//  - a non-leaf body i > 0 with primary child c: R*_i = R'^beta R_theta,i,
//    R' the shortest rotation taking R_theta,i o_c (where c's joint would
//    be, seen from i, with i's desired orientation; o_c the simulated
//    offset, along +z) onto p_theta,c - p*_i (the desired origin of c seen
//    from i's compensated origin), its angle scaled by beta as in eq. (9);
//  - leaves keep their desired orientation.
State feedforward_compensated_configuration(const Model& simulated, std::span<const BodyPose> desired, double beta,
                                            std::span<BodyPose> compensated);

// theta* for every frame of `desired` (built on the trajectory model),
// differentiated like it (eq. 13, the same Differences): a Trajectory on
// `simulated`.
Trajectory feedforward_compensated_trajectory(const Model& simulated, const Trajectory& desired, double beta);

}  // namespace pdtrack
