#pragma once
// The torque limit as actuator saturation that the rest of the body knows
// about (hybrid dynamics, Featherstone 2008 sec. 9.2; docs/reliability.md).
//
// The generalised force is cut into blocks of 3 coordinates, each with its
// own limit: the root's moment (coordinates 0-2) and force (3-5), both
// limited by body 0's limit, then joint i's torque for body i. A saturated
// block gets its limit (its computed torque scaled down, direction kept) and
// the acceleration that torque produces; every other joint still gets the
// torque for its commanded acceleration, given that motion of the saturated
// ones. Plain clipping instead leaves the ancestors' torques computed for
// accelerations the clipped subtree no longer has: the root then spins the
// character up within a fraction of a second.
#include <span>
#include <vector>

#include "dynamics/mass_matrix.hpp"
#include "dynamics/rnea.hpp"
#include "pdtrack/state.hpp"

namespace pdtrack {

// Per-body limits (N m; the root's force in N): `limit` for every body,
// unless `per_body[i]` is given and >= 0; 0 means no limit.
struct TorqueLimits {
  double limit = 0.0;
  std::span<const double> per_body;
  double of(int body) const;
  bool any() const;  // some body has a limit
};

// Scratch for limit_torques, sized once for the model (no allocation per call).
class TorqueLimitWorkspace {
 public:
  explicit TorqueLimitWorkspace(const Model& model);

 private:
  friend bool limit_torques(const Model&, const State&, std::span<const double>, const TorqueLimits&,
                            TorqueLimitWorkspace&, std::span<double>);
  MassMatrixWorkspace mass_;
  RneaWorkspace rnea_;
  std::vector<double> H_, qdd_, tau_, target_, L_, rhs_;
  std::vector<int> saturated_;  // coordinates in the saturated set S
  std::vector<char> in_s_;      // per block
};

// `tau` = ID(state, commanded_qdd) on entry. When some block exceeds its
// limit, replaces tau by the hybrid-dynamics torques and returns true: with
// S the saturated coordinates, tau = H qdd + C is affine in qdd, so
//   H_SS dqdd_S = tau_target_S - tau(qdd)_S,   qdd_S += dqdd_S,   tau = ID(qdd)
// is exact in one step; joints pushed over their limit by it join S and the
// step repeats (at most once per block). Round-off (or a failed solve)
// never leaves a block above its limit: each is clipped at the end.
bool limit_torques(const Model& model, const State& state, std::span<const double> commanded_qdd,
                   const TorqueLimits& limits, TorqueLimitWorkspace& workspace, std::span<double> tau);

}  // namespace pdtrack
