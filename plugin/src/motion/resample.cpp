#include "motion/resample.hpp"
#include "math/rotation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pdtrack {

std::vector<double> resample_times(double t0, double t1, double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("resample: the rate must be positive");
  if (!(t1 >= t0)) throw std::invalid_argument("resample: the end is before the start");
  const double n = std::floor((t1 - t0) * rate_hz + 1e-9 * rate_hz);
  if (n > 1e8) throw std::invalid_argument("resample: more than 1e8 frames");
  std::vector<double> t(static_cast<size_t>(n) + 1);
  for (size_t k = 0; k < t.size(); ++k) t[k] = t0 + static_cast<double>(k) / rate_hz;
  return t;
}

std::vector<State> resample_states(std::span<const double> times, std::span<const State> states,
                                   std::span<const double> out_times) {
  if (times.size() != states.size() || times.empty()) throw std::invalid_argument("resample: one time per state needed");
  std::vector<State> out;
  out.reserve(out_times.size());
  size_t k = 0;  // times[k] <= t < times[k + 1], advanced monotonically
  for (double t : out_times) {
    if (t < times.front() - 1e-9 || t > times.back() + 1e-9)
      throw std::invalid_argument("resample: a time lies outside the clip");
    while (k + 2 < times.size() && times[k + 1] <= t) ++k;
    const State& a = states[k];
    if (times.size() == 1) {
      out.push_back(a);
      continue;
    }
    const State& b = states[k + 1];
    const double s = std::clamp((t - times[k]) / (times[k + 1] - times[k]), 0.0, 1.0);
    State r;
    r.root_position_world_m = a.root_position_world_m + s * (b.root_position_world_m - a.root_position_world_m);
    r.rotation.resize(a.rotation.size());
    for (size_t i = 0; i < a.rotation.size(); ++i) r.rotation[i] = slerp_short(a.rotation[i], b.rotation[i], s);
    r.velocity.assign(a.velocity.size(), 0.0);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace pdtrack
