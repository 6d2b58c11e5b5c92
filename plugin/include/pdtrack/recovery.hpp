#pragma once
// Root and muscle strength, and the states of a character that can be
// knocked down and get back up (docs/recovery.md):
//
//   tracking --hit / drift--> unpinned --at rest--> recovering --clip end + blend--> tracking
//   any --kill--> dead --revive--> recovering
//
// The paper's fully actuated root (sec. 4.1) is an invisible hand of
// unlimited strength: RootMode::full (the default) keeps it, and under it
// only the game can change the state. RootMode::limited holds the root's
// force and moment each to a budget; RootMode::free gives the root nothing.
// Everything here is live (TrackerSettings), deterministic, and every state
// change shows in TrackerStatus and, if set, in the tracker's callback.
#include <string>
#include <vector>

namespace pdtrack {

enum class RootMode {
  full,     // the paper's: the root applies whatever eq. (11) asks of it
  limited,  // the root's force and its moment each held to a budget (RootStrength)
  free,     // no root actuation at all: the joints and the contacts do everything
};

struct RootStrength {
  RootMode mode = RootMode::full;
  // The limited root's budgets: the magnitude of the force (N) and of the
  // moment about the root's origin (N m). With `fractions_of_weight` they
  // are fractions of the body weight m g (the force) and of m g x 1 m (the
  // moment), so that one number fits any model.
  double max_force = 0.1;
  double max_moment = 0.1;
  bool fractions_of_weight = true;
};

// What games call muscle weight and physics blend weight.
struct MuscleStrength {
  // Per body, in [0, 1] (empty: all 1). Scales body i's PD acceleration
  // (eq. 11's kp e + kv edot: its stiffness and damping; the feed-forward
  // acceleration stays) and, when a torque limit is set, that limit (the
  // hybrid solve of dynamics/torque_limit.hpp then keeps the other joints
  // consistent with the weak one). Scaling the computed torques instead
  // would leave every ancestor's torque computed for an acceleration the
  // weakened joint no longer gives: measured, that spins hands and arms up
  // to 10^4 rad/s within half a second of a fall. Body 0 is the root, whose
  // strength is RootStrength's. A limp body is the dead state's, not strength 0's.
  std::vector<double> per_body;
  // For display only (Tracker::read_display_poses): 1 shows the simulated
  // pose, 0 the animated (desired) one, between: each body's pose blended.
  double blend_weight = 1.0;
};

enum class RecoveryState {
  tracking,    // following the clip (the root per RootStrength)
  unpinned,    // knocked: no root strength, weak muscles, falling or staggering
  recovering,  // at rest: getting up (a get-up clip) or lifted, strength ramping back
  dead,        // limp: damping only, joint limits (contact mode); stays until revived
};
const char* to_string(RecoveryState state);

// Thresholds and times of the state machine (docs/recovery.md says why each).
struct RecoverySettings {
  // Transitions from events (hits, drift, rest). Under RootMode::full they
  // never fire (the invisible hand cannot be knocked over); the game's
  // forced transitions always apply.
  bool events = true;
  // A hit unpins when its impulse on one body, divided by the whole body's
  // mass, exceeds this velocity change: the centre of mass pushed this fast
  // moves the capture point past the feet (0.4 m/s: a 0.13 m half foot at
  // sqrt(g / 1 m), Pratt et al. 2006), and a character that cannot step falls.
  double unpin_speed_m_s = 0.4;
  // The root drifting from its desired pose beyond either (a fall that no
  // single hit explains: a slow push, a limited root giving way).
  double drift_m = 0.25;
  double drift_rad = 0.6;
  // Unpinned: every joint at `unpinned_strength`, the hit body and its
  // neighbours (parent and children) at `hit_strength`.
  double unpinned_strength = 0.3;
  double hit_strength = 0.1;
  // At rest: the mass-weighted RMS speed of the bodies' origins below this
  // for `rest_hold_s`; unpinned for `unpinned_max_s` counts as at rest too
  // (a character wedged in a twitch must still get up).
  double rest_speed_m_s = 0.15;
  double rest_hold_s = 0.3;
  double unpinned_max_s = 4.0;
  // Lying: the thorax's spine axis more than this from the world's up.
  double lying_tilt_rad = 1.0;
  // Recovering: the muscles and the root ramp from their unpinned values
  // back to full over `ramp_s`; the get-up clip's last pose blends into the
  // interrupted clip over `blend_s`; without a get-up clip (or not lying)
  // the pose at rest blends into the interrupted clip over `lift_s`, the
  // root lifting it.
  double ramp_s = 1.0;
  double blend_s = 0.5;
  double lift_s = 1.5;
  // During recovering the root ramps to full strength (an assisted get-up)
  // whatever its mode; false: to the mode's own strength.
  bool assist_root = true;
  // Dead: each joint gets only a damping torque that decays its angular
  // velocity at this rate under its own inertia (control/strength.hpp).
  double dead_damping_per_s = 5.0;
  // Joint limits (contact mode; docs/recovery.md, "Joint limits"): each
  // spherical joint held inside a swing cone and a twist range from human
  // ranges of motion by rows of Bullet's constraint solver, while the
  // character is unpinned, recovering or dead. Never while tracking: the
  // tracked clip is followed exactly as without them.
  bool joint_limits = true;
  // Unpinned, recovering or dead, every body's world angular speed is held
  // to this instead of TrackerSettings::max_angular_speed_rad_s when lower
  // (rad/s; 0: the tracking limit alone). A knocked-down body spinning
  // faster than the 100 Hz step integrates gains energy without bound
  // (measured, docs/reliability.md: a 187 N s hit on a forearm under a
  // limited root reached 86 kJ and was thrown 21 m at 157 rad/s; the same
  // run at 200 or 400 Hz peaks at 2.3-2.4 kJ). Nothing the character does
  // off tracking needs more: Jolt's default for its bodies, ragdolls
  // included (an eighth of a turn per 60 Hz step, 0.25 pi x 60).
  double max_angular_speed_rad_s = 47.1;
};

// One state change, as the callback and TrackerStatus see it.
struct StateChange {
  RecoveryState from = RecoveryState::tracking, to = RecoveryState::tracking;
  long long tick = 0;  // TrackerStatus::ticks when it happened
  int body = -1;       // the hit body, when a hit caused it
  double impulse_ns = 0.0;
  std::string reason;  // e.g. "hit: 300 N s on thorax", "at rest, face down: getup_facedown from frame 12"
};

}  // namespace pdtrack
