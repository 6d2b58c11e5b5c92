// `pdtrack stress`: violent inputs and long runs (docs/reliability.md).
//
//   pdtrack stress CLIPS...            every clip at 2x speed, with a 500 N push
//                                      on the thorax for 0.1 s mid-clip, with 1%
//                                      of its frames replaced by garbage, and both
//   pdtrack stress --soak 60 CLIP      one character looping CLIP for 60 minutes
//                                      of simulated time: error and memory per minute
//
// It takes eval's options (run_options.hpp): the same clips, methods, tracker
// settings and rate; at --speed S the clips are resampled at rate / S and
// played at the rate.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <malloc.h>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "commands.hpp"
#include "control/tracking_metrics.hpp"
#include "control/trajectory.hpp"
#include "math/rotation.hpp"
#include "output_files.hpp"
#include "parallel.hpp"
#include "push_study.hpp"
#include "pdtrack/tracker.hpp"
#include "report.hpp"
#include "run_options.hpp"

namespace pdtrack::cli {
namespace {

struct Options {
  RunOptions run;  // eval's: the clips, the methods, the tracker's settings, one scale, the rate, the threads
  double speed = 2.0;
  double push_n = 500.0, push_s = 0.1, push_at = 0.5;
  std::string push_body = "thorax";
  double garbage = 0.01;
  unsigned seed = 1;
  double max_seconds = 0.0;  // 0: whole clips
  double recover_cm = 1.0, recover_deg = 1.0, recover_hold_s = 0.2;
  double tail_s = 1.0;  // the clip's last frame held still this long after its end, for recoveries
  double soak_minutes = 0.0;
  std::string json_file, markdown_file;
  PushStudyOptions pushes;  // --pushes N > 0: the push-recovery study instead (push_study.hpp)
};

// What every run of a stress test is made with, from the options.
struct Setup {
  EvaluationConfig config;  // one scale
  double rate_hz = 100.0;   // the physics tick rate, which the clips are played at
  int push_body = 0;
  std::vector<Clip> clips;  // resampled at rate_hz / speed, played at rate_hz

  int ticks(double seconds) const { return static_cast<int>(std::lround(seconds * rate_hz)); }
  TrackerOptions tracker_options(ErrorMethod method) const {
    return {motion_options(config.scales.front(), config), run_settings(method, config), {}};
  }
};

// The clips at `speed` x: resampled at rate / speed Hz, played at the rate;
// with max_seconds > 0, only that much of each (sped-up) clip.
Setup make_setup(const Options& o, double speed, double max_seconds) {
  Setup s;
  s.config = evaluation_config(o.run);
  if (s.config.scales.size() != 1) throw std::invalid_argument("--scales: stress runs one scale");
  s.rate_hz = o.run.rate_hz;
  s.push_body = human_body_index(o.push_body);
  if (s.push_body < 0) throw std::invalid_argument("--push-body: unknown body '" + o.push_body + "'");
  InputOptions in = input_options(o.run);
  in.motion.rate_hz = s.rate_hz / speed;
  s.clips = load_clips(expand_inputs(o.run.inputs), in);
  for (Clip& c : s.clips) {
    c.motion.rate_hz = s.rate_hz;
    const auto keep = static_cast<size_t>(max_seconds * s.rate_hz) + 1;
    if (max_seconds > 0 && c.motion.frames.size() > keep) c.motion.frames.resize(keep);
  }
  return s;
}

// ---------------------------------------------------------------- garbage
enum class Garbage { random_pose, nan, inf, huge, zero_rotation };
constexpr const char* garbage_names[] = {"random pose", "NaN", "inf", "1e300", "zero quaternion"};

struct GarbageFrame {
  int frame;
  Garbage kind;
};

// Replaces round(fraction * frames) distinct frames (seeded) with garbage.
std::vector<GarbageFrame> add_garbage(RetargetedMotion& m, double fraction, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const int n = static_cast<int>(m.frames.size());
  const int count = static_cast<int>(std::lround(fraction * n));
  std::vector<int> all(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) all[static_cast<size_t>(k)] = k;
  std::shuffle(all.begin(), all.end(), rng);
  std::vector<GarbageFrame> out;
  std::uniform_int_distribution<int> kind(0, 4), body(0, human_body_count - 1), comp(0, 3);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int k = 0; k < count; ++k) {
    const int f = all[static_cast<size_t>(k)];
    State& s = m.frames[static_cast<size_t>(f)];
    const auto g = static_cast<Garbage>(kind(rng));
    const auto b = static_cast<size_t>(body(rng));
    const int c = comp(rng);
    switch (g) {
      case Garbage::random_pose:
        for (Quat& q : s.rotation) q = glm::normalize(Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)));
        s.root_position_world_m += Vec3(unit(rng), unit(rng), unit(rng));
        break;
      case Garbage::nan:
        if (c == 3) s.root_position_world_m[body(rng) % 3] = std::numeric_limits<double>::quiet_NaN();
        else s.rotation[b][c] = std::numeric_limits<double>::quiet_NaN();
        break;
      case Garbage::inf: s.root_position_world_m[c % 3] = -std::numeric_limits<double>::infinity(); break;
      case Garbage::huge:
        if (c < 2) s.root_position_world_m[c] = 1e300;
        else s.rotation[b] = Quat(1e300, -1e300, 1e300, 0);
        break;
      case Garbage::zero_rotation: s.rotation[b] = Quat(0, 0, 0, 0); break;
    }
    out.push_back({f, g});
  }
  std::sort(out.begin(), out.end(), [](const GarbageFrame& a, const GarbageFrame& b) { return a.frame < b.frame; });
  return out;
}

