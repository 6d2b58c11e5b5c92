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
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "pdtrack/model.hpp"
#include "pdtrack/motion.hpp"
#include "pdtrack/settings.hpp"

namespace pdtrack {

class Trajectory;  // control/trajectory.hpp (internal)

class TrackedMotion {
 public:
  // Throws std::invalid_argument when the motion has fewer than 3 frames or
  // no frame the guard accepts.
  explicit TrackedMotion(const RetargetedMotion& motion, const TrackedMotionOptions& options = {});
  ~TrackedMotion();
  TrackedMotion(const TrackedMotion&) = delete;
  TrackedMotion& operator=(const TrackedMotion&) = delete;

  const TrackedMotionOptions& options() const { return options_; }
  double rate_hz() const;
  int frame_count() const;
  double duration_s() const;
  const Model& trajectory_model() const { return original_; }
  const Model& simulated_model() const { return simulated_; }
  const Model& controller_model() const { return controller_; }
  const Trajectory& trajectory() const { return *trajectory_; }
  // World poses of the desired motion at frame n (trajectory_model()'s bodies).
  void desired_poses(int n, std::span<BodyPose> poses) const;

  // The guard's verdict on frame n's desired sample (finite, within
  // TrackerGuardLimits), and what is wrong with it when it is not.
  bool frame_valid(int n) const { return valid_[static_cast<size_t>(n)] != 0; }
  std::string frame_problem(int n) const;
  // The valid frame nearest to n (the later one on a tie), or -1 if none.
  int nearest_valid_frame(int n) const;

 private:
  TrackedMotionOptions options_;
  Model original_, simulated_, controller_;
  std::unique_ptr<const Trajectory> trajectory_;
  std::vector<char> valid_;  // per frame
};

// Builds a TrackedMotion to share between trackers.
std::shared_ptr<const TrackedMotion> prepare_motion(const RetargetedMotion& motion,
                                                    const TrackedMotionOptions& options = {});

}  // namespace pdtrack
