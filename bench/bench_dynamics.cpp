// Per-character costs of our own dynamics and kinematics on the 57-DOF human:
// one call per iteration, cycling through a pool of realistic states so that
// no single input is learnt by the branch predictor.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_support.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/mass_matrix.hpp"
#include "dynamics/rnea.hpp"

namespace pdtrack::bench {
namespace {

void BM_Rnea(benchmark::State& st) {
  const Model model = default_human();
  const auto inputs = realistic_inputs(model, pool_size);
  RneaWorkspace ws(model);
  std::vector<double> tau(static_cast<size_t>(model.dof()));
  size_t k = 0;
  for (auto _ : st) {
    const DynamicsInput& in = inputs[k++ & (pool_size - 1)];
    rnea(model, in.state, in.qddot, ws, tau);
    benchmark::DoNotOptimize(tau.data());
    benchmark::ClobberMemory();
  }
  st.counters["dof"] = model.dof();
}
BENCHMARK(BM_Rnea);

void BM_MassMatrix(benchmark::State& st) {
  const Model model = default_human();
  const auto inputs = realistic_inputs(model, pool_size);
  MassMatrixWorkspace ws(model);
  std::vector<double> H(static_cast<size_t>(model.dof() * model.dof()));
  size_t k = 0;
  for (auto _ : st) {
    mass_matrix(model, inputs[k++ & (pool_size - 1)].state, ws, H);
    benchmark::DoNotOptimize(H.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MassMatrix);

void BM_ForwardKinematics(benchmark::State& st) {
  const Model model = default_human();
  const auto inputs = realistic_inputs(model, pool_size);
  std::vector<BodyPose> poses(static_cast<size_t>(model.body_count()));
  size_t k = 0;
  for (auto _ : st) {
    forward_kinematics(model, inputs[k++ & (pool_size - 1)].state, poses);
    benchmark::DoNotOptimize(poses.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_ForwardKinematicsAndVelocities(benchmark::State& st) {
  const Model model = default_human();
  const auto inputs = realistic_inputs(model, pool_size);
  std::vector<BodyPose> poses(static_cast<size_t>(model.body_count()));
  std::vector<BodyVelocity> velocities(poses.size());
  size_t k = 0;
  for (auto _ : st) {
    const State& s = inputs[k++ & (pool_size - 1)].state;
    forward_kinematics(model, s, poses);
    body_velocities(model, s, poses, velocities);
    benchmark::DoNotOptimize(velocities.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForwardKinematicsAndVelocities);

}  // namespace
}  // namespace pdtrack::bench
