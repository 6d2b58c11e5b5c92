// The push-recovery study (docs/runner.md, docs/recovery.md): seeded pushes
// of increasing size at random bodies, times and horizontal directions, on
// every clip in contact mode on its fitted floor, for each error method, root
// mode and controller (the paper's; the contact-aware one too with
// --contact-aware), with the DeepMimic get-up clips when present. Every push
// is its own simulation from the clip's first frame, and every configuration
// of a clip gets the same pushes (a paired comparison). One unpushed run per
// clip and configuration is the reference of the recovery band and shows
// whether the configuration stands at all without a push.
#include "push_study.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include "control/tracking_metrics.hpp"
#include "output_files.hpp"
#include "parallel.hpp"
#include "pdtrack/tracker.hpp"
#include "progress.hpp"
#include "report.hpp"

namespace pdtrack::cli {
namespace {

constexpr double pi = 3.14159265358979323846;

enum class Controller { paper, aware };
const char* to_string(Controller c) { return c == Controller::paper ? "paper" : "aware"; }
const char* root_name(RootMode m) { return m == RootMode::full ? "full" : m == RootMode::limited ? "limited" : "free"; }

std::vector<RootMode> parse_root_modes(const std::string& text) {
  std::vector<RootMode> out;
  for (const std::string& name : split_commas(text)) {
    RootMode m;
    if (name == "full") m = RootMode::full;
    else if (name == "limited") m = RootMode::limited;
    else if (name == "free") m = RootMode::free;
    else throw std::invalid_argument("--root-modes: unknown root mode '" + name + "' (expected full, limited or free)");
    if (std::find(out.begin(), out.end(), m) != out.end())
      throw std::invalid_argument("--root-modes: '" + name + "' given twice");
    out.push_back(m);
  }
  if (out.empty()) throw std::invalid_argument("--root-modes: expected one or more of full, limited, free");
  return out;
}

// One configuration of the tracker: a row of the tables.
struct Setting {
  Controller controller;
  ErrorMethod method;
  RootMode root;
};

struct Push {
  int index = 0;  // 0..pushes-1, the size's rank
  double impulse_ns = 0.0;
  int body = 0;
  double at_s = 0.0;
  Vec3 direction_world = Vec3(0.0);  // horizontal, unit
};

// What one simulation saw from the push's first tick (from tick 0 unpushed).
struct Outcome {
  bool left_tracking = false;  // the state machine left tracking (unpinned) at least once
  // Fell: the pelvis came below half the height above the floor of the
  // desired pelvis followed at that tick (a character that sits, kneels low
  // or lies; a stagger or a crouch that the clip itself makes does not count).
  bool fell = false;
  int knockdowns = 0, getups = 0, lifts = 0;
  bool back = false;        // tracking at the end
  double recover_s = -1.0;  // from the push to the band, held to the end; -1: not recovered
  double peak_angular_deg = 0.0, peak_linear_cm = 0.0;  // the largest body error against the desired pose followed
  int peak_angular_body = 0, peak_linear_body = 0;
  double mean_root_force_pct_bw = 0.0;                  // over the ticks tracking (applied: Tracker::root_wrench)
  double root_force_sum_pct_bw = 0.0;                   // its sum, over
  long long tracking_ticks = 0;                         // the ticks tracking after the push
  double peak_root_force_pct_bw = 0.0;                  // over every tick
  int divergence_events = 0;
  int divergence_events_in[4] = {0, 0, 0, 0};  // by the state the tick ended in (RecoveryState's order)
  std::string last_event;
  long long ticks = 0;
};

// The unpushed run's largest body errors at each clip frame while tracking
// (NaN where it never tracked that frame): the recovery band's reference.
struct Reference {
  std::vector<double> angular_deg, linear_cm;
};

// Pushes of one clip: sizes from min to max evenly (k-th of n), and from the
// seed the body (any of the 18), the time (uniform in [1 s, clip end - 1 s])
// and the horizontal direction (uniform angle).
std::vector<Push> make_pushes(const PushStudyOptions& o, double clip_s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> body(0, human_body_count - 1);
  const double last = std::max(1.0, clip_s - 1.0);
  std::uniform_real_distribution<double> time(1.0, last), angle(0.0, 2.0 * pi);
  std::vector<Push> out;
  for (int k = 0; k < o.pushes; ++k) {
    const double f = o.pushes > 1 ? static_cast<double>(k) / (o.pushes - 1) : 1.0;
    Push p;
    p.index = k;
    p.impulse_ns = o.min_ns + f * (o.max_ns - o.min_ns);
    p.body = body(rng);
    p.at_s = last > 1.0 ? time(rng) : 1.0;
    const double a = angle(rng);
    p.direction_world = Vec3(std::cos(a), std::sin(a), 0.0);
    out.push_back(p);
  }
  return out;
}

// A clip's own seed, from its name (FNV-1a), so that adding a clip does not
// change the pushes of the others.
std::uint64_t clip_seed(unsigned seed, const std::string& name) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h ^ (static_cast<std::uint64_t>(seed) * 0x9E3779B97F4A7C15ull);
}

TrackerSettings tracker_settings(const Setting& s, const EvaluationConfig& config, const PushStudyOptions& o) {
  TrackerSettings t = run_settings(s.method, config);
  t.root = RootStrength{s.root, o.budget_force, o.budget_moment, true};
  t.contact.aware = s.controller == Controller::aware;
  t.muscles.blend_weight = 0.0;  // read_display_poses: the desired poses followed
  t.recovery.events = o.state_events;
  return t;
}

// One simulation: the clip from its first frame, `push` (none: the
// reference run, which fills `reference_out`) and `ticks` ticks in all.
Outcome simulate(const std::shared_ptr<const TrackedMotion>& prepared, const TrackerSettings& settings,
                 const ContactSolverSettings& solver, const GetUpMotions* getups, const PushStudyOptions& o, const Push* push, int ticks,
                 const Reference* reference, Reference* reference_out) {
  PhysicsWorld world(1.0 / prepared->rate_hz(), prepared->simulated_model().gravity_world());
  world.set_contact_solver(solver);
  world.set_ground(ground_on(prepared->floor()));
  Tracker tracker(world, prepared, settings, [](const std::string&) {});  // events are counted in the status
  if (getups) tracker.set_getup_clips(getups->face_down, getups->face_up);
  const Model& model = tracker.simulated_model();
  const double weight_n = model.total_mass_kg() * glm::length(model.gravity_world());
  const double h = world.tick_s();
  const int push_tick = push ? static_cast<int>(std::lround(push->at_s / h)) : 0;
  const int hold = std::max(1, static_cast<int>(std::lround(o.band_hold_s / h)));
  const FloorFit& floor = prepared->floor();
  auto height_m = [&](const Vec3& p) { return glm::dot(floor.normal_world, p) - floor.offset_m; };
  const auto bodies = static_cast<size_t>(model.body_count());
  std::vector<BodyPose> actual(bodies), desired(bodies);
  std::vector<double> ang(bodies), lin(bodies);
  if (reference_out) {
    const auto frames = static_cast<size_t>(prepared->frame_count());
    reference_out->angular_deg.assign(frames, std::numeric_limits<double>::quiet_NaN());
    reference_out->linear_cm = reference_out->angular_deg;
  }
  Outcome r;
  double force_sum = 0.0;
  long long tracking_ticks = 0;
  int band_from = -1;  // the first tick of the current stretch in the band
  for (int k = 0; k < ticks; ++k) {
    if (push && k == push_tick) {
      tracker.read_poses(actual);
      const auto b = static_cast<size_t>(push->body);
      tracker.push(push->body, push->impulse_ns * push->direction_world, world_point(actual[b], model.body(push->body).com_m),
                   o.push_s);
    }
    const int events = tracker.status().divergence_events;
    world.step();
    if (tracker.status().divergence_events > events) ++r.divergence_events_in[static_cast<int>(tracker.state())];
    const bool tracking = tracker.state() == RecoveryState::tracking;
    tracker.read_poses(actual);
    tracker.read_display_poses(desired);
    body_errors(desired, actual, ang, lin);
    const auto worst_a = std::max_element(ang.begin(), ang.end()), worst_l = std::max_element(lin.begin(), lin.end());
    const double a = *worst_a, l = *worst_l;
    const auto frame = static_cast<size_t>(std::max(0, tracker.last_tracked_frame()));
    if (reference_out && tracking) {
      double& ra = reference_out->angular_deg[frame];
      double& rl = reference_out->linear_cm[frame];
      ra = std::isnan(ra) ? a : std::max(ra, a);
      rl = std::isnan(rl) ? l : std::max(rl, l);
    }
    if (k < push_tick) continue;
    r.left_tracking |= !tracking;
    r.fell |= height_m(actual[pelvis].origin_world_m) < 0.5 * height_m(desired[pelvis].origin_world_m);
    if (a > r.peak_angular_deg) r.peak_angular_deg = a, r.peak_angular_body = static_cast<int>(worst_a - ang.begin());
    if (l > r.peak_linear_cm) r.peak_linear_cm = l, r.peak_linear_body = static_cast<int>(worst_l - lin.begin());
    const double force_pct = 100.0 * glm::length(tracker.root_wrench().force_n) / weight_n;
    r.peak_root_force_pct_bw = std::max(r.peak_root_force_pct_bw, force_pct);
    if (tracking) force_sum += force_pct, ++tracking_ticks;
    // In the band: tracking, and within band_deg and band_cm of the
    // reference run's errors at this frame (a frame it never tracked is out).
    bool in_band = tracking;
    if (reference) {
      const double ra = reference->angular_deg[frame], rl = reference->linear_cm[frame];
      in_band = in_band && !std::isnan(ra) && a <= ra + o.band_deg && l <= rl + o.band_cm;
    }
    if (!in_band) band_from = -1;
    else if (band_from < 0) band_from = k;
  }
  if (band_from >= 0 && ticks - band_from >= hold) r.recover_s = (band_from - push_tick) * h;
  r.mean_root_force_pct_bw = tracking_ticks > 0 ? force_sum / static_cast<double>(tracking_ticks) : 0.0;
  r.root_force_sum_pct_bw = force_sum;
  r.tracking_ticks = tracking_ticks;
  const TrackerStatus& s = tracker.status();
  r.knockdowns = s.knockdowns;
  r.getups = s.getups;
  r.lifts = s.lifts;
  r.back = tracker.state() == RecoveryState::tracking;
  r.divergence_events = s.divergence_events;
  r.last_event = s.last_event;
  r.ticks = s.ticks;
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The summary of one setting over every clip's pushes (the table's row).
struct Summary {
  int pushes = 0, stayed_tracking = 0, survived = 0, knockdowns = 0, falls = 0, getups = 0, lifts = 0, back = 0,
      recovered = 0, divergence_events = 0;
  double median_recover_s = -1.0, mean_peak_angular_deg = 0.0, mean_peak_linear_cm = 0.0;
  double mean_root_force_pct_bw = 0.0, peak_root_force_pct_bw = 0.0;  // the mean over every tick tracking after a push
  std::vector<int> survived_by_bin, pushes_by_bin;
  // The unpushed runs (one per clip).
  int unpushed = 0, unpushed_stayed_tracking = 0, unpushed_fell = 0, unpushed_divergence_events = 0;
  double unpushed_mean_root_force_pct_bw = 0.0;
};

int bin_of(int index, int pushes, int bins) { return std::min(bins - 1, index * bins / std::max(1, pushes)); }

Summary summarize(const std::vector<const Outcome*>& pushed, const std::vector<const Push*>& push_of,
                  const std::vector<const Outcome*>& unpushed, int pushes_per_clip, int bins) {
  Summary s;
  s.survived_by_bin.assign(static_cast<size_t>(bins), 0);
  s.pushes_by_bin.assign(static_cast<size_t>(bins), 0);
  std::vector<double> times;
  double force_sum = 0.0;
  long long tracking_ticks = 0;
  for (size_t k = 0; k < pushed.size(); ++k) {
    const Outcome& p = *pushed[k];
    ++s.pushes;
    s.stayed_tracking += !p.left_tracking;
    s.survived += !p.fell;
    s.knockdowns += p.knockdowns;
    s.falls += p.fell;
    s.getups += p.getups;
    s.lifts += p.lifts;
    s.back += p.back;
    s.divergence_events += p.divergence_events;
    s.mean_peak_angular_deg += p.peak_angular_deg;
    s.mean_peak_linear_cm += p.peak_linear_cm;
    force_sum += p.root_force_sum_pct_bw;
    tracking_ticks += p.tracking_ticks;
    s.peak_root_force_pct_bw = std::max(s.peak_root_force_pct_bw, p.peak_root_force_pct_bw);
    if (p.recover_s >= 0.0) times.push_back(p.recover_s), ++s.recovered;
    const auto b = static_cast<size_t>(bin_of(push_of[k]->index, pushes_per_clip, bins));
    ++s.pushes_by_bin[b];
    s.survived_by_bin[b] += !p.fell;
  }
  if (s.pushes > 0) {
    s.mean_peak_angular_deg /= s.pushes;
    s.mean_peak_linear_cm /= s.pushes;
  }
  s.mean_root_force_pct_bw = tracking_ticks > 0 ? force_sum / static_cast<double>(tracking_ticks) : 0.0;
  s.median_recover_s = median(times);
  force_sum = 0.0;
  tracking_ticks = 0;
  for (const Outcome* u : unpushed) {
    force_sum += u->root_force_sum_pct_bw;
    tracking_ticks += u->tracking_ticks;
    ++s.unpushed;
    s.unpushed_stayed_tracking += !u->left_tracking;
    s.unpushed_fell += u->fell;
    s.unpushed_divergence_events += u->divergence_events;
  }
  s.unpushed_mean_root_force_pct_bw = tracking_ticks > 0 ? force_sum / static_cast<double>(tracking_ticks) : 0.0;
  return s;
}

std::string fmt(const char* format, double v) {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

nlohmann::json outcome_json(const Outcome& p) {
  return {{"left_tracking", p.left_tracking},
          {"fell", p.fell},
          {"knockdowns", p.knockdowns},
          {"getups", p.getups},
          {"lifts", p.lifts},
          {"back", p.back},
          {"recover_s", p.recover_s >= 0.0 ? nlohmann::json(p.recover_s) : nlohmann::json(nullptr)},
          {"peak_angular_deg", p.peak_angular_deg},
          {"peak_angular_body", std::string(human_body_name(p.peak_angular_body))},
          {"peak_linear_cm", p.peak_linear_cm},
          {"peak_linear_body", std::string(human_body_name(p.peak_linear_body))},
          {"mean_root_force_pct_bw", p.mean_root_force_pct_bw},
          {"tracking_ticks", p.tracking_ticks},
          {"peak_root_force_pct_bw", p.peak_root_force_pct_bw},
          {"divergence_events", p.divergence_events},
          {"divergence_events_in", {{"tracking", p.divergence_events_in[0]},
                                    {"unpinned", p.divergence_events_in[1]},
                                    {"recovering", p.divergence_events_in[2]},
                                    {"dead", p.divergence_events_in[3]}}},
          {"last_event", p.last_event},
          {"ticks", p.ticks}};
}

void check(const PushStudyOptions& o) {
  auto positive = [](double v, const char* option) {
    if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument(std::string(option) + ": expected a positive number");
  };
  if (o.pushes < 1) throw std::invalid_argument("--pushes: expected one or more pushes");
  positive(o.min_ns, "--push-min");
  positive(o.max_ns, "--push-max");
  if (o.max_ns < o.min_ns) throw std::invalid_argument("--push-max: less than --push-min");
  positive(o.push_s, "--push-seconds");
  positive(o.after_s, "--after");
  positive(o.band_deg, "--band-deg");
  positive(o.band_cm, "--band-cm");
  positive(o.band_hold_s, "--band-hold");
  positive(o.budget_force, "--budget-force");
  positive(o.budget_moment, "--budget-moment");
  if (!(o.max_seconds >= 0.0)) throw std::invalid_argument("--max-seconds: expected 0 (whole clips) or more");
  if (o.band_hold_s > o.after_s) throw std::invalid_argument("--band-hold: longer than --after");
  parse_root_modes(o.root_modes);
}

}  // namespace

int run_push_study(const PushStudyOptions& o) {
  check(o);
  const std::vector<RootMode> roots = parse_root_modes(o.root_modes);
  EvaluationConfig config = evaluation_config(o.run);
  if (config.scales.size() != 1) throw std::invalid_argument("--scales: the push study runs one scale");
  config.motion.contact.enabled = true;  // the pushes knock the character onto a ground
  std::vector<Controller> controllers = {Controller::paper};
  if (o.run.contact_aware) controllers.push_back(Controller::aware);

  // The get-up clips: a folder that was named must hold them.
  const bool named = !o.getup_dir.empty();
  const std::filesystem::path dir = named ? std::filesystem::path(o.getup_dir) : std::filesystem::path("../shared/mocap/deepmimic-extra");
  std::optional<GetUpMotions> getups;
  if (const std::string missing = missing_getup_clip(dir); missing.empty()) {
    getups = load_getup_clips(dir, o.run.rate_hz);
  } else if (named) {
    throw std::invalid_argument("--getup-dir: " + dir.string() + " does not hold " + missing);
  } else {
    std::fprintf(stderr, "pdtrack: no get-up clips in %s: fallen characters are lifted back by the root\n",
                 dir.string().c_str());
  }

  std::vector<Clip> clips = load_run_clips(o.run);
  for (Clip& c : clips) {
    const auto keep = static_cast<size_t>(std::lround(o.max_seconds * c.motion.rate_hz)) + 1;
    if (o.max_seconds > 0 && c.motion.frames.size() > keep) c.motion.frames.resize(keep);
  }
  std::vector<Setting> settings;
  for (const Controller c : controllers)
    for (const ErrorMethod m : config.methods)
      for (const RootMode r : roots) settings.push_back({c, m, r});

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::shared_ptr<const TrackedMotion>> prepared(clips.size());
  std::vector<std::vector<Push>> pushes(clips.size());
  parallel_for(clips.size(), config.threads, [&](size_t c) {
    prepared[c] = prepare_motion(clips[c].motion, motion_options(config.scales.front(), config));
    pushes[c] = make_pushes(o, prepared[c]->duration_s(), clip_seed(o.seed, clips[c].name));
  });
  const double h = 1.0 / o.run.rate_hz;
  const int after_ticks = static_cast<int>(std::lround(o.after_s / h));
  const GetUpMotions* g = getups ? &*getups : nullptr;

  // The unpushed reference runs (clip-major, then setting), as long as the
  // longest pushed run of their clip.
  const size_t n_settings = settings.size();
  const auto n_pushes = static_cast<size_t>(o.pushes);
  const size_t total = clips.size() * n_settings * (n_pushes + 1);
  std::atomic<size_t> done{0};
  Progress bar("pdtrack stress --pushes");
  std::vector<Outcome> unpushed(clips.size() * n_settings);
  std::vector<Reference> references(unpushed.size());
  parallel_for(unpushed.size(), config.threads, [&](size_t j) {
    const size_t c = j / n_settings;
    int ticks = 0;
    for (const Push& p : pushes[c]) ticks = std::max(ticks, static_cast<int>(std::lround(p.at_s / h)) + after_ticks);
    unpushed[j] = simulate(prepared[c], tracker_settings(settings[j % n_settings], config, o), config.solver, g, o, nullptr, ticks,
                           nullptr, &references[j]);
    bar.update(++done, total);
  });
  // The pushed runs (clip, setting, push).
  std::vector<Outcome> pushed(unpushed.size() * n_pushes);
  parallel_for(pushed.size(), config.threads, [&](size_t j) {
    const size_t run = j / n_pushes, c = run / n_settings;
    const Push& p = pushes[c][j % n_pushes];
    const int ticks = static_cast<int>(std::lround(p.at_s / h)) + after_ticks;
    pushed[j] = simulate(prepared[c], tracker_settings(settings[run % n_settings], config, o), config.solver, g, o, &p, ticks,
                         &references[run], nullptr);
    bar.update(++done, total);
  });
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // ---- the tables and the JSON
  const int bins = std::min(4, o.pushes);
  std::vector<Summary> summaries;
  for (size_t s = 0; s < n_settings; ++s) {
    std::vector<const Outcome*> p, u;
    std::vector<const Push*> which;
    for (size_t c = 0; c < clips.size(); ++c) {
      u.push_back(&unpushed[c * n_settings + s]);
      for (size_t k = 0; k < n_pushes; ++k) {
        p.push_back(&pushed[(c * n_settings + s) * n_pushes + k]);
        which.push_back(&pushes[c][k]);
      }
    }
    summaries.push_back(summarize(p, which, u, o.pushes, bins));
  }

  std::string md;
  char line[1024];
  const double budget_force = o.budget_force, budget_moment = o.budget_moment;
  std::snprintf(line, sizeof line,
                "Push study: %zu clips (the first %g s of each), %d pushes per clip from %g to %g N s (evenly; each a "
                "constant force for %g s at the centre of mass of a random body, at a random time in [1 s, the clip's "
                "end - 1 s], in a random horizontal direction; seed %u), each simulated for %g s after the push, in "
                "contact mode at scale %g; limited root %g m g and %g m g x 1 m; get-up clips: %s; state events: %s. Survived: the "
                "pelvis never came below half the desired pelvis's height above the floor. Recovered: "
                "tracking and within %g deg and %g cm of the unpushed run's largest body error at the same clip "
                "frame, from then to the end (at least %g s).\n\n",
                clips.size(), o.max_seconds, o.pushes, o.min_ns, o.max_ns, o.push_s, o.seed, o.after_s,
                config.scales.front(), budget_force, budget_moment, getups ? "yes" : "no (lifted by the root)",
                o.state_events ? "on" : "off (a push never unpins)", o.band_deg, o.band_cm, o.band_hold_s);
  md += line;
  md += "| controller | method | root | unpushed: stayed tracking / fell | pushes | stayed tracking | survived | "
        "knockdowns | falls | get-ups | lifts | back at the end | recovered | median time to the band (s) | mean peak "
        "error (deg / cm) | root force while tracking, mean (% m g) | peak root force (% m g) | divergence events |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (size_t s = 0; s < n_settings; ++s) {
    const Summary& r = summaries[s];
    const double n = std::max(1, r.pushes);
    std::snprintf(line, sizeof line,
                  "| %s | %s | %s | %d of %d / %d | %d | %.2f | %.2f | %d | %d | %d | %d | %d | %d | %s | %.1f / %.1f | "
                  "%.1f | %.0f | %d |\n",
                  to_string(settings[s].controller), std::string(to_string(settings[s].method)).c_str(),
                  root_name(settings[s].root), r.unpushed_stayed_tracking, r.unpushed, r.unpushed_fell, r.pushes,
                  r.stayed_tracking / n, r.survived / n, r.knockdowns, r.falls, r.getups, r.lifts, r.back, r.recovered,
                  r.median_recover_s >= 0.0 ? fmt("%.2f", r.median_recover_s).c_str() : "-", r.mean_peak_angular_deg,
                  r.mean_peak_linear_cm, r.mean_root_force_pct_bw, r.peak_root_force_pct_bw,
                  r.divergence_events + r.unpushed_divergence_events);
    md += line;
  }
  // Survival by size: the pushes' ranks in `bins` equal groups.
  md += "\nSurvived, by impulse (N s; the pushes' sizes in " + std::to_string(bins) + " groups):\n\n";
  md += "| controller | method | root |";
  std::string rule = "|---|---|---|";
  for (int b = 0; b < bins; ++b) {
    int first = o.pushes, last = -1;
    for (int k = 0; k < o.pushes; ++k)
      if (bin_of(k, o.pushes, bins) == b) first = std::min(first, k), last = std::max(last, k);
    const Push& a = pushes.front()[static_cast<size_t>(first)];
    const Push& z = pushes.front()[static_cast<size_t>(last)];
    md += " " + fmt("%.0f", a.impulse_ns) + "-" + fmt("%.0f", z.impulse_ns) + " |";
    rule += "---|";
  }
  md += "\n" + rule + "\n";
  for (size_t s = 0; s < n_settings; ++s) {
    const Summary& r = summaries[s];
    md += std::string("| ") + to_string(settings[s].controller) + " | " + std::string(to_string(settings[s].method)) +
          " | " + root_name(settings[s].root) + " |";
    for (int b = 0; b < bins; ++b) {
      const auto u = static_cast<size_t>(b);
      md += " " + std::to_string(r.survived_by_bin[u]) + " / " + std::to_string(r.pushes_by_bin[u]) + " |";
    }
    md += "\n";
  }
  int divergences = 0;
  long long ticks = 0;
  for (const Outcome& u : unpushed) divergences += u.divergence_events, ticks += u.ticks;
  for (const Outcome& p : pushed) divergences += p.divergence_events, ticks += p.ticks;
  const int threads = std::max(1, std::min<int>(config.threads, static_cast<int>(pushed.size())));
  std::snprintf(line, sizeof line,
                "\n%zu clips x %zu settings x (%d pushes + 1 unpushed): %zu runs, %lld ticks in %.1f s on %d threads; "
                "divergence events: %d\n",
                clips.size(), n_settings, o.pushes, pushed.size() + unpushed.size(), ticks, wall_s, threads, divergences);
  const std::string timing = line;

