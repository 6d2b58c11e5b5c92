// Per-character costs on the Bullet side: moving a State in and out of the
// btMultiBody, and one 100 Hz step of a world holding just this character.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_support.hpp"
#include "pdtrack/bullet_character.hpp"
#include "pdtrack/physics_world.hpp"

namespace pdtrack::bench {
namespace {

void BM_BulletSetState(benchmark::State& st) {
  const Model model = default_human();
  const auto inputs = realistic_inputs(model, pool_size);
  BulletCharacter character(model);
  size_t k = 0;
  for (auto _ : st) {
    character.set_state(inputs[k++ & (pool_size - 1)].state);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_BulletSetState);

void BM_BulletReadState(benchmark::State& st) {
  const Model model = default_human();
  BulletCharacter character(model);
  character.set_state(realistic_inputs(model, 1).front().state);
  State s = State::zero(model);
  for (auto _ : st) {
    character.read_state(s);
    benchmark::DoNotOptimize(s.velocity.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_BulletReadState);

void BM_BulletReadPoses(benchmark::State& st) {
  const Model model = default_human();
  BulletCharacter character(model);
  character.set_state(realistic_inputs(model, 1).front().state);
  std::vector<BodyPose> poses(static_cast<size_t>(model.body_count()));
  for (auto _ : st) {
    character.read_poses(poses);
    benchmark::DoNotOptimize(poses.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_BulletReadPoses);

// PhysicsWorld::step with one character whose pre-tick callback starts its
// forces from gravity (what every real tick does first). No controller: the
// character falls and spins freely, so every `reset_every` steps it is put
// back on a fresh pool state, outside the timed region.
void BM_BulletStep(benchmark::State& st) {
  const Model model = default_human();
  const auto inputs = realistic_inputs(model, pool_size);
  PhysicsWorld world(0.01, model.gravity_world());
  BulletCharacter character(model);
  character.add_to(world.bullet());
  const int handle = world.pre_tick().add([&](double) { character.begin_tick(); });
  constexpr long reset_every = 100;  // one simulated second
  size_t k = 0;
  long steps = 0;
  for (auto _ : st) {
    if (steps++ % reset_every == 0) {
      st.PauseTiming();
      character.set_state(inputs[k++ & (pool_size - 1)].state);
      st.ResumeTiming();
    }
    world.step();
  }
  world.pre_tick().remove(handle);
  character.remove_from(world.bullet());
}
BENCHMARK(BM_BulletStep);

}  // namespace
}  // namespace pdtrack::bench
