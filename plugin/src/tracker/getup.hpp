#pragma once
// Getting up (docs/recovery.md): the get-up clips as desired motions on the
// tracker's trajectory model, the choice of clip (face down or up), the
// best-matching start frame, re-anchoring a clip to where the character
// lies and faces, and the blend of one desired pose into another. All
// allocation happens when the clips are set or a buffer is made; per tick
// the functions write into a TargetBuffer.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "control/trajectory.hpp"
#include "pdtrack/motion.hpp"
#include "tracker/desired_motion.hpp"

namespace pdtrack {

// A rigid re-placement of a clip in the world: a turn about the world's up
// (+Z, docs/conventions.md) and a shift, p -> yaw p + shift.
struct Anchor {
  Quat yaw = identity_quat();
  Vec3 shift_m = Vec3(0.0);
  bool identity() const { return yaw == identity_quat() && shift_m == Vec3(0.0); }
};

// The turn about +Z closest to q (its twist about Z: the projection of the
// quaternion onto rotations about that axis).
Quat yaw_part(const Quat& q);
// The anchor that puts `clip_root` (a clip's root pose) on `character_root`:
// the turn is the yaw of the difference; with `horizontal_only` the shift
// keeps the clip's heights (its floor), else it matches the origins exactly.
Anchor anchor_onto(const BodyPose& clip_root, const BodyPose& character_root, bool horizontal_only);

// A desired sample's storage, sized once for a model.
struct TargetBuffer {
  explicit TargetBuffer(const Model& model);
  State state;
  std::vector<double> acceleration;
  std::vector<BodyPose> poses;
  std::vector<BodyVelocity> velocities;
  TrajectorySample sample() const { return TrajectorySample{&state, acceleration, poses, velocities}; }
};

// `in` re-placed by `anchor` (world-frame parts turned and shifted; joint parts unchanged), at rest when `at_rest`.
TrajectorySample anchored_sample(const TrajectorySample& in, const Anchor& anchor, bool at_rest, TargetBuffer& out);

// The blend of the still pose `from` into the sample `to` (both in the
// world) at weight w in [0, 1] moving at dw/dt `w_rate` and d2w/dt2
// `w_accel`: configurations interpolated (positions linearly, rotations
// along their shortest arcs), the blend's own velocity and acceleration plus
// w times `to`'s, the world poses and velocities by forward kinematics on `model`.
TrajectorySample blended_sample(const Model& model, const State& from, const TrajectorySample& to, double w,
                                double w_rate, double w_accel, TargetBuffer& out);

// The smoothstep 3w^2 - 2w^3 of t / duration and its first two time derivatives.
struct BlendWeight {
  double w = 1.0, rate = 0.0, accel = 0.0;
};
BlendWeight smoothstep(double t_s, double duration_s);

// The two DeepMimic get-up clips (humanoid3d_getup_facedown / _faceup) as
// desired motions on a trajectory model: their joint rotations and root
// poses, as retargeted, on that model's bodies.
struct GetUpClip {
  std::string name;
  std::shared_ptr<const DesiredMotion> motion;
};
struct GetUpClips {
  GetUpClip face_down, face_up;
};
GetUpClip make_getup_clip(const Model& trajectory_model, const RetargetedMotion& clip, Differences differences);

// Face down when the thorax's forward axis (its +y: +z up the spine, +x the
// character's right, docs/conventions.md) points below the horizontal.
bool lies_face_down(const BodyPose& thorax);
// The thorax's spine axis against the world's up, rad.
double trunk_tilt_rad(const BodyPose& thorax);
// The pelvis's height over the lower foot (m, along the world's z).
double pelvis_over_feet_m(std::span<const BodyPose> poses);

// The frame of `clip` (among the first `search_fraction` of it) nearest to
// the pose `lying`: among the frames whose root's up axis is within 0.5 rad
// of the character's (the heading is free: the clip is re-anchored to it),
// the least sum over joints of the angle between the joint rotations; if no
// frame is that close, the one whose root is least tilted away. Ties: the earliest.
int best_matching_frame(const Trajectory& clip, const State& lying, double search_fraction = 0.5);

}  // namespace pdtrack
