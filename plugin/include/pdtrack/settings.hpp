#pragma once
// Everything a tracker is configured with, in one place:
//  - TrackedMotionOptions: fixed when the motion is prepared (the models, the
//    trajectory's differences), shared by every tracker of that motion;
//  - TrackerSettings: live, changed at any tick without a reset (the error
//    method, its options, the gains, the limits);
//  - TrackerOptions: both, for the tracker that prepares its own motion.
// The runner and the sandbox embed these structs rather than mirroring their
// fields (docs/conventions.md).
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "pdtrack/contact.hpp"
#include "pdtrack/model.hpp"
#include "pdtrack/recovery.hpp"

namespace pdtrack {

// ---- The state-error methods (paper sec. 3; docs/methods.md) ----

enum class ErrorMethod {
  local,                // eq. (3)
  world,                // eq. (4), generalised to an accumulated error from a reference frame
  linear_compensation,  // eq. (6)-(10)
  // Ours: Linear Compensation's geometry applied to the desired motion
  // (theta*, the motion retargeted to the simulated model, made once per
  // motion), tracked with the World error; the World method exactly at
  // scale 1 (docs/methods.md).
  feedforward_compensation,
};

// The reference frame l of the accumulated (World Space) error (sec. 3.2).
enum class ReferenceFrame {
  world,  // l = 0: the paper's World Space Error
  root,   // l = 1: egocentric, as Dynamo [WJM06] used
};

struct ErrorSettings {
  ErrorMethod method = ErrorMethod::local;
  // Compensation weight in [0, 1] (eq. 9): Linear Compensation's angle and
  // eq. (10) term, and the feed-forward compensation's angle (a new beta
  // makes its theta* when set, not per tick).
  double beta = 1.0;
  // Of the World (accumulated) method, and of the feed-forward compensation
  // (the World error against theta*); Linear Compensation is world-referenced as printed.
  ReferenceFrame reference = ReferenceFrame::world;
};

std::string_view to_string(ErrorMethod method);
std::string_view to_string(ReferenceFrame frame);
// Parses "local", "world", "lincomp" (or "linear_compensation"), "ffcomp" (or
// "feedforward_compensation"); throws std::invalid_argument.
ErrorMethod parse_error_method(std::string_view name);
ReferenceFrame parse_reference_frame(std::string_view name);

// ---- The PD gains of eq. (11)-(12) ----

struct Gains {
  double kp = 200.0;               // 1/s^2, eq. (12)
  double kv = 28.284271247461902;  // 1/s, 2 sqrt(kp): critically damped
  // Optional per-body overrides (body_count entries each; empty = none; a
  // negative entry means "use the default").
  std::vector<double> kp_per_body, kv_per_body;

