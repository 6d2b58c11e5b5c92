// Contact mode's cost (docs/performance.md): a character's tick on the
// ground with self-collision against the isolated tick, many characters on
// one ground, and a crowd that touches. CPU time per tick on this thread;
// compare benchmarks within one run (--benchmark_enable_random_interleaving=true).
#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "bench_support.hpp"
#include "control/contact_distribution.hpp"
#include "control/foot_plants.hpp"
#include "control/trajectory.hpp"
#include "dynamics/contact_inertia.hpp"
#include "dynamics/kinematics.hpp"
#include "pdtrack/tracker.hpp"
#include "tracker/contact_model.hpp"

namespace pdtrack::bench {
namespace {

// Clip k of the benchmark (the CMU clips, or the default motion), 4 s of
// it, moved so that its fitted floor is z = 0 and its root starts at
// `place` (x, y): every character stands on the one ground.
RetargetedMotion placed_clip(int k, const Vec3& place) {
  static const std::vector<std::filesystem::path> files = [] {
    auto f = cmu_clips();
    if (f.empty()) f.push_back(default_motion_file());
    return f;
  }();
  RetargetedMotion m = load_clip(files[static_cast<size_t>(k) % files.size()], 4.0);
  TrackedMotionOptions o;
  o.contact.enabled = true;
  const FloorFit floor = TrackedMotion(m, o).floor();
  const Vec3 start = m.frames.front().root_position_world_m;
  const Vec3 shift(place.x - start.x, place.y - start.y, -floor.height_at_origin_m);
  for (State& s : m.frames) s.root_position_world_m += shift;
  return m;
}

struct Crowd {
  PhysicsWorld world{0.01};
  std::vector<std::unique_ptr<Tracker>> trackers;

  // n characters, `spacing` apart on a grid (or in a row), each on its own
  // placed clip, in contact mode (or isolated) on a ground of this shape.
  Crowd(int n, double spacing, bool contact, bool row = false, bool aware = false,
        Ground::Shape ground = Ground{}.shape) {
    Ground g;
    g.shape = ground;
    if (contact) world.set_ground(g);
    const int columns = row ? n : static_cast<int>(std::ceil(std::sqrt(n)));
    for (int k = 0; k < n; ++k) {
      const Vec3 place(spacing * (k % columns), 8.0 * (k / columns), 0.0);
      TrackerOptions o;
      o.motion.contact.enabled = contact;
      o.settings.loop = true;
      o.settings.contact.aware = aware;
      // The crowd in a row plays one clip (the first), each in its own phase.
      trackers.push_back(std::make_unique<Tracker>(world, placed_clip(row ? 0 : k, place), o));
      trackers.back()->restart((k * 37) % 300);
    }
  }