// ---------------------------------------------------------------- one simulation
struct Disturbance {
  bool push = false;
  bool garbage = false;
  const char* name() const { return push && garbage ? "push + garbage" : push ? "push" : garbage ? "garbage" : "none"; }
};

struct Trace {
  int ticks = 0;
  std::vector<BodyPose> actual;  // ticks x bodies
  std::vector<double> max_angular_deg, max_linear_cm;  // per tick, vs the clean desired motion
  long long nonfinite = 0;  // values read back from Bullet (state, poses) or torques that were not finite
  TrackerStatus status;
  std::vector<GarbageFrame> garbage;
  int push_from = -1, push_to = -1;  // ticks
  std::vector<std::string> log;       // the guard's log lines (rate-limited by the tracker), the first 40
};

bool finite(double v) { return std::isfinite(v); }

// `clean` is the clip followed by its last frame held still (tail_s); the
// push and the garbage go into its first `clip_frames` frames. Errors are
// measured against `clean_desired` (desired_poses of `clean`).
Trace simulate(const RetargetedMotion& clean, int clip_frames, ErrorMethod method, Disturbance d, const Options& o,
               const Setup& setup, std::uint64_t clip_seed, const std::vector<BodyPose>& clean_desired) {
  RetargetedMotion motion = clean;
  Trace t;
  if (d.garbage) {
    motion.frames.resize(static_cast<size_t>(clip_frames));
    t.garbage = add_garbage(motion, o.garbage, clip_seed);
    motion.frames.insert(motion.frames.end(), clean.frames.begin() + clip_frames, clean.frames.end());
  }
  TrackerOptions options = setup.tracker_options(method);
  options.log = [&t](const std::string& line) {
    if (t.log.size() < 40) t.log.push_back(line);
  };
  PhysicsWorld world(1.0 / setup.rate_hz, options.motion.gravity_world_m_s2);
  world.set_contact_solver(setup.config.solver);
  Tracker tracker(world, motion, options);
  const int bodies = tracker.simulated_model().body_count();
  t.ticks = tracker.trajectory().frame_count() - 1;
  const int push_body = setup.push_body;
  if (d.push) {
    t.push_from = static_cast<int>(std::lround(o.push_at * (clip_frames - 1)));
    t.push_to = t.push_from + setup.ticks(o.push_s);
  }
  // The push: registered after the tracker, so that it is added after the
  // tracker's begin_tick() and acts in that step.
  int tick = 0;
  std::vector<BodyPose> poses(static_cast<size_t>(bodies));
  const int handle = world.pre_tick().add([&](double) {
    if (tick >= t.push_from && tick < t.push_to) {
      tracker.read_poses(poses);
      tracker.character().add_external_force(push_body, Vec3(o.push_n, 0, 0),
                                             poses[static_cast<size_t>(push_body)].origin_world_m);
    }
  });
  t.actual.resize(static_cast<size_t>(t.ticks * bodies));
  t.max_angular_deg.resize(static_cast<size_t>(t.ticks));
  t.max_linear_cm.resize(static_cast<size_t>(t.ticks));
  std::vector<double> ang(static_cast<size_t>(bodies)), lin(ang.size());
  State s;
  for (tick = 0; tick < t.ticks; ++tick) {
    world.step();
    tracker.character().read_state(s);
    for (double v : s.velocity) t.nonfinite += !finite(v);
    for (const Quat& q : s.rotation) t.nonfinite += !finite(q.w + q.x + q.y + q.z);
    t.nonfinite += !finite(s.root_position_world_m.x + s.root_position_world_m.y + s.root_position_world_m.z);
    for (double v : tracker.last_torques()) t.nonfinite += !finite(v);
    const std::span<BodyPose> actual(t.actual.data() + static_cast<size_t>(tick * bodies), static_cast<size_t>(bodies));
    tracker.read_poses(actual);
    const std::span<const BodyPose> desired(clean_desired.data() + static_cast<size_t>(tick * bodies),
                                            static_cast<size_t>(bodies));
    body_errors(desired, actual, ang, lin);
    t.max_angular_deg[static_cast<size_t>(tick)] = *std::max_element(ang.begin(), ang.end());
    t.max_linear_cm[static_cast<size_t>(tick)] = *std::max_element(lin.begin(), lin.end());
  }
  world.pre_tick().remove(handle);
  t.status = tracker.status();
  return t;
}

