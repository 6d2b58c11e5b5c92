#include "error_monitor.hpp"

#include <numbers>

#include "math/rotation.hpp"

namespace sandbox {

void History::push(float v) {
  values_[next_] = v;
  next_ = (next_ + 1) % values_.size();
}

void History::read(std::vector<float>& out) const {
  out.resize(values_.size());
  for (size_t k = 0; k < values_.size(); ++k) out[k] = values_[(next_ + k) % values_.size()];
}

ErrorMonitor::ErrorMonitor(size_t history_ticks) : history_ticks_(history_ticks) { reset(); }

void ErrorMonitor::reset() {
  for (auto& s : stats_) s = {};
  histories_.assign(series_count, History(history_ticks_));
  ticks_ = 0;
}

void ErrorMonitor::add_tick(const pdtrack::Model& model, std::span<const pdtrack::BodyPose> actual,
                            std::span<const pdtrack::BodyPose> desired) {
  constexpr double cm_per_m = 100.0, deg_per_rad = 180.0 / std::numbers::pi;
  RunningStat tick[series_count];
  for (int i = 0; i < model.body_count(); ++i) {
    const auto& a = actual[size_t(i)];
    const auto& d = desired[size_t(i)];
    const double linear_cm = cm_per_m * glm::length(a.origin_world_m - d.origin_world_m);
    const double angular_deg = deg_per_rad * pdtrack::angle_between_rad(a.world_from_body, d.world_from_body);
    tick[linear_all].add(linear_cm);
    tick[angular_all].add(angular_deg);
    if (model.is_leaf(i)) {
      tick[linear_leaf].add(linear_cm);
      tick[angular_leaf].add(angular_deg);
    }
  }
  for (int s = 0; s < series_count; ++s) {
    // The running statistics count every (body, tick) sample, as the paper's n_all and n_leaf.
    stats_[s].n += tick[s].n;
    stats_[s].sum += tick[s].sum;
    if (tick[s].max > stats_[s].max) stats_[s].max = tick[s].max;
    histories_[size_t(s)].push(float(tick[s].mean()));
    latest_[s] = tick[s].mean();
  }
  ++ticks_;
}

}  // namespace sandbox
