#include "tracker/getup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dynamics/kinematics.hpp"
#include "math/rotation.hpp"
#include "pdtrack/human.hpp"

namespace pdtrack {

Quat yaw_part(const Quat& q) {
  const double n = std::sqrt(q.w * q.w + q.z * q.z);
  if (!(n > 1e-12)) return identity_quat();  // a half turn about a horizontal axis: no yaw to speak of
  return Quat(q.w / n, 0.0, 0.0, q.z / n);
}

Anchor anchor_onto(const BodyPose& clip_root, const BodyPose& character_root, bool horizontal_only) {
  Anchor a;
  a.yaw = yaw_part(character_root.world_from_body * glm::conjugate(clip_root.world_from_body));
  a.shift_m = character_root.origin_world_m - a.yaw * clip_root.origin_world_m;
  if (horizontal_only) a.shift_m.z = 0.0;
  return a;
}

TargetBuffer::TargetBuffer(const Model& model)
    : state(State::zero(model)),
      acceleration(static_cast<size_t>(model.dof()), 0.0),
      poses(static_cast<size_t>(model.body_count())),
      velocities(static_cast<size_t>(model.body_count())) {}

TrajectorySample anchored_sample(const TrajectorySample& in, const Anchor& a, bool at_rest, TargetBuffer& out) {
  const State& s = *in.state;
  out.state.root_position_world_m = a.yaw * s.root_position_world_m + a.shift_m;
  std::copy(s.rotation.begin(), s.rotation.end(), out.state.rotation.begin());
  out.state.rotation[0] = glm::normalize(a.yaw * s.rotation[0]);
  for (size_t b = 0; b < out.poses.size(); ++b) {
    out.poses[b].world_from_body = glm::normalize(a.yaw * in.poses[b].world_from_body);
    out.poses[b].origin_world_m = a.yaw * in.poses[b].origin_world_m + a.shift_m;
  }
  if (at_rest) {
    std::fill(out.state.velocity.begin(), out.state.velocity.end(), 0.0);
    std::fill(out.acceleration.begin(), out.acceleration.end(), 0.0);
    std::fill(out.velocities.begin(), out.velocities.end(), BodyVelocity{});
    return out.sample();
  }
  std::copy(s.velocity.begin(), s.velocity.end(), out.state.velocity.begin());
  std::copy(in.acceleration.begin(), in.acceleration.end(), out.acceleration.begin());
  // The root's blocks are world vectors (state.hpp): turned; the joints' are in their bodies' frames.
  for (int block : {0, 3}) {
    set_block3(out.state.velocity, block, a.yaw * block3(s.velocity, block));
    set_block3(out.acceleration, block, a.yaw * block3(in.acceleration, block));
  }
  for (size_t b = 0; b < out.velocities.size(); ++b) {
    out.velocities[b].omega_world = a.yaw * in.velocities[b].omega_world;
    out.velocities[b].origin_velocity_world = a.yaw * in.velocities[b].origin_velocity_world;
  }
  return out.sample();
}

TrajectorySample blended_sample(const Model& model, const State& from, const TrajectorySample& to, double w,
                                double w_rate, double w_accel, TargetBuffer& out) {
  const State& b = *to.state;
  State& s = out.state;
  const Vec3 dp = b.root_position_world_m - from.root_position_world_m;
  s.root_position_world_m = from.root_position_world_m + w * dp;
  // Each rotation q(w) = a exp(w v), v = log(a^-1 b) in a's (the moving
  // frame's) coordinates: its angular velocity there is dw/dt v.
  for (size_t i = 0; i < s.rotation.size(); ++i) {
    const Quat& a = from.rotation[i];
    Quat target = b.rotation[i];
    if (glm::dot(a, target) < 0.0) target = -target;
    const Vec3 v = rotation_vector(glm::conjugate(a) * target);
    s.rotation[i] = glm::normalize(a * quat_from_rotation_vector(w * v));
    const int offset = Model::dof_offset(static_cast<int>(i));
    if (i == 0) {
      // The root's angular velocity is in the world: turned by the blended orientation.
      const Vec3 v_world = s.rotation[0] * v;
      set_block3(s.velocity, 0, w_rate * v_world + w * block3(b.velocity, 0));
      set_block3(out.acceleration, 0, w_accel * v_world + w * block3(to.acceleration, 0));
      set_block3(s.velocity, 3, w_rate * dp + w * block3(b.velocity, 3));
      set_block3(out.acceleration, 3, w_accel * dp + w * block3(to.acceleration, 3));
    } else {
      set_block3(s.velocity, offset, w_rate * v + w * block3(b.velocity, offset));
      set_block3(out.acceleration, offset, w_accel * v + w * block3(to.acceleration, offset));
    }
  }
  forward_kinematics(model, s, out.poses);
  body_velocities(model, s, out.poses, out.velocities);
  return out.sample();
}

BlendWeight smoothstep(double t_s, double duration_s) {
  if (!(duration_s > 0.0) || t_s >= duration_s) return {};
  const double x = std::max(0.0, t_s / duration_s);
  return BlendWeight{x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x) / duration_s,
                     (6.0 - 12.0 * x) / (duration_s * duration_s)};
}

GetUpClip make_getup_clip(const Model& trajectory_model, const RetargetedMotion& clip, Differences differences) {
  GetUpClip g;
  g.name = clip.info.source_file.stem().string();
  g.motion = std::make_shared<const DesiredMotion>(Trajectory(trajectory_model, clip.frames, clip.rate_hz, differences));
  return g;
}

bool lies_face_down(const BodyPose& thorax) {
  const Vec3 forward = thorax.world_from_body * Vec3(0.0, 1.0, 0.0);
  return forward.z < 0.0;
}

double trunk_tilt_rad(const BodyPose& thorax) {
  const Vec3 spine = rotated_unit_z(thorax.world_from_body);
  return std::acos(std::clamp(spine.z, -1.0, 1.0));
}

double pelvis_over_feet_m(std::span<const BodyPose> poses) {
  const double lower_foot_z = std::min(poses[static_cast<size_t>(HumanBody::left_foot)].origin_world_m.z,
                                       poses[static_cast<size_t>(HumanBody::right_foot)].origin_world_m.z);
  return poses[static_cast<size_t>(HumanBody::pelvis)].origin_world_m.z - lower_foot_z;
}

int best_matching_frame(const Trajectory& clip, const State& lying, double search_fraction) {
  const int end = std::max(1, static_cast<int>(std::lround(search_fraction * clip.frame_count())));
  const Vec3 up = rotated_unit_z(lying.rotation[0]);
  int best = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int n = 0; n < std::min(end, clip.frame_count()); ++n) {
    const State& c = clip.state(n);
    const Vec3 clip_up = rotated_unit_z(c.rotation[0]);
    double cost = std::acos(std::clamp(glm::dot(up, clip_up), -1.0, 1.0));
    for (size_t i = 1; i < c.rotation.size(); ++i) cost += angle_between_rad(c.rotation[i], lying.rotation[i]);
    if (cost < best_cost) {
      best_cost = cost;
      best = n;
    }
  }
  return best;
}

}  // namespace pdtrack
