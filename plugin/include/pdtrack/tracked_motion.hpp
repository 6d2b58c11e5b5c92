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
//
// The feed-forward compensation method tracks theta*, the desired motion
// retargeted to the simulated model (docs/methods.md). It depends on beta,
// so it is made on the first request for a beta and shared by the trackers
// that hold it (a crowd pays for one), and freed when none does; a motion
// no tracker follows with that method never holds one.
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "pdtrack/model.hpp"
#include "pdtrack/motion.hpp"
#include "pdtrack/settings.hpp"

namespace pdtrack {

class Trajectory;     // control/trajectory.hpp (internal)
class DesiredMotion;  // tracker/desired_motion.hpp (internal): a trajectory and the guard's verdicts
struct ContactModel;  // tracker/contact_model.hpp (internal)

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
  // theta, the desired motion, on trajectory_model().
  const Trajectory& trajectory() const;
  // World poses of the desired motion at frame n (trajectory_model()'s bodies).
  void desired_poses(int n, std::span<BodyPose> poses) const;

  // Contact mode (options().contact.enabled): the floor fitted to the
  // desired motion's planted feet, and the verdict on every pair of bodies
  // for self-collision. Without contact mode: a default FloorFit, no pairs.
  bool contact_mode() const { return contact_ != nullptr; }
  FloorFit floor() const;
  std::span<const PairVerdict> self_collision_pairs() const;
  const ContactModel* contact_model() const { return contact_.get(); }

  // The guard's verdict on frame n's desired sample (finite, within
  // TrackerGuardLimits), and what is wrong with it when it is not.
  bool frame_valid(int n) const;
  std::string frame_problem(int n) const;
  // The valid frame nearest to n (the later one on a tie), or -1 if none.
  int nearest_valid_frame(int n) const;

  // theta with its verdicts, and theta* at `beta` (in [0, 1]) for
  // ErrorMethod::feedforward_compensation: theta itself when the simulated
  // model's joint offsets are the trajectory model's (scale 1) or beta = 0,
  // where theta* = theta. Thread-safe; computed at most once per beta while
  // some holder keeps it; called when a tracker's settings change, never
  // per tick.
  const std::shared_ptr<const DesiredMotion>& desired() const { return desired_; }
  std::shared_ptr<const DesiredMotion> feedforward_compensated(double beta) const;
  // True when the simulated model's dimensions are the trajectory model's.
  bool same_dimensions() const { return same_dimensions_; }

 private:
  TrackedMotionOptions options_;
  Model original_, simulated_, controller_;
  std::shared_ptr<const DesiredMotion> desired_;
  bool same_dimensions_;
  // theta* by beta, for as long as a tracker holds it.
  mutable std::mutex compensated_mutex_;
  mutable std::vector<std::pair<double, std::weak_ptr<const DesiredMotion>>> compensated_;
  std::unique_ptr<const ContactModel> contact_;  // contact mode only
};

// Builds a TrackedMotion to share between trackers.
std::shared_ptr<const TrackedMotion> prepare_motion(const RetargetedMotion& motion,
                                                    const TrackedMotionOptions& options = {});

}  // namespace pdtrack