  nlohmann::json j;
  j["config"] = config_json(config);
  j["study"] = {{"root_modes", nlohmann::json::array()},
                {"controllers", nlohmann::json::array()},
                {"pushes", o.pushes},
                {"min_ns", o.min_ns},
                {"max_ns", o.max_ns},
                {"push_s", o.push_s},
                {"seed", o.seed},
                {"max_seconds", o.max_seconds},
                {"after_s", o.after_s},
                {"band_deg", o.band_deg},
                {"band_cm", o.band_cm},
                {"band_hold_s", o.band_hold_s},
                {"budget_force_mg", o.budget_force},
                {"budget_moment_mg_m", o.budget_moment},
                {"getup_clips", getups.has_value()},
                {"state_events", o.state_events},
                {"size_bins", bins}};
  for (const RootMode r : roots) j["study"]["root_modes"].push_back(root_name(r));
  for (const Controller c : controllers) j["study"]["controllers"].push_back(to_string(c));
  j["clips"] = nlohmann::json::array();
  for (const Clip& c : clips) j["clips"].push_back(c.name);
  j["rows"] = nlohmann::json::array();
  for (size_t s = 0; s < n_settings; ++s) {
    const Summary& r = summaries[s];
    j["rows"].push_back({{"controller", to_string(settings[s].controller)},
                         {"method", std::string(to_string(settings[s].method))},
                         {"root", root_name(settings[s].root)},
                         {"pushes", r.pushes},
                         {"stayed_tracking", r.stayed_tracking},
                         {"survived", r.survived},
                         {"knockdowns", r.knockdowns},
                         {"falls", r.falls},
                         {"getups", r.getups},
                         {"lifts", r.lifts},
                         {"back", r.back},
                         {"recovered", r.recovered},
                         {"median_recover_s", r.median_recover_s >= 0.0 ? nlohmann::json(r.median_recover_s) : nlohmann::json(nullptr)},
                         {"mean_peak_angular_deg", r.mean_peak_angular_deg},
                         {"mean_peak_linear_cm", r.mean_peak_linear_cm},
                         {"mean_root_force_pct_bw", r.mean_root_force_pct_bw},
                         {"peak_root_force_pct_bw", r.peak_root_force_pct_bw},
                         {"divergence_events", r.divergence_events + r.unpushed_divergence_events},
                         {"survived_by_bin", r.survived_by_bin},
                         {"pushes_by_bin", r.pushes_by_bin},
                         {"unpushed", {{"runs", r.unpushed},
                                       {"stayed_tracking", r.unpushed_stayed_tracking},
                                       {"fell", r.unpushed_fell},
                                       {"mean_root_force_pct_bw", r.unpushed_mean_root_force_pct_bw},
                                       {"divergence_events", r.unpushed_divergence_events}}}});
  }
  j["runs"] = nlohmann::json::array();
  for (size_t c = 0; c < clips.size(); ++c)
    for (size_t s = 0; s < n_settings; ++s) {
      const size_t run = c * n_settings + s;
      auto head = [&](nlohmann::json x) {
        x["clip"] = clips[c].name;
        x["controller"] = to_string(settings[s].controller);
        x["method"] = std::string(to_string(settings[s].method));
        x["root"] = root_name(settings[s].root);
        return x;
      };
      nlohmann::json u = head(outcome_json(unpushed[run]));
      u["push"] = nullptr;
      j["runs"].push_back(u);
      for (size_t k = 0; k < n_pushes; ++k) {
        const Push& p = pushes[c][k];
        nlohmann::json x = head(outcome_json(pushed[run * n_pushes + k]));
        x["push"] = {{"index", p.index},
                     {"impulse_ns", p.impulse_ns},
                     {"body", std::string(human_body_name(p.body))},
                     {"at_s", p.at_s},
                     {"direction_world", {p.direction_world.x, p.direction_world.y, p.direction_world.z}}};
        j["runs"].push_back(x);
      }
    }
  j["divergence_events"] = divergences;
  j["simulated_ticks"] = ticks;
  j["timing"] = {{"wall_s", wall_s}, {"threads", threads}};

  std::printf("%s%s", md.c_str(), timing.c_str());
  if (!o.markdown_file.empty()) write_text_file(o.markdown_file, md);
  if (!o.json_file.empty()) write_text_file(o.json_file, j.dump(1) + "\n");
  return divergences == 0 ? 0 : 1;
}

}  // namespace pdtrack::cli
