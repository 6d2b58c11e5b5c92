#pragma once
// The difference of two configurations of a model (internal; next to
// State, state.cpp): the finite differences of a trajectory and the
// measured state's differenced velocity both use it.
#include <span>

#include "pdtrack/model.hpp"
#include "pdtrack/state.hpp"

namespace pdtrack {

// Joint-space velocity that carries configuration a to configuration b in
// time h (root: world angular velocity, origin velocity; joints: the
// relative angular velocity in the child frame, Bullet's convention), so that
// b = a (+) h v (docs/conventions.md). v has model.dof() entries.
void configuration_difference(const Model& model, const State& a, const State& b, double h, std::span<double> v);

}  // namespace pdtrack
