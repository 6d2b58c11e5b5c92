#pragma once
// The paper's evaluation (sec. 4-5): every clip tracked by every method at
// every scale, errors measured at every step against theta, aggregated over
// the combined sequence of clips.
#include <functional>
#include <string>
#include <vector>

#include "pdtrack/motion.hpp"
#include "pdtrack/tracker.hpp"
#include "pdtrack/tracking_metrics.hpp"

namespace pdtrack::cli {

struct EvaluationConfig {
  std::vector<ErrorMethod> methods = {ErrorMethod::local, ErrorMethod::world, ErrorMethod::linear_compensation};
  std::vector<double> scales = {1.0, 1.1};
  double beta = 1.0;
  double kp = 200.0;  // kv = 2 sqrt(kp)
  ReferenceFrame reference = ReferenceFrame::world;
  Differences differences = Differences::paper;
  VelocitySource velocity = VelocitySource::backward_difference;
  double model_error_fraction = 0.0;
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
  MaxLocation max_angular_at, max_linear_at;  // over all bodies
  // steps x body_count, step-major (kept when EvaluationConfig::keep_errors).
  std::vector<float> angular_deg, linear_cm;
};

// The tracker options of one run of `config` (its gains, differences, model error, ...).
TrackerOptions run_options(ErrorMethod method, double scale, const EvaluationConfig& config);

// One clip, one method, one scale (the prepared motion's): simulate the
// whole clip from its first frame. `motion` is prepared with
// run_options(..., scale, config) and may be shared by the runs of the
// other methods.
Run simulate(const std::shared_ptr<const TrackedMotion>& motion, size_t clip_index, ErrorMethod method,
             const EvaluationConfig& config);

// All runs, in a fixed order (scale, method, clip), spread over config.threads
// threads; results do not depend on the thread count. `progress` (optional)
// is called with (runs done, runs total) from the worker threads.
std::vector<Run> evaluate(const std::vector<Clip>& clips, const EvaluationConfig& config,
                          const std::function<void(size_t, size_t)>& progress = {});

// The combined sequence of all clips for one method and scale.
struct Aggregate {
  ErrorMethod method;
  double scale;
  TrackingStats stats;
  long long steps = 0;
  MaxLocation max_angular_at, max_linear_at;
};
std::vector<Aggregate> aggregate(const std::vector<Run>& runs, const EvaluationConfig& config);

}  // namespace pdtrack::cli
