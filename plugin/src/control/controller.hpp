#pragma once
// The inverse-dynamics PD controller of eq. (11):
//   tau = ID(q, qdot, thetaddot + kp e + kv edot)
// with our RNEA. The feed-forward thetaddot is the trajectory's joint-space
// acceleration for every method, so that the error measurement is the only
// thing that differs between methods (as in the paper).
#include <span>
#include <vector>

#include "dynamics/rnea.hpp"
#include "control/state_error.hpp"

namespace pdtrack {

class ControllerWorkspace {
 public:
  explicit ControllerWorkspace(const Model& model);
  std::span<const double> error() const { return e_; }
  std::span<const double> error_rate() const { return edot_; }
  std::span<const double> commanded_acceleration() const { return qdd_; }

 private:
  friend void tracking_torques(const Model&, const Trajectory&, const TrajectorySample&, const Measurement&,
                               const ErrorSettings&, const Gains&, ControllerWorkspace&, std::span<double>,
                               std::span<CompensationTarget>);
  std::vector<double> e_, edot_, qdd_;
  RneaWorkspace rnea_;
};

// `model` is the controller's model (the simulated one, or a deliberately
// wrong one for model-error studies). tau has Model::dof() entries.
void tracking_torques(const Model& model, const Trajectory& trajectory, const TrajectorySample& desired,
                      const Measurement& measured, const ErrorSettings& settings, const Gains& gains,
                      ControllerWorkspace& workspace, std::span<double> tau,
                      std::span<CompensationTarget> compensation = {});

}  // namespace pdtrack
