#include "control/trajectory.hpp"
#include "math/rotation.hpp"
#include "model/state_difference.hpp"

#include <algorithm>
#include <stdexcept>

namespace pdtrack {

Trajectory::Trajectory(const Model& model, std::vector<State> configurations, double rate_hz, Differences d)
    : body_count_(model.body_count()),
      dof_(model.dof()),
      rate_hz_(rate_hz),
      differences_(d),
      states_(std::move(configurations)) {
  const int n = frame_count();
  if (n < 3) throw std::invalid_argument("trajectory: needs at least 3 frames, got " + std::to_string(n));
  if (!(rate_hz > 0)) throw std::invalid_argument("trajectory: rate must be positive");
  const double h = step_s();
  for (const Body& body : model.bodies()) length_m_.push_back(body.length_m);
  const auto dof = static_cast<size_t>(dof_);
  for (auto& s : states_) {
    if (s.rotation.size() != static_cast<size_t>(body_count_))
      throw std::invalid_argument("trajectory: a frame has the wrong number of bodies");
    for (auto& q : s.rotation) q = glm::normalize(q);
  }

  // Velocity between consecutive frames: forward[k] carries frame k to k + 1.
  std::vector<double> forward(dof * static_cast<size_t>(n - 1));
  for (int k = 0; k + 1 < n; ++k)
    configuration_difference(model, states_[static_cast<size_t>(k)], states_[static_cast<size_t>(k) + 1], h,
                             std::span<double>(forward).subspan(static_cast<size_t>(k) * dof, dof));
  auto fwd = [&](int k) {  // clamped to the available differences
    k = std::clamp(k, 0, n - 2);
    return std::span<const double>(forward).subspan(static_cast<size_t>(k) * dof, dof);
  };
  // Paper: v_n = forward[n]; aligned: v_n = forward[n - 1] (the backward difference).
  const int lag = d == Differences::paper ? 0 : -1;
  acceleration_.assign(dof * static_cast<size_t>(n), 0.0);
  for (int k = 0; k < n; ++k) {
    State& s = states_[static_cast<size_t>(k)];
    s.velocity.assign(dof, 0.0);
    const auto v = fwd(k + lag), v_next = fwd(k + lag + 1);
    for (size_t j = 0; j < dof; ++j) {
      s.velocity[j] = v[j];
      acceleration_[static_cast<size_t>(k) * dof + j] = (v_next[j] - v[j]) / h;
    }
  }
  // Held at the ends, where the next difference does not exist.
  for (int k = 0; k < n; ++k) {
    if (k + lag + 1 <= n - 2 && k + lag >= 0) continue;
    for (size_t j = 0; j < dof; ++j) acceleration_[static_cast<size_t>(k) * dof + j] = 0.0;
  }

  poses_.resize(static_cast<size_t>(n * body_count_));
  velocities_.resize(poses_.size());
  const auto b = static_cast<size_t>(body_count_);
  for (int k = 0; k < n; ++k)
    forward_kinematics(model, states_[static_cast<size_t>(k)],
                       std::span<BodyPose>(poses_.data() + static_cast<size_t>(k) * b, b));
  // World form: the same differences of the world transforms themselves
  // (eq. 4 compares 0theta_i; its rate is the difference of 0theta_i).
  for (int k = 0; k < n; ++k) {
    const int a = std::clamp(k + lag, 0, n - 2);
    for (size_t i = 0; i < b; ++i) {
      const BodyPose& p0 = poses_[static_cast<size_t>(a) * b + i];
      const BodyPose& p1 = poses_[static_cast<size_t>(a + 1) * b + i];
      BodyVelocity& v = velocities_[static_cast<size_t>(k) * b + i];
      v.omega_world = rotation_vector(p1.world_from_body * glm::conjugate(p0.world_from_body)) / h;
      v.origin_velocity_world = (p1.origin_world_m - p0.origin_world_m) / h;
    }
  }
}

TrajectorySample Trajectory::sample(int n) const {
  const auto k = static_cast<size_t>(n);
  const auto b = static_cast<size_t>(body_count_);
  return TrajectorySample{&states_[k], std::span<const double>(acceleration_).subspan(k * static_cast<size_t>(dof_), static_cast<size_t>(dof_)),
                          std::span<const BodyPose>(poses_).subspan(k * b, b),
                          std::span<const BodyVelocity>(velocities_).subspan(k * b, b)};
}

}  // namespace pdtrack
