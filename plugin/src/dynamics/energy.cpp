#include "dynamics/energy.hpp"

namespace pdtrack {

double kinetic_energy_j(const Model& model, std::span<const BodyPose> poses, std::span<const BodyVelocity> velocities) {
  double e = 0.0;
  for (int i = 0; i < model.body_count(); ++i) {
    const Body& b = model.body(i);
    const BodyPose& pose = poses[static_cast<size_t>(i)];
    const BodyVelocity& v = velocities[static_cast<size_t>(i)];
    const Vec3 v_com = v.origin_velocity_world + glm::cross(v.omega_world, pose.world_from_body * b.com_m);
    const Vec3 omega_body = glm::conjugate(pose.world_from_body) * v.omega_world;  // principal axes: the body's
    e += 0.5 * b.mass_kg * glm::dot(v_com, v_com) + 0.5 * glm::dot(omega_body, b.inertia_com_kgm2 * omega_body);
  }
  return e;
}

}  // namespace pdtrack