  void measure(benchmark::State& st) {
    const double cpu0 = cpu_now_s();
    for (auto _ : st) world.step();
    const double per_tick_s = (cpu_now_s() - cpu0) / static_cast<double>(st.iterations());
    const auto n = static_cast<double>(trackers.size());
    st.counters["us_per_char"] = 1e6 * per_tick_s / n;
    st.counters["realtime_chars"] = n * world.tick_s() / per_tick_s;
    long divergences = 0;
    for (const auto& t : trackers) divergences += t->status().divergence_events;
    st.counters["divergences"] = static_cast<double>(divergences);
  }
};

// One character's tick: arg 0 isolated (the paper's), 1 on the ground with
// self-collision, 2 the same with the contact-aware controller, 3 on a box
// ground, 4 on a plane (the default ground's shape is one of the two).
void BM_ContactTick(benchmark::State& st) {
  const int mode = static_cast<int>(st.range(0));
  const Ground::Shape ground = mode == 3 ? Ground::Shape::box : mode == 4 ? Ground::Shape::plane : Ground{}.shape;
  Crowd one(1, 0.0, mode >= 1, false, mode == 2, ground);
  const char* labels[] = {"isolated", "ground + self-collision", "ground + self-collision, contact-aware",
                          "box ground + self-collision", "plane ground + self-collision"};
  st.SetLabel(labels[mode]);
  one.measure(st);
}
BENCHMARK(BM_ContactTick)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(4);

// One contact-aware character's tick against the contact solver's
// iterations (arg; Bullet's default 10, pybullet's 50, and the 100 the
// contact-aware controller needs to stand reliably: docs/contact-control.md).
void BM_ContactTickSolverIterations(benchmark::State& st) {
  Crowd one(1, 0.0, true, false, true);
  ContactSolverSettings solver = one.world.contact_solver();
  solver.iterations = static_cast<int>(st.range(0));
  one.world.set_contact_solver(solver);
  one.measure(st);
}
BENCHMARK(BM_ContactTickSolverIterations)->Arg(10)->Arg(50)->Arg(100);

// The contact-aware controller's distribution alone: eight points under two
// feet (a flat sole touches at four), the standing wrench with a small moment.
void BM_ContactDistribution(benchmark::State& st) {
  ContactDistributionWorkspace w(16);
  std::vector<PlannedContact> contacts;
  for (int foot = 0; foot < 2; ++foot)
    for (int k = 0; k < 4; ++k)
      contacts.push_back({foot == 0 ? 14 : 17, Vec3(foot == 0 ? -0.1 : 0.1, -0.05 + 0.2 * (k / 2), 0.03 * (k % 2)),
                          Vec3(0, 0, 1), 0.9, Vec3(0.0)});
  const Vec3 root(0.0, 0.05, 0.95);
  for (auto _ : st) {
    const DistributionResult r =
        distribute_root_wrench(contacts, root, Vec3(3.0, -2.0, 0.5), Vec3(15.0, -8.0, 790.0), 1e-3, ConeCut{}, w);
    benchmark::DoNotOptimize(r);
  }
  st.counters["points"] = static_cast<double>(contacts.size());
}
BENCHMARK(BM_ContactDistribution);

// The cones' cut to forces the ground cannot refuse (tracker/contact_plan.hpp
// unrefusable_cones): H(q) and its LTL factor, then each of eight points'
// inverse inertia under the feet, at realistic states.
void BM_ContactConeCut(benchmark::State& st) {
  const Model model = default_human();
  constexpr size_t pool_size = 64;
  const auto inputs = realistic_inputs(model, static_cast<int>(pool_size));
  ContactInertiaWorkspace w(model);
  std::vector<BodyPose> poses(static_cast<size_t>(model.body_count()));
  std::vector<std::vector<BodyPose>> pool_poses(pool_size, poses);
  for (size_t k = 0; k < pool_size; ++k) forward_kinematics(model, inputs[k].state, pool_poses[k]);
  size_t k = 0;
  for (auto _ : st) {
    const size_t i = k++ & (pool_size - 1);
    benchmark::DoNotOptimize(factor_contact_inertia(model, inputs[i].state, w));
    Vec3 sum(0.0);
    for (const int foot : {14, 17})
      for (int c = 0; c < 4; ++c) {
        const BodyPose& p = pool_poses[i][static_cast<size_t>(foot)];
        const Vec3 at = p.origin_world_m + p.world_from_body * Vec3(0.03 * (c % 2 ? 1 : -1), -0.08, c < 2 ? 0.2 : -0.05);
        sum += point_inverse_inertia(model, pool_poses[i], w, foot, at) * Vec3(0, 0, 1);
      }
    benchmark::DoNotOptimize(sum);
  }
  st.counters["points"] = 8;
}
BENCHMARK(BM_ContactConeCut);

// N characters, 3 m apart (they never touch), on one ground.
void BM_ContactCharactersOnOneGround(benchmark::State& st) {
  Crowd crowd(static_cast<int>(st.range(0)), 3.0, true);
  crowd.measure(st);
}
BENCHMARK(BM_ContactCharactersOnOneGround)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);

// Ten characters in a row, 0.5 m apart on one clip: their arms and legs meet.
void BM_ContactCrowdThatTouches(benchmark::State& st) {
  Crowd crowd(10, 0.5, true, true);
  crowd.measure(st);
  // The characters' contact points with each other after the run.
  long contacts = 0;
  std::vector<ContactPoint> points(256);
  for (const auto& t : crowd.trackers)
    for (int k = 0, n = std::min(t->contact_points(points), 256); k < n; ++k)
      contacts += points[static_cast<size_t>(k)].kind == ContactKind::dynamic;
  st.counters["contacts_between"] = static_cast<double>(contacts);
}
BENCHMARK(BM_ContactCrowdThatTouches)->Unit(benchmark::kMillisecond);

// Preparing a 4 s clip for contact mode (the floor fit, the shapes, the
// self-collision scan), without (0) and with (1) its planted feet cleaned
// up (ContactSettings::plant_feet): once per clip, shared by its trackers.
void BM_PrepareContactMotion(benchmark::State& st) {
  const RetargetedMotion m = placed_clip(0, Vec3(0.0));
  TrackedMotionOptions o;
  o.contact.enabled = true;
  o.contact.plant_feet = st.range(0) == 1;
  for (auto _ : st) benchmark::DoNotOptimize(prepare_motion(m, o));
  st.counters["frames"] = static_cast<double>(m.frames.size());
}
BENCHMARK(BM_PrepareContactMotion)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The clean-up alone (control/foot_plants.hpp) on the same clip.
void BM_PlantFeet(benchmark::State& st) {
  const RetargetedMotion m = placed_clip(0, Vec3(0.0));
  TrackedMotionOptions o;
  o.contact.enabled = true;
  const auto prepared = prepare_motion(m, o);
  const ContactModel& c = *prepared->contact_model();
  for (auto _ : st)
    benchmark::DoNotOptimize(plant_feet(prepared->trajectory_model(), prepared->trajectory(), c.desired_geometry, c.floor));
  st.counters["frames"] = static_cast<double>(prepared->frame_count());
}
BENCHMARK(BM_PlantFeet)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pdtrack::bench
