#include "synthetic_motion.hpp"
#include "math/rotation.hpp"

#include <cmath>
#include <numbers>
#include <random>

namespace pdtrack::test {

RetargetedMotion synthetic_motion(double duration_s, double amplitude, unsigned seed, double rate_hz) {
  RetargetedMotion m;
  m.info.format = "synthetic";
  m.subject = default_subject();
  m.skeleton = default_skeleton(m.subject);
  m.rate_hz = rate_hz;
  const Model model = build_human_model(m.subject, m.skeleton, 1.0);
  const State rest = rest_state(model, m.skeleton);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), freq(0.3, 1.2), phase(0, 2 * std::numbers::pi);
  const int n = model.body_count();
  std::vector<Vec3> axis(static_cast<size_t>(n));
  std::vector<double> f(static_cast<size_t>(n)), ph(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    axis[static_cast<size_t>(i)] = glm::normalize(Vec3(u(rng), u(rng), u(rng)) + Vec3(1e-3));
    f[static_cast<size_t>(i)] = freq(rng);
    ph[static_cast<size_t>(i)] = phase(rng);
  }
  const int frames = static_cast<int>(std::lround(duration_s * rate_hz)) + 1;
  for (int k = 0; k < frames; ++k) {
    const double t = k / rate_hz;
    State s = rest;
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<size_t>(i);
      const double angle = amplitude * std::sin(2 * std::numbers::pi * f[ui] * t + ph[ui]);
      const Quat swing = quat_from_rotation_vector(axis[ui] * angle);
      // Root: turn in the world; joints: about the rest relative rotation.
      s.rotation[ui] = i == 0 ? swing * rest.rotation[0] : rest.rotation[ui] * swing;
    }
    s.root_position_world_m += 0.2 * Vec3(std::sin(1.1 * t), std::sin(0.7 * t + 1), 0.5 * std::sin(1.9 * t));
    m.frames.push_back(s);
  }
  m.info.source_frames = frames;
  m.info.source_rate_hz = rate_hz;
  m.info.duration_s = (frames - 1) / rate_hz;
  return m;
}

RetargetedMotion still_motion(double duration_s, double rate_hz) {
  RetargetedMotion m = synthetic_motion(duration_s, 0.0, 1, rate_hz);
  for (auto& s : m.frames) s = m.frames.front();
  return m;
}

}  // namespace pdtrack::test
