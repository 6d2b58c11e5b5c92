#pragma once
// Joint limits of the 18-body human's 17 spherical joints (docs/recovery.md,
// "Joint limits"): for each joint an elliptical swing cone about a centre
// direction and a twist range about the body's own +z (its bone), from
// published human ranges of motion. They are what a limp character's joints
// are held to by physics/joint_limit_constraint.hpp (Bullet solver rows).
//
// Frames (docs/conventions.md): joint i's rotation is q = parent_from_body.
// A range is written in the body's REST frame, the frame it has in the
// standing anatomical pose of default_skeleton (arms at the sides, palms
// facing the thighs, feet flat), so that q_rest = parent_from_body at rest
// is the anatomical zero of every motion. The cone's centre is the rest
// frame turned by `centre_rad` (a rotation vector in the rest frame, no z
// part); the limit is measured on r = centre_from_body = exp(centre)^-1 *
// q_rest^-1 * q, decomposed as r = swing * twist (swing: the shortest arc
// taking +z to r +z; twist: about +z):
//   swing: its rotation vector theta a (a in the centre's xy plane) inside
//          the ellipse (theta a_x / span_x)^2 + (theta a_y / span_y)^2 <= 1;
//   twist: its angle in [twist_min, twist_max].
#include <array>

#include "pdtrack/human.hpp"
#include "pdtrack/math.hpp"

namespace pdtrack {

struct JointLimit {
  Quat parent_from_centre = identity_quat();  // q_rest * exp(centre_rad): the cone's centre as a joint rotation
  double swing_x_rad = 0.0, swing_y_rad = 0.0;  // the ellipse's half-spans about the centre's x and y (> 0)
  double twist_min_rad = 0.0, twist_max_rad = 0.0;
};

// Body i's limit at index i (index 0, the free root, unused).
using HumanJointLimits = std::array<JointLimit, human_body_count>;
// The table of docs/recovery.md, built once from human_range_of_motion and
// the rest frames of default_skeleton (they do not depend on the subject).
const HumanJointLimits& human_joint_limits();

// How far a joint rotation is outside its limit.
struct LimitViolation {
  double swing_rad = 0.0;           // f = theta - theta_max(phi) (> 0: outside the cone)
  Vec3 swing_axis_centre{0.0};      // a = z_centre x z_body / |.|, unit, in the centre frame (0 when the swing is ~0)
  // The gradient of f with respect to the body's angular velocity relative
  // to the parent, in the centre frame: df/dt = swing_gradient . omega_rel
  // exactly. theta's rate is omega . a; the ellipse's radius changes with
  // the swing's direction phi too, whose rate is -omega . e_theta / sin(theta)
  // (e_theta: where +z moves as theta grows), so the gradient is
  // a + theta_max'(phi) / sin(theta) e_theta. A row along a alone lets a
  // narrow cone's violation grow sideways (measured: the elbow's 8 degree
  // wide cone left by 0.2 rad in 3 ticks).
  Vec3 swing_gradient_centre{0.0};
  double twist_rad = 0.0;           // the twist angle, in (-pi, pi]
  // The gradient of the twist angle with respect to the relative angular
  // velocity, in the BODY frame: dtau/dt = twist_gradient_body . omega_body.
  // It is +z plus a coupling to the swing (the shortest arc's own rotation
  // about +z grows with the swing, as 1 - cos(theta)): a row along +z alone
  // lets the twist run away while the joint swings. Central differences
  // (step 1e-6 rad).
  Vec3 twist_gradient_body{0.0};
  double twist_over_rad = 0.0;      // > 0: beyond twist_max; < 0: below twist_min (by that much); 0 inside
  // The signed distance to the nearer end of the twist range (> 0 outside)
  // and which end: +1 twist_max, -1 twist_min.
  double twist_excess_rad = 0.0;
  double twist_side = 1.0;
};
LimitViolation limit_violation(const JointLimit& limit, const Quat& parent_from_body);
// The largest of the swing's and the twist's excess (rad, >= 0: 0 inside the limit).
double limit_excess_rad(const JointLimit& limit, const Quat& parent_from_body);

// The anatomical ranges (degrees, each >= 0), written once: the data table of
// docs/recovery.md with each number's source in joint_limits.cpp.
struct RangeOfMotionDeg {
  double flexion, extension;      // about the sagittal axis (see joint_limits.cpp for each joint's names)
  double abduction, adduction;    // about the frontal axis
  double rotation_external, rotation_internal;  // twist about the bone
};
RangeOfMotionDeg human_range_of_motion(int body);

}  // namespace pdtrack
