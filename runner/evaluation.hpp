#pragma once
// The paper's evaluation (sec. 4-5): every clip tracked by every method at
// every scale, errors measured at every step against theta, aggregated over
// the combined sequence of clips.
#include <functional>
#include <string>
#include <vector>

#include "pdtrack/motion.hpp"
#include "pdtrack/tracker.hpp"
#include "control/tracking_metrics.hpp"
#include "control/trajectory.hpp"
#include "tracker/contact_metrics.hpp"

namespace pdtrack::cli {

struct EvaluationConfig {
  std::vector<ErrorMethod> methods = {ErrorMethod::local, ErrorMethod::world, ErrorMethod::linear_compensation};
  std::vector<double> scales = {1.0, 1.1};
  TrackerSettings settings;     // every run's; each run sets its own error.method
  TrackedMotionOptions motion;  // every clip's; each scale sets its own scale
  ContactSolverSettings solver;  // every run's world's
  int threads = 1;
  bool keep_errors = false;  // per-step, per-body errors (for --csv and --exr)
};

struct Clip {
  std::string name;  // file name, for reports
  RetargetedMotion motion;
};

// Where a maximum was seen: the run's clip, the step and the body.
struct MaxLocation {
  size_t clip = 0;
  int step = 0;
  int body = 0;
};

struct Run {
  size_t clip = 0;
  ErrorMethod method = ErrorMethod::local;
  double scale = 1.0;
  int steps = 0;
  TrackingStats stats;
  int divergence_events = 0;
  long long angular_speed_clamped_ticks = 0;  // TrackerStatus's: ticks the angular speed limit acted
  MaxLocation max_angular_at, max_linear_at;  // over all bodies
  ContactTotals contact;                      // contact mode only (ticks == 0 in isolation)
  // steps x body_count, step-major (kept when EvaluationConfig::keep_errors).
  std::vector<float> angular_deg, linear_cm;
};

// The settings of one run of `config`: config.settings with `method`.
TrackerSettings run_settings(ErrorMethod method, const EvaluationConfig& config);
// The motion options of the runs at `scale`: config.motion at that scale.
TrackedMotionOptions motion_options(double scale, const EvaluationConfig& config);

// One clip, one method, one scale (the prepared motion's): simulate the
// whole clip from its first frame. In contact mode, on a ground at the
// motion's fitted floor, with the contact measures of every tick. `motion` is prepared with
// motion_options(scale, config) and may be shared by the runs of the
// other methods.
Run simulate(const std::shared_ptr<const TrackedMotion>& motion, size_t clip_index, ErrorMethod method,
             const EvaluationConfig& config);

// All runs, in a fixed order (scale, method, clip), spread over config.threads
// threads; results do not depend on the thread count. `progress` (optional)
// is called with (runs done, runs total) from the worker threads.
// `prepared` (optional) receives the prepared motions, clip-major within
// each scale (index scale * clips + clip): their floors and self-collision
// verdicts, for the report.
std::vector<Run> evaluate(const std::vector<Clip>& clips, const EvaluationConfig& config,
                          const std::function<void(size_t, size_t)>& progress = {},
                          std::vector<std::shared_ptr<const TrackedMotion>>* prepared = nullptr);

// The combined sequence of all clips for one method and scale.
struct Aggregate {
  ErrorMethod method;
  double scale;
  TrackingStats stats;
  long long steps = 0;
  MaxLocation max_angular_at, max_linear_at;
  ContactTotals contact;
};
std::vector<Aggregate> aggregate(const std::vector<Run>& runs, const EvaluationConfig& config);

}  // namespace pdtrack::cli
