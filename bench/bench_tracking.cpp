// Per-character costs of one controller tick on the project's own motion
// (data/motions/default_punch_kick.json): the measurement, each error
// method, the whole controller (error + ID), and a full tick of a Tracker
// (state read, measurement, controller, forces applied, Bullet step).
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "bench_support.hpp"
#include "control/controller.hpp"
#include "control/measurement.hpp"
#include "pdtrack/tracker.hpp"
#include "math/rotation.hpp"

namespace pdtrack::bench {
namespace {

constexpr ErrorMethod methods[] = {ErrorMethod::local, ErrorMethod::world, ErrorMethod::linear_compensation};

// A motion, its trajectory, and a pool of measurements as a tracking
// character produces them: each frame's desired configuration off by up to
// 0.05 rad per joint and 2 cm at the root, velocities by backward
// differences from the previous (equally perturbed) frame.
struct TrackingInputs {
  RetargetedMotion motion = load_clip(default_motion_file());
  Model model = build_human_model(motion.subject, motion.skeleton, 1.0);
  Trajectory trajectory{model, motion.frames, motion.rate_hz};
  std::vector<int> frames;
  std::vector<Measurement> measured;

  TrackingInputs() {
    std::mt19937_64 rng(4242);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto perturbed = [&](const State& s) {
      State p = s;
      p.root_position_world_m += 0.02 * Vec3(u(rng), u(rng), u(rng));
      for (Quat& q : p.rotation) q = glm::normalize(q * quat_from_rotation_vector(0.03 * Vec3(u(rng), u(rng), u(rng))));
      return p;
    };
    const double h = trajectory.step_s();
    for (int k = 0; k < pool_size; ++k) {
      const int n = 1 + (k * 7) % (trajectory.frame_count() - 2);
      Measurement previous(model), current(model);
      measure(model, perturbed(trajectory.state(n - 1)), VelocitySource::simulator, nullptr, h, previous);
      measure(model, perturbed(trajectory.state(n)), VelocitySource::backward_difference, &previous, h, current);
      frames.push_back(n);
      measured.push_back(std::move(current));
    }
  }
};

const TrackingInputs& tracking_inputs() {
  static const TrackingInputs inputs;  // loading and differentiating the motion once per process
  return inputs;
}

void BM_Measure(benchmark::State& st) {
  const TrackingInputs& in = tracking_inputs();
  Measurement previous = in.measured[0], current = in.measured[1];
  size_t k = 0;
  for (auto _ : st) {
    const State& s = in.measured[k++ & (pool_size - 1)].state;
    measure(in.model, s, VelocitySource::backward_difference, &previous, in.trajectory.step_s(), current);
    benchmark::DoNotOptimize(current.velocities.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Measure);

void BM_StateError(benchmark::State& st) {
  const TrackingInputs& in = tracking_inputs();
  ErrorSettings settings;
  settings.method = methods[st.range(0)];
  st.SetLabel(std::string(to_string(settings.method)));
  const auto dof = static_cast<size_t>(in.model.dof());
  std::vector<double> e(dof), edot(dof);
  std::vector<CompensationTarget> compensation(static_cast<size_t>(in.model.body_count()));
  size_t k = 0;
  for (auto _ : st) {
    const size_t j = k++ & (pool_size - 1);
    state_error(in.model, in.trajectory, in.trajectory.sample(in.frames[j]), in.measured[j], settings, e, edot,
                compensation);
    benchmark::DoNotOptimize(e.data());
    benchmark::DoNotOptimize(edot.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_StateError)->DenseRange(0, 2)->ArgName("method");

// tracking_torques: the error method plus the RNEA of eq. (11).
void BM_ControllerTick(benchmark::State& st) {
  const TrackingInputs& in = tracking_inputs();
  ErrorSettings settings;
  settings.method = methods[st.range(0)];
  st.SetLabel(std::string(to_string(settings.method)));
  const Gains gains;
  ControllerWorkspace ws(in.model);
  std::vector<double> tau(static_cast<size_t>(in.model.dof()));
  std::vector<CompensationTarget> compensation(static_cast<size_t>(in.model.body_count()));
  size_t k = 0;
  for (auto _ : st) {
    const size_t j = k++ & (pool_size - 1);
    tracking_torques(in.model, in.trajectory, in.trajectory.sample(in.frames[j]), in.measured[j], settings, gains,
                     ws, tau, compensation);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ControllerTick)->DenseRange(0, 2)->ArgName("method");

// One PhysicsWorld::step with one Tracker: what a game pays per character
// and tick, Bullet included. The motion loops, so the tracker never stops.
void BM_FullTick(benchmark::State& st) {
  const TrackingInputs& in = tracking_inputs();
  TrackerOptions options;
  options.settings.error.method = methods[st.range(0)];
  options.settings.loop = true;
  st.SetLabel(std::string(to_string(options.settings.error.method)));
  PhysicsWorld world(1.0 / in.motion.rate_hz);
  Tracker tracker(world, in.motion, options);
  for (auto _ : st) world.step();
  st.counters["divergences"] = tracker.status().divergence_events;
}
BENCHMARK(BM_FullTick)->DenseRange(0, 2)->ArgName("method");

}  // namespace
}  // namespace pdtrack::bench
