#pragma once
// The three state-error methods of the paper (sec. 3): for every joint i the
// error e_i and its rate edot_i between the desired theta and measured q,
// expressed in the coordinates of joint i (docs/methods.md):
//  - the root (6 DOF): [rotation; translation] in the world frame;
//  - a spherical joint (3 DOF): a rotation vector in the measured child frame,
//    the frame Bullet's joint velocities are expressed in.
#include <span>
#include <string_view>
#include <vector>

#include "pdtrack/measurement.hpp"
#include "pdtrack/trajectory.hpp"

namespace pdtrack {

enum class ErrorMethod {
  local,                // eq. (3)
  world,                // eq. (4), generalised to an accumulated error from a reference frame
  linear_compensation,  // eq. (6)-(10)
};

// The reference frame l of the accumulated (World Space) error (sec. 3.2).
enum class ReferenceFrame {
  world,  // l = 0: the paper's World Space Error
  root,   // l = 1: egocentric, as Dynamo [WJM06] used
};

struct ErrorSettings {
  ErrorMethod method = ErrorMethod::local;
  double beta = 1.0;  // Linear Compensation weight in [0, 1] (eq. 9); scales the angle and the eq. (10) term
  ReferenceFrame reference = ReferenceFrame::world;  // of the World (accumulated) method; Linear Compensation is world-referenced as printed
};

std::string_view to_string(ErrorMethod method);
std::string_view to_string(ReferenceFrame frame);
// Parses "local", "world", "lincomp" (or "linear_compensation"); throws std::invalid_argument.
ErrorMethod parse_error_method(std::string_view name);
ReferenceFrame parse_reference_frame(std::string_view name);

// What Linear Compensation computed for one body (for display and tests).
struct CompensationTarget {
  Vec3 target_world_m = Vec3(0.0);      // z_i, eq. (6)
  Quat compensated = Quat(1, 0, 0, 0);  // 0theta'_i, eq. (9)
  bool active = false;                  // false for leaves and other methods
};

// e and edot have Model::dof() entries. `compensation` (optional, body_count
// entries) receives Linear Compensation's targets.
void state_error(const Model& model, const Trajectory& trajectory, const TrajectorySample& desired,
                 const Measurement& measured, const ErrorSettings& settings, std::span<double> e,
                 std::span<double> edot, std::span<CompensationTarget> compensation = {});

}  // namespace pdtrack