// The clean desired poses per tick (what a disturbed run is measured against).
std::vector<BodyPose> desired_poses(const RetargetedMotion& clean, const Setup& setup) {
  const auto motion = prepare_motion(clean, setup.tracker_options(ErrorMethod::local).motion);
  const Trajectory& trajectory = motion->trajectory();
  const auto bodies = static_cast<size_t>(motion->trajectory_model().body_count());
  const int ticks = trajectory.frame_count() - 1;
  std::vector<BodyPose> out(static_cast<size_t>(ticks) * bodies);
  for (int k = 0; k < ticks; ++k) {
    const auto p = trajectory.sample(k + 1).poses;
    std::copy(p.begin(), p.end(), out.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(k) * bodies));
  }
  return out;
}

// ---------------------------------------------------------------- recovery
struct Interval {
  int from, to;  // ticks [from, to)
};

// The disturbed intervals of a run: the push, and each garbage frame with the
// samples its differences reach (frames n-2..n: ticks n-3..n; merged).
std::vector<Interval> intervals(const Trace& t) {
  std::vector<Interval> v;
  if (t.push_from >= 0) v.push_back({t.push_from, t.push_to});
  for (const auto& g : t.garbage) v.push_back({std::max(0, g.frame - 3), g.frame + 1});
  std::sort(v.begin(), v.end(), [](const Interval& a, const Interval& b) { return a.from < b.from; });
  std::vector<Interval> merged;
  for (const auto& i : v) {
    if (!merged.empty() && i.from <= merged.back().to) merged.back().to = std::max(merged.back().to, i.to);
    else merged.push_back(i);
  }
  return merged;
}

struct Recovery {
  double max_angular_deg = 0, max_linear_cm = 0;  // over the disturbed intervals and their recoveries
  double worst_recovery_s = 0;                    // the longest time to recover
  int recovered = 0, cut_short = 0, not_recovered = 0;  // intervals
};

