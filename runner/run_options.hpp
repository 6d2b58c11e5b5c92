#pragma once
// The options `pdtrack eval`, `sweep` and `stress` share: one block, one set
// of defaults, one parser with one set of messages (docs/runner.md). Each
// command adds its own options beside it (eval's outputs, sweep's --param,
// stress's disturbances).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "evaluation.hpp"
#include "motion_inputs.hpp"

namespace pdtrack::cli {

struct RunOptions {
  std::vector<std::string> inputs;  // motion files or folders; none: the project's default motion
  std::string methods = "local,world,lincomp";
  std::string scales = "1.0,1.1";
  double beta = 1.0, kp = 200.0, rate_hz = 100.0, model_error_pct = 0.0;
  std::string reference = "world", differences = "paper", velocity = "backward_difference";
  std::string start, end;  // trim: seconds ("1.5", "1.5s") or source frames ("12f")
  bool lowpass = false, force = false;
  bool frames_from_data = false;  // MotionOptions::bvh_frames_from_data
  bool contact = false;  // contact mode: the ground at each clip's fitted floor, shapes, self-collision
  bool contact_aware = false;  // and the contact-aware controller beside the paper's
  bool plant_feet = false;     // contact mode tracks the desired motion with its planted feet cleaned up
  std::string map_file, subject_file;
  std::string animation, character;  // rigs: only this animation; every clip on this rig's character (docs/rigs.md)
  int threads = 0;  // 0: every core (default_thread_count)
  int solver_iterations = ContactSolverSettings{}.iterations;  // Bullet's contact solver (pdtrack/physics_world.hpp)
  bool solver_warm_start = ContactSolverSettings{}.warm_start;
  double max_angular_speed_rad_s = TrackerSettings{}.max_angular_speed_rad_s;  // 0: off (docs/reliability.md)
  double max_sole_tilt_deg = ContactControl{}.max_sole_tilt_deg;  // the contact-aware plan's flat-sole rule
  double still_m_s = ContactControl{}.still_m_s;                  // and its stillness rule
  double min_sink_fraction = ContactControl{}.min_sink_fraction;  // its cones cut to unrefusable forces (< 0: off)
};

// Registers the block on `command`, with `options`' current values as the
// defaults (a command may change a default first: sweep and stress run one
// scale). The values land in `options` when the command line is parsed.
void add_run_options(CLI::App& command, RunOptions& options);

// The evaluation the options ask for, checked before anything is loaded:
// throws std::invalid_argument naming the option ("--scales: ...").
EvaluationConfig evaluation_config(const RunOptions& options);

// How the clips are read (rate, low-pass, map, subject, trim).
InputOptions input_options(const RunOptions& options);

// Every clip the options name, loaded with input_options (the default
// motion when none is named); throws on the first bad file, naming it.
std::vector<Clip> load_run_clips(const RunOptions& options);

// The worker threads when --threads is not given: every core.
int default_thread_count();

// "1.5" as a number, or std::invalid_argument "OPTION: 'TEXT' is not a
// number" (or "a finite number": cli11::finite_number_error).
double parse_number(const std::string& text, const std::string& option);

// A simulated model's scale: in (0.1, 10), else std::invalid_argument naming `option`.
double check_scale(double scale, const std::string& option);

}  // namespace pdtrack::cli
