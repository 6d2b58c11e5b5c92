#include "motion/lowpass.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace pdtrack {
namespace {

struct Biquad {
  double b0, b1, b2, a1, a2;
};

// Bilinear transform with prewarping of the analogue 2nd-order Butterworth.
Biquad butterworth(double fs, double fc) {
  const double K = std::tan(std::numbers::pi * fc / fs);
  const double n = 1.0 / (1.0 + std::numbers::sqrt2 * K + K * K);
  Biquad q;
  q.b0 = K * K * n;
  q.b1 = 2 * q.b0;
  q.b2 = q.b0;
  q.a1 = 2 * (K * K - 1) * n;
  q.a2 = (1 - std::numbers::sqrt2 * K + K * K) * n;
  return q;
}

// One pass (transposed direct form II), its state started at rest on the first sample.
void pass(const Biquad& q, std::vector<double>& x) {
  if (x.empty()) return;
  const double c = x.front();
  double z1 = (q.b1 - q.a1 + q.b2 - q.a2) * c, z2 = (q.b2 - q.a2) * c;
  for (double& v : x) {
    const double in = v;
    const double y = q.b0 * in + z1;
    z1 = q.b1 * in - q.a1 * y + z2;
    z2 = q.b2 * in - q.a2 * y;
    v = y;
  }
}

}  // namespace

void lowpass_filtfilt(std::span<double> x, double fs, double fc) {
  if (!(fc > 0 && fc < 0.45 * fs))
    throw std::invalid_argument("low-pass: the cutoff " + std::to_string(fc) + " Hz must lie between 0 and 0.45 times the sample rate (" +
                                std::to_string(fs) + " Hz)");
  const size_t n = x.size();
  if (n < 2) return;
  const auto pad = std::min(n - 1, static_cast<size_t>(std::ceil(3.0 * fs / fc)));
  std::vector<double> y;
  y.reserve(n + 2 * pad);
  // Odd reflection about the end values: the padded signal continues the local slope.
  for (size_t k = pad; k >= 1; --k) y.push_back(2 * x[0] - x[k]);
  y.insert(y.end(), x.begin(), x.end());
  for (size_t k = 1; k <= pad; ++k) y.push_back(2 * x[n - 1] - x[n - 1 - k]);
  const Biquad q = butterworth(fs, fc);
  pass(q, y);
  std::reverse(y.begin(), y.end());
  pass(q, y);
  std::reverse(y.begin(), y.end());
  std::copy(y.begin() + static_cast<std::ptrdiff_t>(pad), y.begin() + static_cast<std::ptrdiff_t>(pad + n), x.begin());
}

std::vector<State> lowpass_states(std::span<const State> states, double fs, double fc) {
  std::vector<State> out(states.begin(), states.end());
  if (out.size() < 2) return out;
  const size_t n = out.size();
  std::vector<double> series(n);
  for (int axis = 0; axis < 3; ++axis) {
    for (size_t k = 0; k < n; ++k) series[k] = out[k].root_position_world_m[axis];
    lowpass_filtfilt(series, fs, fc);
    for (size_t k = 0; k < n; ++k) out[k].root_position_world_m[axis] = series[k];
  }
  const size_t bodies = out.front().rotation.size();
  for (size_t i = 0; i < bodies; ++i) {
    for (size_t k = 1; k < n; ++k)
      if (glm::dot(out[k].rotation[i], out[k - 1].rotation[i]) < 0) out[k].rotation[i] = -out[k].rotation[i];
    for (int c = 0; c < 4; ++c) {
      for (size_t k = 0; k < n; ++k) series[k] = out[k].rotation[i][c];
      lowpass_filtfilt(series, fs, fc);
      for (size_t k = 0; k < n; ++k) out[k].rotation[i][c] = series[k];
    }
    for (size_t k = 0; k < n; ++k) out[k].rotation[i] = glm::normalize(out[k].rotation[i]);
  }
  return out;
}

}  // namespace pdtrack