// Recovered: every body within recover_cm and recover_deg of the undisturbed
// run, and staying so for recover_hold_s. An interval whose recovery meets the
// next disturbance first is "cut short"; one that does not recover by the end
// of the run (tail_s past the clip's end) did "not recover".
Recovery recovery(const Trace& base, const Trace& t, const Options& o, const Setup& setup, int bodies) {
  Recovery r;
  const auto iv = intervals(t);
  const int hold = setup.ticks(o.recover_hold_s);
  auto close = [&](int k) {
    for (int i = 0; i < bodies; ++i) {
      const auto u = static_cast<size_t>(k * bodies + i);
      const double cm = 100.0 * glm::length(t.actual[u].origin_world_m - base.actual[u].origin_world_m);
      const double deg = angle_between_rad(t.actual[u].world_from_body, base.actual[u].world_from_body) * 180.0 / 3.14159265358979323846;
      if (!(cm <= o.recover_cm && deg <= o.recover_deg)) return false;
    }
    return true;
  };
  for (size_t j = 0; j < iv.size(); ++j) {
    const int end = j + 1 < iv.size() ? iv[j + 1].from : t.ticks;
    int k = iv[j].from, calm = 0, back = -1;
    for (; k < end; ++k) {
      r.max_angular_deg = std::max(r.max_angular_deg, t.max_angular_deg[static_cast<size_t>(k)]);
      r.max_linear_cm = std::max(r.max_linear_cm, t.max_linear_cm[static_cast<size_t>(k)]);
      if (k < iv[j].to) continue;
      if (close(k)) {
        if (calm++ == 0) back = k;
        if (calm >= hold) break;
      } else {
        calm = 0;
      }
    }
    if (calm >= hold || (back >= 0 && k >= end && calm > 0 && end == t.ticks)) {
      ++r.recovered;
      r.worst_recovery_s = std::max(r.worst_recovery_s, (back - iv[j].to + 1) / setup.rate_hz);
    } else if (j + 1 < iv.size()) {
      ++r.cut_short;
    } else {
      ++r.not_recovered;
    }
  }
  return r;
}

// ---------------------------------------------------------------- the violent-input run
struct Row {
  std::string clip;
  ErrorMethod method;
  Disturbance disturbance;
  int ticks;
  double base_max_angular_deg, base_max_linear_cm;
  Recovery rec;
  long long nonfinite;
  TrackerStatus status;
  std::vector<int> garbage_counts;
  std::vector<GarbageFrame> garbage;
  std::vector<std::string> log;
};

nlohmann::json to_json(const Row& r) {
  nlohmann::json j = {{"clip", r.clip},
                      {"method", std::string(to_string(r.method))},
                      {"disturbance", r.disturbance.name()},
                      {"ticks", r.ticks},
                      {"baseline_max_angular_deg", r.base_max_angular_deg},
                      {"baseline_max_linear_cm", r.base_max_linear_cm},
                      {"max_angular_deg", r.rec.max_angular_deg},
                      {"max_linear_cm", r.rec.max_linear_cm},
                      {"worst_recovery_s", r.rec.worst_recovery_s},
                      {"intervals_recovered", r.rec.recovered},
                      {"intervals_cut_short", r.rec.cut_short},
                      {"intervals_not_recovered", r.rec.not_recovered},
                      {"nonfinite_values", r.nonfinite},
                      {"divergence_events", r.status.divergence_events},
                      {"held_targets", r.status.held_targets},
                      {"resets", r.status.resets}};
  if (r.disturbance.garbage) {
    nlohmann::json g;
    for (int k = 0; k < 5; ++k) g[garbage_names[k]] = r.garbage_counts[static_cast<size_t>(k)];
    j["garbage_frames"] = g;
    j["garbage"] = nlohmann::json::array();
    for (const auto& f : r.garbage)
      j["garbage"].push_back({{"frame", f.frame}, {"kind", garbage_names[static_cast<int>(f.kind)]}});
  }
  j["guard_log"] = r.log;
  return j;
}

