#pragma once
// Inverse dynamics by the Recursive Newton-Euler Algorithm in vector form
// (Luh, Walker & Paul 1980; the paper's sec. 4.1): tau = ID(q, qdot, qddot),
// i.e. tau = H(q) qddot + C(q, qdot) + G(q) of eq. (11), with a floating base.
//
// Quantities are propagated in body frames; gravity enters as an upward
// acceleration of the root (the classical trick), so G(q) costs nothing extra.
// The root's generalised force is [moment about the root origin; force], both
// in world coordinates, the dual of the root velocity [omega_world; v_origin_world].
#include <span>
#include <vector>

#include "pdtrack/state.hpp"

namespace pdtrack {

// Scratch space reused between calls, so that rnea() never allocates.
class RneaWorkspace {
 public:
  explicit RneaWorkspace(const Model& model);

 private:
  friend void rnea(const Model&, const State&, std::span<const double>, RneaWorkspace&, std::span<double>);
  std::vector<Mat3> parent_from_body_;
  std::vector<Vec3> omega_, omega_dot_, accel_;  // body frame: angular velocity, its rate, origin acceleration
  std::vector<Vec3> force_, moment_;             // body frame, moment about the body origin
};

// qddot and tau have Model::dof() entries (layout in state.hpp). Gravity is the model's.
void rnea(const Model& model, const State& state, std::span<const double> qddot, RneaWorkspace& workspace,
          std::span<double> tau);

}  // namespace pdtrack
