#include "run_options.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "cli11_numbers.hpp"

namespace pdtrack::cli {
namespace {

// The library's parse_* messages, prefixed with the option they came from.
template <class Parse>
auto parse_option(const std::string& option, Parse parse) {
  try {
    return parse();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(option + ": " + e.what());
  }
}

}  // namespace

void add_run_options(CLI::App& sub, RunOptions& o) {
  sub.add_option("motion", o.inputs, "Motion files, rigs or folders (default: the project's default motion)");
  sub.add_option("--methods", o.methods, "Comma-separated: local,world,lincomp,ffcomp")->capture_default_str();
  sub.add_option("--scales", o.scales, "Comma-separated scale factors of the simulated model")->capture_default_str();
  sub.add_option("--beta", o.beta, "Compensation weight (Linear and feed-forward Compensation)")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  sub.add_option("--kp", o.kp, "Proportional gain (kv = 2 sqrt(kp))")->check(cli11::positive_number)->capture_default_str();
  sub.add_option("--reference", o.reference, "World method's reference frame: world or root")->capture_default_str();
  sub.add_option("--rate", o.rate_hz, "Simulation and resampling rate (Hz)")->check(CLI::Range(10.0, 10000.0))->capture_default_str();
  sub.add_option("--differences", o.differences, "Desired-motion differences: paper (forward) or aligned")->capture_default_str();
  sub.add_option("--velocity", o.velocity, "Measured velocities: backward_difference (the paper's) or simulator")->capture_default_str();
  sub.add_option("--model-error", o.model_error_pct, "Controller's masses/inertias off by +-PCT per body (seeded)")
      ->check(CLI::Range(0.0, 90.0));
  sub.add_flag("--lowpass", o.lowpass, "Low-pass the capture at 6 Hz before resampling (the paper's processing)");
  sub.add_option("--start", o.start, "Trim: start (seconds, or frames with an f suffix; BVH default 0.1 s)");
  sub.add_option("--end", o.end, "Trim: end (seconds, or frames with an f suffix)");
  sub.add_flag("--frames-from-data", o.frames_from_data,
               "A BVH whose Frames: line disagrees with its data: read the data, with a warning (default: refused)");
  sub.add_option("--map", o.map_file, "Skeleton map file (default: chosen by joint names)");
  sub.add_option("--subject", o.subject_file, "Subject file for girths and widths (default: the built-in subject)");
  sub.add_flag("--contact", o.contact,
               "Contact mode: collision shapes and self-collision, on a ground at each clip's fitted floor "
               "(eval: beside the paper's isolated tables)");
  sub.add_flag("--contact-aware", o.contact_aware,
               "With --contact: the contact-aware controller too (the ground carries the body, the root the residual)");
  sub.add_flag("--plant-feet", o.plant_feet,
               "Contact mode: the desired feet held still and flat on the fitted floor while planted, the legs bent "
               "to them (footskate clean-up; docs/contact-control.md)");
  sub.add_option("--animation", o.animation, "Rigs: only the animation of this name (default: every animation)");
  sub.add_option("--character", o.character, "A rig whose fitted character every clip drives (docs/rigs.md)");
  sub.add_flag("--force", o.force, "Overwrite existing output files");
  sub.add_option("--threads", o.threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 256));
  sub.add_option("--solver-iterations", o.solver_iterations, "Contact mode: Bullet's contact solver iterations per step")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sub.add_flag("--solver-warm-start,!--no-solver-warm-start", o.solver_warm_start,
               "Contact mode: multibody contacts start from the last step's impulses (docs/contact-control.md)");
  sub.add_option("--max-angular-speed", o.max_angular_speed_rad_s,
                 "Every body's world angular speed held to this before each tick (rad/s; 0: off; docs/reliability.md)")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  sub.add_option("--max-sole-tilt", o.max_sole_tilt_deg,
                 "Contact-aware: a foot is planned while its sole is within this of the ground's plane (deg; "
                 "docs/contact-control.md)")
      ->check(CLI::Range(0.0, 89.9))
      ->capture_default_str();
  sub.add_option("--still-speed", o.still_m_s,
                 "Contact-aware: a foot is planned while its sole's centre moves slower than this (m/s; "
                 "docs/contact-control.md)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  sub.add_option("--min-sink-fraction", o.min_sink_fraction,
                 "Contact-aware: plan only forces each point, pushed alone, still sinks under at this fraction of a "
                 "normal push (negative: off, the full friction pyramids; docs/contact-control.md)")
      ->check(CLI::Range(-1.0, 0.99))
      ->capture_default_str();
}

double parse_number(const std::string& text, const std::string& option) {
  if (const std::string error = cli11::finite_number_error(text); !error.empty())
    throw std::invalid_argument(option + ": " + error);
  return std::stod(text);
}

double check_scale(double v, const std::string& option) {
  if (!(v > 0.1 && v < 10)) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    throw std::invalid_argument(option + ": '" + text + "' is not a scale in (0.1, 10)");
  }
  return v;
}

int default_thread_count() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

EvaluationConfig evaluation_config(const RunOptions& o) {
  EvaluationConfig c;
  c.methods = parse_option("--methods", [&] { return parse_methods(o.methods); });
  c.scales.clear();
  for (const auto& s : split_commas(o.scales)) c.scales.push_back(check_scale(parse_number(s, "--scales"), "--scales"));
  if (c.scales.empty()) throw std::invalid_argument("--scales: expected one or more scale factors");
  c.settings.error.beta = o.beta;
  c.settings.gains = Gains::critically_damped(o.kp);
  c.settings.error.reference = parse_option("--reference", [&] { return parse_reference_frame(o.reference); });
  c.settings.velocity = parse_option("--velocity", [&] { return parse_velocity_source(o.velocity); });
  c.motion.differences = parse_option("--differences", [&] { return parse_differences(o.differences); });
  c.motion.model_error_fraction = o.model_error_pct / 100.0;
  c.motion.contact.enabled = o.contact || o.contact_aware;
  c.motion.contact.plant_feet = o.plant_feet;
  c.threads = o.threads > 0 ? o.threads : default_thread_count();
  c.solver.iterations = o.solver_iterations;
  c.solver.warm_start = o.solver_warm_start;
  c.settings.max_angular_speed_rad_s = o.max_angular_speed_rad_s;
  c.settings.contact.max_sole_tilt_deg = o.max_sole_tilt_deg;
  c.settings.contact.still_m_s = o.still_m_s;
  c.settings.contact.min_sink_fraction = o.min_sink_fraction;
  input_options(o);  // the trim too is checked before any clip is loaded
  return c;
}

InputOptions input_options(const RunOptions& o) {
  InputOptions in;
  in.motion.rate_hz = o.rate_hz;
  in.motion.lowpass = o.lowpass;
  in.motion.bvh_frames_from_data = o.frames_from_data;
  in.motion.map_file = o.map_file;
  in.motion.subject_file = o.subject_file;
  in.motion.animation = o.animation;
  in.character = o.character;
  in.start = parse_option("--start", [&] { return parse_time_point(o.start); });
  in.end = parse_option("--end", [&] { return parse_time_point(o.end); });
  return in;
}

std::vector<Clip> load_run_clips(const RunOptions& o) { return load_clips(expand_inputs(o.inputs), input_options(o)); }

}  // namespace pdtrack::cli
