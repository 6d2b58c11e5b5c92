// Many characters in one world at 100 Hz: N Trackers, each tracking a clip
// (the CMU clips of ../shared/mocap/cmu/ in turn, else the project's own
// motion) from its own offset in time, stepped together. One iteration is
// one world tick for all N. No contacts: the characters have no colliders,
// so this is controllers plus articulated dynamics.
//
// BM_ManyCharacters shares each clip's TrackedMotion (models and trajectory)
// between the trackers that play it, as a crowd would;
// BM_ManyCharactersOwnMotion gives every tracker its own copy, to show what
// the sharing saves.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <memory>
#include <vector>

#include "bench_support.hpp"
#include "pdtrack/bullet_character.hpp"
#include "pdtrack/human_model.hpp"
#include "pdtrack/tracker.hpp"

namespace pdtrack::bench {
namespace {

struct Clips {
  std::vector<RetargetedMotion> motions;
  std::vector<std::shared_ptr<const TrackedMotion>> prepared;
  bool cmu = false;
  Clips() {
    // 4 s of each: a trajectory is ~1.4 MB at 4 s, 1.4 GB for 1000
    // characters that do not share.
    for (const auto& file : cmu_clips()) motions.push_back(load_clip(file, 4.0));
    cmu = !motions.empty();
    if (!cmu) motions.push_back(load_clip(default_motion_file(), 4.0));
    for (const auto& m : motions) prepared.push_back(prepare_motion(m, options()));
  }
  static TrackerOptions options() {
    TrackerOptions o;
    o.error.method = ErrorMethod::linear_compensation;  // the dearest of the three
    o.loop = true;
    return o;
  }
};

const Clips& clips() {
  static const Clips c;
  return c;
}

// This thread's CPU time: the per-core figure (the machine is shared).
double cpu_now_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The counters of a many-character run: wall seconds per simulated second,
// and from CPU time per world tick, CPU seconds per simulated second, CPU
// per character and tick, and characters that one core runs in real time.
void report(benchmark::State& st, int n, double tick_s, double cpu_per_tick_s, double wall_per_tick_s) {
  st.counters["wall_s_per_sim_s"] = wall_per_tick_s / tick_s;
  st.counters["cpu_s_per_sim_s"] = cpu_per_tick_s / tick_s;
  st.counters["us_per_char"] = 1e6 * cpu_per_tick_s / n;
  st.counters["realtime_chars"] = n * tick_s / cpu_per_tick_s;
}

void run_many(benchmark::State& st, bool share) {
  const auto n = static_cast<int>(st.range(0));
  const Clips& c = clips();
  PhysicsWorld world(0.01);
  // The trackers' share of a tick, from steady-clock stamps around them: the
  // hub runs its clear_forces callbacks, then its apply_forces ones, each in
  // the order added; so the first stamp is the first clear_forces callback
  // and the last is the last apply_forces one.
  using clock = std::chrono::steady_clock;
  clock::time_point trackers_begin;
  clock::duration in_trackers{};
  world.pre_tick().add([&](double) { trackers_begin = clock::now(); }, TickPhase::clear_forces);
  const TrackerOptions options = Clips::options();
  std::vector<std::unique_ptr<Tracker>> trackers;
  trackers.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const size_t clip = static_cast<size_t>(k) % c.motions.size();
    const RetargetedMotion& motion = c.motions[clip];
    trackers.push_back(share ? std::make_unique<Tracker>(world, c.prepared[clip], options)
                             : std::make_unique<Tracker>(world, motion, options));
    // Offsets in time: 0.37 s apart, so the characters are in different phases.
    trackers.back()->restart((k * 37) % static_cast<int>(motion.frames.size()));
  }
  world.pre_tick().add([&](double) { in_trackers += clock::now() - trackers_begin; });

  const double cpu0 = cpu_now_s();
  const clock::time_point wall0 = clock::now();
  for (auto _ : st) world.step();
  const double cpu_per_tick_s = (cpu_now_s() - cpu0) / static_cast<double>(st.iterations());
  const auto wall = clock::now() - wall0;
  const double tracker_share = std::chrono::duration<double>(in_trackers) / wall;
  const double wall_per_tick_s = std::chrono::duration<double>(wall).count() / static_cast<double>(st.iterations());