std::string markdown(const std::vector<Row>& rows, const Options& o, const Setup& setup) {
  std::string out;
  char line[512];
  const EvaluationConfig& c = setup.config;
  std::snprintf(line, sizeof line, "Tracked at %g Hz: scale %g, kp = %g, kv = %.3f, beta = %g, %s differences.\n",
                setup.rate_hz, c.scales.front(), c.settings.gains.kp, c.settings.gains.kv, c.settings.error.beta,
                std::string(to_string(c.motion.differences)).c_str());
  out += line;
  std::snprintf(line, sizeof line,
                "Speed %gx; push %g N on the %s for %g s at %g of the clip; garbage %g%% of frames (seed %u); recovered = every "
                "body within %g cm and %g deg of the undisturbed run for %g s (each clip is followed by its last frame "
                "held still for %g s). Errors: the largest over the bodies, against the clean clip.\n\n",
                o.speed, o.push_n, o.push_body.c_str(), o.push_s, o.push_at, 100 * o.garbage, o.seed, o.recover_cm,
                o.recover_deg, o.recover_hold_s, o.tail_s);
  out += line;
  out += "| clip | method | disturbance | undisturbed max error (deg / cm) | max error during (deg / cm) | time to recover (s) | "
         "recovered / cut short / not | guard: held / reset | non-finite values |\n";
  out += "|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    char recover[32] = "-";
    if (r.rec.recovered > 0) std::snprintf(recover, sizeof recover, "%.2f", r.rec.worst_recovery_s);
    std::snprintf(line, sizeof line, "| %s | %s | %s | %.1f / %.1f | %.1f / %.1f | %s | %d / %d / %d | %d / %d | %lld |\n",
                  r.clip.c_str(), std::string(to_string(r.method)).c_str(), r.disturbance.name(), r.base_max_angular_deg,
                  r.base_max_linear_cm, r.rec.max_angular_deg, r.rec.max_linear_cm, recover, r.rec.recovered,
                  r.rec.cut_short, r.rec.not_recovered, r.status.held_targets, r.status.resets, r.nonfinite);
    out += line;
  }
  return out;
}

