#include "control/controller.hpp"

#include <cmath>

namespace pdtrack {

ControllerWorkspace::ControllerWorkspace(const Model& model)
    : e_(static_cast<size_t>(model.dof())),
      edot_(e_.size()),
      qdd_(e_.size()),
      rnea_(model) {}

void tracking_torques(const Model& model, const Trajectory& trajectory, const TrajectorySample& desired,
                      const Measurement& measured, const ErrorSettings& settings, const Gains& gains,
                      ControllerWorkspace& w, std::span<double> tau, std::span<CompensationTarget> compensation) {
  state_error(model, trajectory, desired, measured, settings, w.e_, w.edot_, compensation);
  for (int i = 0; i < model.body_count(); ++i) {
    const double kp = gains.kp_of(i), kv = gains.kv_of(i);
    const int begin = Model::dof_offset(i), end = begin + (i == 0 ? 6 : 3);
    for (int k = begin; k < end; ++k) {
      const auto u = static_cast<size_t>(k);
      w.qdd_[u] = desired.acceleration[u] + kp * w.e_[u] + kv * w.edot_[u];  // eq. (11)
    }
  }
  rnea(model, measured.state, w.qdd_, w.rnea_, tau);
}

}  // namespace pdtrack
