#pragma once
// The joint-space mass matrix H(q) of eq. (11) by the Composite Rigid Body
// Algorithm (Featherstone 2008, sec. 6.2), in the generalised coordinates of state.hpp.
#include <span>
#include <vector>

#include "pdtrack/state.hpp"

namespace pdtrack {

class MassMatrixWorkspace {
 public:
  explicit MassMatrixWorkspace(const Model& model);

 private:
  friend void mass_matrix(const Model&, const State&, MassMatrixWorkspace&, std::span<double>);
  std::vector<Mat3> parent_from_body_;
  // Composite inertia of each subtree about the body's origin, in its frame:
  // mass, first moment h = m c, and rotational inertia about the origin.
  std::vector<double> mass_;
  std::vector<Vec3> first_moment_;
  std::vector<Mat3> inertia_origin_;
};

// H is dof x dof, row-major; symmetric positive definite.
void mass_matrix(const Model& model, const State& state, MassMatrixWorkspace& workspace, std::span<double> H);

}  // namespace pdtrack