  static Gains critically_damped(double kp);
  double kp_of(int body) const;
  double kv_of(int body) const;
};

// ---- How the measured and the desired velocities are formed ----

enum class VelocitySource {
  // The paper's (sec. 4.1): first-order backward differences of the measured
  // transforms over one tick (joint velocities from the joint rotations,
  // world velocities from the world transforms). The default (docs/methods.md).
  backward_difference,
  // The simulator's own generalised velocities (exact in reduced coordinates).
  simulator,
};

enum class Differences {
  // The paper's eq. (13): first-order forward differences, thetadot_n = (theta_{n+1} - theta_n) / h,
  // thetaddot_n = (theta_{n+2} - 2 theta_{n+1} + theta_n) / h^2.
  paper,
  // Aligned with a semi-implicit Euler step (v_{n+1} = v_n + a_n h; q_{n+1} = q_n (+) v_{n+1} h):
  // thetadot_n = (theta_n - theta_{n-1}) / h, thetaddot_n = (thetadot_{n+1} - thetadot_n) / h.
  // An exact model then tracks exactly (docs/methods.md).
  aligned,
};

std::string_view to_string(VelocitySource source);  // "backward_difference", "simulator"
std::string_view to_string(Differences differences);  // "paper", "aligned"
VelocitySource parse_velocity_source(std::string_view name);
Differences parse_differences(std::string_view name);

// ---- Build time: what a TrackedMotion is made with ----

struct TrackedMotionOptions {
  double scale = 1.0;  // the simulated model's kinematic dimensions (paper: 1.0 and 1.1)
  Differences differences = Differences::paper;
  double model_error_fraction = 0.0;  // the controller's masses/inertias off by +-fraction
  std::uint64_t model_error_seed = 1;
  // The models' gravity: it must be the world's (a Tracker refuses a
  // mismatch; the Tracker that prepares its own motion takes the world's).
  Vec3 gravity_world_m_s2 = standard_gravity_world();
  // Contact mode (pdtrack/contact.hpp): the shapes, the self-collision
  // filter and the floor, computed from the clip here. Off by default (the
  // paper's isolated character).
  ContactSettings contact;
};

// ---- The controller in contact mode ----

// The paper's controller computes eq. (11)'s torques as if the character
// floated: the root (a fully actuated "invisible hand") supplies the whole
// body's weight and change of momentum, and contacts are disturbances. The
// contact-aware one (docs/contacts.md) first distributes the root's
// required wrench over the contacts that touch now and that the desired
// motion has touching, as forces inside their friction cones, then computes
// the joint torques with those forces acting (tau = ID(q, qdot, qddot*, f)):
// the legs push, and the root applies only the residual.
struct ContactControl {
  bool aware = false;               // false: the paper's (the default)
  double regularization = 1e-3;     // eps of the distribution's least squares: spreads the load
  // Forces are planned at the sole of a foot that touches a static surface
  // now, lies flat on it (within max_sole_tilt_deg), whose desired sole is
  // this close to that surface, and that moves slower than still_m_s (a
  // sliding or spinning foot does not stand). Other bodies get none.
  // Touching now: a contact point within touching_m of the surface at the
  // bodies' current poses. Bullet's contact solver holds a loaded point
  // 0.05-0.2 mm off the surface (measured: docs/contact-control.md, "Which
  // contacts"); a point farther off is one Bullet pushes at only if the
  // step closes its gap, and a plan the ground does not deliver turns the
  // foot over.
  double touching_m = 2.5e-4;
  double desired_contact_m = 0.01;
  double still_m_s = 0.3;
  double max_sole_tilt_deg = 5.0;
  // The planted points come to rest over this many ticks: about one, as
  // Bullet's contact solver stops them (a much slower rest is a plan the
  // ground does not follow: 8.9% residual standing at 5). Not exactly one:
  // that rest and Bullet's, both stopping the points within the step, make
  // a two-tick oscillation of the load between the feet that grows
  // (measured standing: docs/contact-control.md, "The stance's rest").
  double stance_rest_ticks = 1.2;
  // A body's planned load grows by at most this fraction of the body weight
  // a tick beyond what the ground delivered to it in the last step.
  double load_ramp = 1.0;
  // Plan only forces the ground cannot refuse: pushed along its planned
  // force alone, each point must still sink into the surface at at least
  // min_sink_fraction of the rate a push straight along the normal sinks
  // it (the point's inverse inertia, dynamics/contact_inertia.hpp). A force
  // that would let the point lift off when removed (a large friction force
  // at one point of a light foot) is one Bullet's solver can answer with
  // no force at all, and the ankle's torque, computed for it, turns the foot
  // over (docs/contact-control.md, "Forces the ground cannot refuse").
  // Negative: off, the full friction pyramids.
  double min_sink_fraction = 0.0;
};

// ---- Live: a tracker's settings, changed at any tick ----

struct TrackerSettings {
  ErrorSettings error;
  Gains gains;
  VelocitySource velocity = VelocitySource::backward_difference;
  // Restart at the first frame after the last; else, once the last frame
  // is reached, hold its pose at rest (zero velocity and acceleration).
  bool loop = false;
  // Root and muscle strength and the recovery state machine (pdtrack/recovery.hpp, docs/recovery.md).
  RootStrength root;
  MuscleStrength muscles;
  RecoverySettings recovery;
  // Per-joint torque limit (N m; the root's force in N): 0 = off (default).
  // A joint's torque vector (and the root's moment and force, each) is held
  // to this magnitude as a saturated actuator; the other joints' torques
  // account for the motion that leaves (dynamics/torque_limit.hpp,
  // docs/reliability.md).
  double torque_limit = 0.0;
  // Per-body overrides of torque_limit (body_count entries; empty = none; a
  // negative entry means "use torque_limit", 0 = no limit on that body).
  std::vector<double> torque_limit_per_body;
  // In contact mode: the contact-aware controller or the paper's.
  ContactControl contact;
  // Every body's world angular speed is held to this before every tick
  // (rad/s; 0: off; BulletCharacter::clamp_angular_speeds, which never adds
  // energy). Bullet steps the velocity terms explicitly: a body turning a
  // large part of a turn in one tick is past what the step can integrate,
  // and its error grows without bound (measured: a hand hit by 137 N s went
  // 290, 943, 7656, 3e5 rad/s; a free root's body thrown 170 m by a foot
  // turned over at 1000 rad/s: docs/reliability.md). The default is a
  // quarter turn per tick at 100 Hz (pi/2 / 0.01 s; Jolt's default is an
  // eighth of a turn per 60 Hz step, 47 rad/s); it is above the fastest
  // human segment (a pitcher's upper arm, ~130 rad/s): under the paper's
  // controller no clip of ours reaches it (its tables are unchanged by it);
  // the contact-aware controller's feet do where they turn over. Off
  // tracking (unpinned, recovering, dead) RecoverySettings's lower limit
  // holds instead.
  double max_angular_speed_rad_s = 157.0;
};

// ---- Both, for a tracker that prepares its own motion ----

struct TrackerOptions {
  TrackedMotionOptions motion;
  TrackerSettings settings;
  // Where the divergence guard's log lines go; empty: stderr ("pdtrack: ...").
  std::function<void(const std::string& line)> log;
};

}  // namespace pdtrack
