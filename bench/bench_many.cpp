// Many characters in one world at 100 Hz: N Trackers, each tracking its own
// clip (the CMU clips of ../shared/mocap/cmu/ in turn, else the project's
// own motion) from its own offset in time, stepped together. One iteration
// is one world tick for all N. No contacts: the characters have no
// colliders, so this is controllers plus articulated dynamics.
#include <benchmark/benchmark.h>

#include <ctime>
#include <memory>
#include <vector>

#include "bench_support.hpp"
#include "pdtrack/tracker.hpp"

namespace pdtrack::bench {
namespace {

struct Clips {
  std::vector<RetargetedMotion> motions;
  bool cmu = false;
  Clips() {
    // 4 s of each: every tracker keeps its own trajectory (~1.4 MB at 4 s),
    // 1.4 GB for 1000 characters.
    for (const auto& file : cmu_clips()) motions.push_back(load_clip(file, 4.0));
    cmu = !motions.empty();
    if (!cmu) motions.push_back(load_clip(default_motion_file(), 4.0));
  }
};

const Clips& clips() {
  static const Clips c;
  return c;
}

void BM_ManyCharacters(benchmark::State& st) {
  const auto n = static_cast<int>(st.range(0));
  const Clips& c = clips();
  PhysicsWorld world(0.01);
  TrackerOptions options;
  options.error.method = ErrorMethod::linear_compensation;  // the dearest of the three
  options.loop = true;
  std::vector<std::unique_ptr<Tracker>> trackers;
  trackers.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const RetargetedMotion& motion = c.motions[static_cast<size_t>(k) % c.motions.size()];
    trackers.push_back(std::make_unique<Tracker>(world, motion, options));
    // Offsets in time: 0.37 s apart, so the characters are in different phases.
    trackers.back()->restart((k * 37) % static_cast<int>(motion.frames.size()));
  }
  // Own clocks, for counters in plain units: wall time, and this thread's
  // CPU time (the per-core figure; the machine is shared).
  auto cpu_now = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  const double cpu0 = cpu_now();
  for (auto _ : st) world.step();
  const double cpu_per_tick_s = (cpu_now() - cpu0) / static_cast<double>(st.iterations());

  long divergences = 0;
  for (const auto& t : trackers) divergences += t->status().divergence_events;
  st.SetLabel(c.cmu ? "CMU clips" : "default motion");
  // From CPU time per world tick: seconds per simulated second, CPU per
  // character and tick, and characters that one core runs in real time.
  st.counters["cpu_s_per_sim_s"] = cpu_per_tick_s / world.tick_s();
  st.counters["us_per_char"] = 1e6 * cpu_per_tick_s / n;
  st.counters["realtime_chars"] = n * world.tick_s() / cpu_per_tick_s;
  st.counters["divergences"] = static_cast<double>(divergences);
}
BENCHMARK(BM_ManyCharacters)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace pdtrack::bench