int run_violent(const Options& o) {
  const Setup setup = make_setup(o, o.speed, o.max_seconds);
  const std::vector<ErrorMethod>& methods = setup.config.methods;
  struct Job {
    size_t clip;
    ErrorMethod method;
  };
  std::vector<Job> jobs;
  for (size_t c = 0; c < setup.clips.size(); ++c)
    for (ErrorMethod m : methods) jobs.push_back({c, m});
  std::vector<std::vector<Row>> results(jobs.size());
  std::atomic<long long> ticks{0};
  const auto t0 = std::chrono::steady_clock::now();
  parallel_for(jobs.size(), setup.config.threads, [&](size_t j) {
    RetargetedMotion clip = setup.clips[jobs[j].clip].motion;
    const int clip_frames = static_cast<int>(clip.frames.size());
    const State last = clip.frames.back();
    clip.frames.insert(clip.frames.end(), static_cast<size_t>(setup.ticks(o.tail_s)), last);
    const std::uint64_t clip_seed = o.seed * 1000003ull + jobs[j].clip;
    const std::vector<BodyPose> clean = desired_poses(clip, setup);
    const Trace base = simulate(clip, clip_frames, jobs[j].method, {}, o, setup, clip_seed, clean);
    ticks += base.ticks;
    const int bodies = human_body_count;
    const double base_ang = *std::max_element(base.max_angular_deg.begin(), base.max_angular_deg.end());
    const double base_lin = *std::max_element(base.max_linear_cm.begin(), base.max_linear_cm.end());
    for (Disturbance d : {Disturbance{true, false}, Disturbance{false, true}, Disturbance{true, true}}) {
      const Trace t = simulate(clip, clip_frames, jobs[j].method, d, o, setup, clip_seed, clean);
      ticks += t.ticks;
      Row r{setup.clips[jobs[j].clip].name, jobs[j].method, d, t.ticks, base_ang, base_lin,
            recovery(base, t, o, setup, bodies), t.nonfinite + base.nonfinite, t.status, std::vector<int>(5, 0),
            t.garbage, t.log};
      for (const auto& g : t.garbage) ++r.garbage_counts[static_cast<size_t>(g.kind)];
      results[j].push_back(r);
    }
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int n = std::max(1, std::min<int>(setup.config.threads, static_cast<int>(jobs.size())));

  std::vector<Row> rows;
  for (const auto& r : results) rows.insert(rows.end(), r.begin(), r.end());
  long long nonfinite = 0;
  int push_failed = 0;
  nlohmann::json j;
  j["config"] = config_json(setup.config);
  j["rate_hz"] = setup.rate_hz;
  j["speed"] = o.speed;
  j["push"] = {{"newtons", o.push_n}, {"seconds", o.push_s}, {"body", o.push_body}, {"at_fraction", o.push_at}};
  j["garbage_fraction"] = o.garbage;
  j["seed"] = o.seed;
  j["recovery"] = {{"cm", o.recover_cm}, {"deg", o.recover_deg}, {"hold_s", o.recover_hold_s}};
  j["rows"] = nlohmann::json::array();
  for (const Row& r : rows) {
    nonfinite += r.nonfinite;
    if (r.disturbance.push && !r.disturbance.garbage) push_failed += r.rec.not_recovered;
    j["rows"].push_back(to_json(r));
  }
  j["simulated_ticks"] = ticks.load();
  j["timing"] = {{"wall_s", wall}, {"threads", n}};
  const std::string md = markdown(rows, o, setup);
  if (!o.json_file.empty()) write_text_file(o.json_file, j.dump(1) + "\n");
  if (!o.markdown_file.empty()) write_text_file(o.markdown_file, md);
  std::fputs(md.c_str(), stdout);
  std::printf("\n%zu clips x %zu methods x 3 disturbances, %lld ticks in %.1f s on %d threads; non-finite values: %lld; "
              "pushes not recovered: %d\n",
              setup.clips.size(), methods.size(), ticks.load(), wall, n, nonfinite, push_failed);
  return nonfinite == 0 && push_failed == 0 ? 0 : 1;
}

// ---------------------------------------------------------------- the soak
long rss_kb() {
  std::ifstream f("/proc/self/status");
  for (std::string line; std::getline(f, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

// Bytes the heap has handed out now (glibc), a finer measure than RSS.
long long heap_in_use_bytes() {
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<long long>(mi.uordblks + mi.hblkhd);
}

// The soak plays its one clip at its own speed, whole.
int run_soak(const Options& o) {
  const Setup setup = make_setup(o, 1.0, 0.0);
  if (setup.clips.size() != 1) throw std::invalid_argument("stress --soak: give exactly one clip");
  if (setup.config.methods.size() != 1) throw std::invalid_argument("stress --soak: give exactly one method (--methods)");
  const ErrorMethod method = setup.config.methods.front();
  TrackerOptions options = setup.tracker_options(method);
  options.settings.loop = true;
  PhysicsWorld world(1.0 / setup.rate_hz, options.motion.gravity_world_m_s2);
  world.set_contact_solver(setup.config.solver);
  Tracker tracker(world, setup.clips.front().motion, options);
  const Model& model = tracker.simulated_model();
  const auto bodies = static_cast<size_t>(model.body_count());
  std::vector<BodyPose> actual(bodies);
  std::vector<double> ang(bodies), lin(bodies);
  const long long per_minute = setup.ticks(60.0);
  const auto minutes = static_cast<long long>(std::lround(o.soak_minutes));
  // Everything the loop keeps is allocated before it, so that what the
  // memory columns show is the tracker's (and Bullet's) own.
  struct Minute {
    TrackingStats stats;
    int events = 0;
    long rss_kb = 0;
    long long heap_bytes = 0;
    double steps_per_s = 0;
  };
  std::vector<Minute> rows(static_cast<size_t>(minutes));
  const std::string clip_name = setup.clips.front().name;
  const std::string method_name(to_string(method));
  std::printf("Soak: %s, %s, looping (%d frames, %.2f s a loop), %lld minutes of simulated time\n\n", clip_name.c_str(),
              method_name.c_str(), tracker.trajectory().frame_count(), tracker.trajectory().duration_s(), minutes);
  std::printf("| minute | mean angular (deg) | max angular (deg) | mean linear (cm) | max linear (cm) | guard events | RSS (kB) | heap in use (B) | steps/s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  const long rss0 = rss_kb();
  const long long heap0 = heap_in_use_bytes();
  long long nonfinite = 0;
  State s;
  const auto t_start = std::chrono::steady_clock::now();
  for (long long m = 0; m < minutes; ++m) {
    Minute& row = rows[static_cast<size_t>(m)];
    const int events0 = tracker.status().divergence_events;
    const auto t0 = std::chrono::steady_clock::now();
    for (long long k = 0; k < per_minute; ++k) {
      world.step();
      tracker.read_poses(actual);
      body_errors(tracker.trajectory().sample(tracker.frame()).poses, actual, ang, lin);
      accumulate(model, ang, lin, row.stats);
      for (double v : tracker.last_torques()) nonfinite += !std::isfinite(v);
    }
    tracker.character().read_state(s);
    for (double v : s.velocity) nonfinite += !std::isfinite(v);
    row.steps_per_s = per_minute / std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    row.rss_kb = rss_kb();
    row.heap_bytes = heap_in_use_bytes();
    row.events = tracker.status().divergence_events - events0;
    std::printf("| %lld | %.4f | %.3f | %.4f | %.3f | %d | %ld | %lld | %.0f |\n", m + 1, row.stats.all.mean_angular_deg(),
                row.stats.all.max_angular_deg, row.stats.all.mean_linear_cm(), row.stats.all.max_linear_cm, row.events,
                row.rss_kb, row.heap_bytes, row.steps_per_s);
    std::fflush(stdout);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  nlohmann::json j;
  j["clip"] = clip_name;
  j["method"] = method_name;
  j["config"] = config_json(setup.config);
  j["rate_hz"] = setup.rate_hz;
  j["clip_frames"] = tracker.trajectory().frame_count();
  j["minutes"] = nlohmann::json::array();
  for (size_t m = 0; m < rows.size(); ++m) {
    const Minute& r = rows[m];
    j["minutes"].push_back({{"minute", m + 1},
                            {"mean_angular_deg", r.stats.all.mean_angular_deg()},
                            {"max_angular_deg", r.stats.all.max_angular_deg},
                            {"mean_linear_cm", r.stats.all.mean_linear_cm()},
                            {"max_linear_cm", r.stats.all.max_linear_cm},
                            {"leaf_mean_angular_deg", r.stats.leaf.mean_angular_deg()},
                            {"divergence_events", r.events},
                            {"rss_kb", r.rss_kb},
                            {"heap_in_use_bytes", r.heap_bytes},
                            {"steps_per_s", r.steps_per_s}});
  }
  j["rss_kb_start"] = rss0;
  j["heap_in_use_bytes_start"] = heap0;
  j["nonfinite_values"] = nonfinite;
  j["divergence_events"] = tracker.status().divergence_events;
  j["timing"] = {{"wall_s", wall}};
  std::printf("\n%lld simulated minutes in %.1f s; before the first tick: RSS %ld kB, heap %lld B; non-finite values: %lld\n",
              minutes, wall, rss0, heap0, nonfinite);
  if (!o.json_file.empty()) write_text_file(o.json_file, j.dump(1) + "\n");
  return nonfinite == 0 ? 0 : 1;
}

}  // namespace

Action add_stress_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  o->run.scales = "1.0";
  CLI::App* sub = app.add_subcommand("stress", "Violent inputs (2x speed, a push, garbage frames) and soak runs (docs/reliability.md)");
  add_run_options(*sub, o->run);
  sub->add_option("--speed", o->speed, "Playback speed")->check(CLI::Range(0.1, 10.0));
  sub->add_option("--push-newtons", o->push_n, "Push force (N, world +X)");
  sub->add_option("--push-seconds", o->push_s, "Push duration (s)")->check(CLI::Range(0.0, 10.0));
  sub->add_option("--push-at", o->push_at, "When the push starts, as a fraction of the clip")->check(CLI::Range(0.0, 1.0));
  sub->add_option("--push-body", o->push_body, "The body pushed (e.g. thorax)");
  sub->add_option("--garbage", o->garbage, "Fraction of frames replaced by garbage")->check(CLI::Range(0.0, 1.0));
  sub->add_option("--seed", o->seed, "Seed for the garbage frames");
  sub->add_option("--max-seconds", o->max_seconds, "Only the first seconds of each (sped-up) clip; 0: all");
  sub->add_option("--recover-cm", o->recover_cm, "Recovered: every body within this many cm of the undisturbed run");
  sub->add_option("--recover-deg", o->recover_deg, "... and this many degrees");
  sub->add_option("--recover-hold", o->recover_hold_s, "... for this long (s)");
  sub->add_option("--tail", o->tail_s, "Seconds of the clip's last frame, held still, after each clip")->check(CLI::Range(0.0, 60.0));
  sub->add_option("--soak", o->soak_minutes, "Soak: loop the one clip for this many simulated minutes (at 1x, whole)");
  // The push-recovery study (push_study.hpp): --pushes N selects it.
  sub->add_option("--pushes", o->pushes.pushes,
                  "Push study: this many pushes of increasing size per clip, method, root mode and controller")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--push-min", o->pushes.min_ns, "Push study: the smallest impulse (N s)")->capture_default_str();
  sub->add_option("--push-max", o->pushes.max_ns, "Push study: the largest impulse (N s)")->capture_default_str();
  sub->add_option("--root-modes", o->pushes.root_modes, "Push study: comma-separated: full,limited,free")->capture_default_str();
  sub->add_option("--after", o->pushes.after_s, "Push study: seconds simulated after each push")->check(CLI::Range(0.1, 600.0))->capture_default_str();
  sub->add_option("--budget-force", o->pushes.budget_force, "Push study: the limited root's force, fraction of m g")->capture_default_str();
  sub->add_option("--budget-moment", o->pushes.budget_moment, "Push study: the limited root's moment, fraction of m g x 1 m")->capture_default_str();
  sub->add_option("--band-deg", o->pushes.band_deg, "Push study: recovered within this many degrees of the unpushed run's error")->capture_default_str();
  sub->add_option("--band-cm", o->pushes.band_cm, "Push study: ... and this many cm")->capture_default_str();
  sub->add_option("--band-hold", o->pushes.band_hold_s, "Push study: ... from then to the end, at least this long (s)")->capture_default_str();
  sub->add_flag("!--no-state-events", o->pushes.state_events,
               "Push study: the state machine's event transitions off (a limited root keeps tracking through a push)");
  sub->add_option("--getup-dir", o->pushes.getup_dir, "Push study: the DeepMimic get-up clips' folder (default: ../shared/mocap/deepmimic-extra if there)");
  sub->add_option("--json", o->json_file, "Write the results as JSON");
  sub->add_option("--markdown", o->markdown_file, "Write the table as Markdown");
  return [o, sub] {
    if (o->soak_minutes > 0)
      for (const char* ignored : {"--speed", "--max-seconds", "--markdown"})
        if (sub->count(ignored) > 0) throw std::invalid_argument(std::string(ignored) + ": not with --soak");
    if (!o->json_file.empty()) check_writable(o->json_file, o->run.force);
    if (!o->markdown_file.empty()) check_writable(o->markdown_file, o->run.force);
    const bool study = sub->count("--pushes") > 0;
    for (const char* only : {"--push-min", "--push-max", "--root-modes", "--after", "--budget-force", "--budget-moment",
                             "--band-deg", "--band-cm", "--band-hold", "--getup-dir", "--no-state-events"})
      if (!study && sub->count(only) > 0) throw std::invalid_argument(std::string(only) + ": only with --pushes");
    if (study) {
      for (const char* ignored : {"--speed", "--push-newtons", "--push-at", "--push-body", "--garbage", "--recover-cm",
                                  "--recover-deg", "--recover-hold", "--tail", "--soak"})
        if (sub->count(ignored) > 0) throw std::invalid_argument(std::string(ignored) + ": not with --pushes");
      PushStudyOptions p = o->pushes;
      p.run = o->run;
      p.seed = o->seed;
      if (sub->count("--max-seconds") > 0) p.max_seconds = o->max_seconds;
      if (sub->count("--push-seconds") > 0) p.push_s = o->push_s;
      p.json_file = o->json_file;
      p.markdown_file = o->markdown_file;
      return run_push_study(p);
    }
    return o->soak_minutes > 0 ? run_soak(*o) : run_violent(*o);
  };
}

}  // namespace pdtrack::cli
