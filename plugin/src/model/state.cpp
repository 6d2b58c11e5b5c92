#include "pdtrack/state.hpp"

namespace pdtrack {

State State::zero(const Model& model) {
  State s;
  s.rotation.assign(static_cast<size_t>(model.body_count()), identity_quat());
  s.velocity.assign(static_cast<size_t>(model.dof()), 0.0);
  return s;
}

}  // namespace pdtrack