  long divergences = 0;
  for (const auto& t : trackers) divergences += t->status().divergence_events;
  st.SetLabel(c.cmu ? "CMU clips" : "default motion");
  report(st, n, world.tick_s(), cpu_per_tick_s, wall_per_tick_s);
  // Of us_per_char: the trackers (read, measure, control, apply) and the rest (Bullet's step).
  st.counters["trackers_us"] = tracker_share * 1e6 * cpu_per_tick_s / n;
  st.counters["bullet_us"] = (1.0 - tracker_share) * 1e6 * cpu_per_tick_s / n;
  st.counters["divergences"] = static_cast<double>(divergences);
}

// Bullet alone, for comparison: N of the same characters, posed and spinning
// (every joint at 2 rad/s), gravity each tick, no controller. What a step of
// N articulated bodies costs as N outgrows the caches.
void BM_ManyBulletCharacters(benchmark::State& st) {
  const auto n = static_cast<int>(st.range(0));
  PhysicsWorld world(0.01, Vec3(0.0));  // no gravity: they float in place, forever the same cost
  const RetargetedMotion& motion = clips().motions.front();
  const Model model = build_human_model(motion.subject, motion.skeleton, 1.0);
  std::vector<std::unique_ptr<BulletCharacter>> characters;
  for (int k = 0; k < n; ++k) {
    characters.push_back(std::make_unique<BulletCharacter>(model));
    State s = motion.frames[static_cast<size_t>(k * 37) % motion.frames.size()];
    s.velocity.assign(static_cast<size_t>(model.dof()), 2.0);
    characters.back()->add_to(world.bullet());
    characters.back()->set_state(s);
  }
  world.pre_tick().add([&](double) {
    for (auto& c : characters) c->begin_tick();
  });
  const double cpu0 = cpu_now_s();
  const auto wall0 = std::chrono::steady_clock::now();
  for (auto _ : st) world.step();
  const double iterations = static_cast<double>(st.iterations());
  report(st, n, world.tick_s(), (cpu_now_s() - cpu0) / iterations,
         std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() / iterations);
  for (auto& c : characters) c->remove_from(world.bullet());
}

// The same N trackers (shared motions) spread over worlds of `per_world`
// characters, stepped one after the other: characters that cannot touch
// need not share a world, and a small world's multibodies stay in the
// caches through all of Bullet's passes over them.
void BM_ManyCharactersInSmallWorlds(benchmark::State& st) {
  const auto n = static_cast<int>(st.range(0));
  const auto per_world = static_cast<int>(st.range(1));
  const Clips& c = clips();
  const TrackerOptions options = Clips::options();
  std::vector<std::unique_ptr<PhysicsWorld>> worlds;
  std::vector<std::unique_ptr<Tracker>> trackers;
  for (int k = 0; k < n; ++k) {
    if (k % per_world == 0) worlds.push_back(std::make_unique<PhysicsWorld>(0.01));
    const size_t clip = static_cast<size_t>(k) % c.motions.size();
    trackers.push_back(std::make_unique<Tracker>(*worlds.back(), c.prepared[clip], options));
    trackers.back()->restart((k * 37) % static_cast<int>(c.motions[clip].frames.size()));
  }
  const double cpu0 = cpu_now_s();
  const auto wall0 = std::chrono::steady_clock::now();
  for (auto _ : st)
    for (auto& w : worlds) w->step();
  const double iterations = static_cast<double>(st.iterations());
  report(st, n, 0.01, (cpu_now_s() - cpu0) / iterations,
         std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() / iterations);
  long divergences = 0;
  for (const auto& t : trackers) divergences += t->status().divergence_events;
  st.counters["divergences"] = static_cast<double>(divergences);
  trackers.clear();  // before their worlds
}

void BM_ManyCharacters(benchmark::State& st) { run_many(st, true); }
void BM_ManyCharactersOwnMotion(benchmark::State& st) { run_many(st, false); }
BENCHMARK(BM_ManyCharacters)->Arg(1)->Arg(10)->Arg(100)->Arg(500)->Arg(1000)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ManyCharactersOwnMotion)->Arg(100)->Arg(1000)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ManyCharactersInSmallWorlds)->Args({1000, 50})->ArgNames({"n", "per_world"})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ManyBulletCharacters)->Arg(10)->Arg(100)->Arg(1000)->ArgName("n")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace pdtrack::bench
