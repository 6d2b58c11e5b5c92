#include "dynamics/torque_limit.hpp"

#include <algorithm>

#include "math/cholesky.hpp"

namespace pdtrack {
namespace {

// Block b: 0 the root's moment, 1 its force, b >= 2 the torque of joint b - 1.
int block_offset(int b) { return b <= 1 ? 3 * b : Model::dof_offset(b - 1); }
int block_body(int b) { return b <= 1 ? 0 : b - 1; }

// Scales a 3-vector block of `tau` down to `limit` in magnitude.
void clip_block(std::span<double> tau, int offset, double limit) {
  const Vec3 t = block3(tau, offset);
  const double n = glm::length(t);
  if (n > limit) set_block3(tau, offset, t * (limit / n));
}

bool over(std::span<const double> tau, int b, double limit) {
  return limit > 0 && glm::length(block3(tau, block_offset(b))) > limit;
}

}  // namespace

double TorqueLimits::of(int body) const {
  const auto u = static_cast<size_t>(body);
  return u < per_body.size() && per_body[u] >= 0 ? per_body[u] : limit;
}

bool TorqueLimits::any() const {
  return limit > 0 || std::any_of(per_body.begin(), per_body.end(), [](double l) { return l > 0; });
}

TorqueLimitWorkspace::TorqueLimitWorkspace(const Model& m)
    : mass_(m),
      rnea_(m),
      H_(static_cast<size_t>(m.dof() * m.dof())),
      qdd_(static_cast<size_t>(m.dof())),
      tau_(qdd_.size()),
      target_(qdd_.size()),
      L_(H_.size()),
      rhs_(qdd_.size()),
      in_s_(static_cast<size_t>(m.body_count() + 1)) {
  saturated_.reserve(qdd_.size());
}

bool limit_torques(const Model& model, const State& state, std::span<const double> commanded_qdd,
                   const TorqueLimits& limits, TorqueLimitWorkspace& w, std::span<double> tau) {
  const int blocks = model.body_count() + 1;
  auto limit = [&](int b) { return limits.of(block_body(b)); };
  bool any = false;
  for (int b = 0; b < blocks && !any; ++b) any = over(tau, b, limit(b));
  if (!any) return false;

  const auto dof = static_cast<size_t>(model.dof());
  mass_matrix(model, state, w.mass_, w.H_);
  std::copy(commanded_qdd.begin(), commanded_qdd.end(), w.qdd_.begin());
  std::copy(tau.begin(), tau.end(), w.tau_.begin());
  w.saturated_.clear();
  std::fill(w.in_s_.begin(), w.in_s_.end(), 0);
  for (int round = 0; round <= blocks; ++round) {
    bool grew = false;
    for (int b = 0; b < blocks; ++b) {
      if (w.in_s_[static_cast<size_t>(b)] || !over(w.tau_, b, limit(b))) continue;
      w.in_s_[static_cast<size_t>(b)] = 1;
      grew = true;
      const int o = block_offset(b);
      const Vec3 t = block3(w.tau_, o);
      set_block3(w.target_, o, t * (limit(b) / glm::length(t)));
      for (int k = 0; k < 3; ++k) w.saturated_.push_back(o + k);
    }
    if (!grew) break;
    const size_t m = w.saturated_.size();
    for (size_t r = 0; r < m; ++r) {
      const auto sr = static_cast<size_t>(w.saturated_[r]);
      w.rhs_[r] = w.target_[sr] - w.tau_[sr];
      for (size_t c = 0; c < m; ++c) w.L_[r * m + c] = w.H_[sr * dof + static_cast<size_t>(w.saturated_[c])];
    }
    if (!cholesky_solve(w.L_, w.rhs_, m)) break;  // H is SPD; never expected
    for (size_t r = 0; r < m; ++r) w.qdd_[static_cast<size_t>(w.saturated_[r])] += w.rhs_[r];
    rnea(model, state, w.qdd_, w.rnea_, w.tau_);
  }
  std::copy(w.tau_.begin(), w.tau_.end(), tau.begin());
  for (int b = 0; b < blocks; ++b)
    if (limit(b) > 0) clip_block(tau, block_offset(b), limit(b));
  return true;
}

}  // namespace pdtrack
