#include "pdtrack/state.hpp"

#include "math/rotation.hpp"
#include "model/state_difference.hpp"

namespace pdtrack {

State State::zero(const Model& model) {
  State s;
  s.rotation.assign(static_cast<size_t>(model.body_count()), identity_quat());
  s.velocity.assign(static_cast<size_t>(model.dof()), 0.0);
  return s;
}

void configuration_difference(const Model& model, const State& a, const State& b, double h, std::span<double> v) {
  // Root: the world-frame rotation R_b R_a^-1 and the origin displacement.
  set_block3(v, 0, rotation_vector(b.rotation[0] * glm::conjugate(a.rotation[0])) / h);
  set_block3(v, 3, (b.root_position_world_m - a.root_position_world_m) / h);
  // Joints: q_b = q_a exp(h omega_child), omega in the child frame.
  for (int i = 1; i < model.body_count(); ++i) {
    const auto u = static_cast<size_t>(i);
    set_block3(v, Model::dof_offset(i), rotation_vector(glm::conjugate(a.rotation[u]) * b.rotation[u]) / h);
  }
}

}  // namespace pdtrack
