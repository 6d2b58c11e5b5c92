#pragma once
// A motion made ready to track: the tracker's immutable half, as Model is to
// State. It holds the model the motion was captured for (the trajectory's,
// scale 1), the simulated model (at `scale`), the controller's model (the
// simulated one, or a perturbed copy for the model-error study), the
// trajectory with its finite differences, and which of its frames the
// divergence guard lets a tracker follow.
//
// Build it once and share it between trackers (std::shared_ptr): a crowd
// playing one clip pays for one trajectory (~3.4 KB a frame, 1.4 MB for 4 s
// of 100 Hz motion) and one set of models, not one per character; and the
// guard's check of every desired frame runs once here, not on every tick.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pdtrack/model.hpp"
#include "pdtrack/motion.hpp"
#include "pdtrack/trajectory.hpp"

namespace pdtrack {

// What a TrackedMotion is built with (TrackerOptions has the same fields).
struct TrackedMotionOptions {
  double scale = 1.0;  // the simulated model's kinematic dimensions (paper: 1.0 and 1.1)
  Differences differences = Differences::paper;
  double model_error_fraction = 0.0;  // the controller's masses/inertias off by +-fraction
  std::uint64_t model_error_seed = 1;
};

class TrackedMotion {
 public:
  // Throws std::invalid_argument when the motion has fewer than 3 frames or
  // no frame the guard accepts.
  TrackedMotion(const RetargetedMotion& motion, const TrackedMotionOptions& options = {});

  const TrackedMotionOptions& options() const { return options_; }
  double rate_hz() const { return trajectory_.rate_hz(); }
  const Model& trajectory_model() const { return original_; }
  const Model& simulated_model() const { return simulated_; }
  const Model& controller_model() const { return controller_; }
  const Trajectory& trajectory() const { return trajectory_; }

  // The guard's verdict on frame n's desired sample (finite, within
  // TrackerGuardLimits), and what is wrong with it when it is not.
  bool frame_valid(int n) const { return valid_[static_cast<size_t>(n)] != 0; }
  std::string frame_problem(int n) const;
  // The valid frame nearest to n (the later one on a tie), or -1 if none.
  int nearest_valid_frame(int n) const;

 private:
  TrackedMotionOptions options_;
  Model original_, simulated_, controller_;
  Trajectory trajectory_;
  std::vector<char> valid_;  // per frame
};

}  // namespace pdtrack
