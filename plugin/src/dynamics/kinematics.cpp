#include "dynamics/kinematics.hpp"

namespace pdtrack {

void forward_kinematics(const Model& model, const State& state, std::span<BodyPose> poses) {
  poses[0].world_from_body = state.rotation[0];
  poses[0].origin_world_m = state.root_position_world_m;
  for (int i = 1; i < model.body_count(); ++i) {
    const BodyPose& parent = poses[static_cast<size_t>(model.parent(i))];
    BodyPose& pose = poses[static_cast<size_t>(i)];
    pose.world_from_body = parent.world_from_body * state.rotation[static_cast<size_t>(i)];
    pose.origin_world_m = world_point(parent, model.body(i).origin_in_parent_m);
  }
}

void body_velocities(const Model& model, const State& state, std::span<const BodyPose> poses,
                     std::span<BodyVelocity> velocities) {
  const std::span<const double> v(state.velocity);
  velocities[0].omega_world = block3(v, 0);
  velocities[0].origin_velocity_world = block3(v, 3);
  for (int i = 1; i < model.body_count(); ++i) {
    const int p = model.parent(i);
    const BodyVelocity& vp = velocities[static_cast<size_t>(p)];
    const BodyPose& pose = poses[static_cast<size_t>(i)];
    const Vec3 lever = pose.origin_world_m - poses[static_cast<size_t>(p)].origin_world_m;
    BodyVelocity& vi = velocities[static_cast<size_t>(i)];
    vi.omega_world = vp.omega_world + pose.world_from_body * block3(v, Model::dof_offset(i));
    vi.origin_velocity_world = vp.origin_velocity_world + glm::cross(vp.omega_world, lever);
  }
}

}  // namespace pdtrack
