#include "pdtrack/rnea.hpp"

namespace pdtrack {

RneaWorkspace::RneaWorkspace(const Model& model) {
  const auto n = static_cast<size_t>(model.body_count());
  parent_from_body_.resize(n);
  omega_.resize(n);
  omega_dot_.resize(n);
  accel_.resize(n);
  force_.resize(n);
  moment_.resize(n);
}

void rnea(const Model& model, const State& state, std::span<const double> qddot, RneaWorkspace& w,
          std::span<double> tau) {
  const int n = model.body_count();
  const std::span<const double> qd(state.velocity);

  // Forward pass: velocities and accelerations, each in its own body frame.
  const Mat3 world_from_root = glm::mat3_cast(state.rotation[0]);
  const Mat3 root_from_world = glm::transpose(world_from_root);
  w.parent_from_body_[0] = world_from_root;
  w.omega_[0] = root_from_world * block3(qd, 0);
  w.omega_dot_[0] = root_from_world * block3(qddot, 0);
  // Gravity as an upward acceleration of the base: every body then feels -g.
  w.accel_[0] = root_from_world * (block3(qddot, 3) - model.gravity_world());

  for (int i = 0; i < n; ++i) {
    const auto u = static_cast<size_t>(i);
    if (i > 0) {
      const auto p = static_cast<size_t>(model.parent(i));
      const Mat3 R = glm::mat3_cast(state.rotation[u]);
      const Mat3 Rt = glm::transpose(R);
      w.parent_from_body_[u] = R;
      const Vec3 r = model.body(i).origin_in_parent_m;
      const int o = Model::dof_offset(i);
      const Vec3 qd_i = block3(qd, o);
      const Vec3 omega_parent = Rt * w.omega_[p];
      w.omega_[u] = omega_parent + qd_i;
      w.omega_dot_[u] = Rt * w.omega_dot_[p] + block3(qddot, o) + glm::cross(omega_parent, qd_i);
      w.accel_[u] = Rt * (w.accel_[p] + glm::cross(w.omega_dot_[p], r) +
                          glm::cross(w.omega_[p], glm::cross(w.omega_[p], r)));
    }
    const Body& b = model.body(i);
    const Vec3& om = w.omega_[u];
    const Vec3& omd = w.omega_dot_[u];
    const Vec3 a_com = w.accel_[u] + glm::cross(omd, b.com_m) + glm::cross(om, glm::cross(om, b.com_m));
    const Vec3 f = b.mass_kg * a_com;
    const Vec3 I = b.inertia_com_kgm2;  // diagonal in body axes
    const Vec3 Iw = I * om;
    w.force_[u] = f;
    w.moment_[u] = I * omd + glm::cross(om, Iw) + glm::cross(b.com_m, f);
  }

  // Backward pass: accumulate each subtree's force and moment into its parent.
  for (int i = n - 1; i > 0; --i) {
    const auto u = static_cast<size_t>(i);
    const auto p = static_cast<size_t>(model.parent(i));
    const Mat3& R = w.parent_from_body_[u];
    const Vec3 f_parent = R * w.force_[u];
    w.force_[p] += f_parent;
    w.moment_[p] += R * w.moment_[u] + glm::cross(model.body(i).origin_in_parent_m, f_parent);
    set_block3(tau, Model::dof_offset(i), w.moment_[u]);
  }
  set_block3(tau, 0, world_from_root * w.moment_[0]);
  set_block3(tau, 3, world_from_root * w.force_[0]);
}

}  // namespace pdtrack
