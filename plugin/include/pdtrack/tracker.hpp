#pragma once
// The drop-in tracker: owns a Bullet character, a controller and a
// trajectory, and tracks the motion from the physics loop's pre-tick
// callback with no other code from the game.
//
//   pdtrack::PhysicsWorld world;                                   // Bullet at 100 Hz
//   pdtrack::Tracker tracker(world, pdtrack::load_motion("data/motions/default_punch_kick.json"));
//   tracker.set_method(pdtrack::ErrorMethod::linear_compensation);
//   while (game_runs) world.advance(frame_seconds);                // the tracker runs every tick
//
// Many characters on one clip share its TrackedMotion (the models and the
// trajectory, tracked_motion.hpp):
//
//   auto prepared = pdtrack::prepare_motion(motion, options);
//   for (int k = 0; k < n; ++k) crowd.push_back(std::make_unique<pdtrack::Tracker>(world, prepared, options));
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "pdtrack/bullet_character.hpp"
#include "pdtrack/controller.hpp"
#include "pdtrack/measurement.hpp"
#include "pdtrack/motion.hpp"
#include "pdtrack/physics_world.hpp"
#include "pdtrack/tracked_motion.hpp"
#include "pdtrack/tracker_guard_limits.hpp"
#include "pdtrack/trajectory.hpp"

namespace pdtrack {

struct TrackerOptions {
  ErrorSettings error;
  Gains gains;
  // These four shape the TrackedMotion (tracked_motion.hpp); a tracker
  // given a shared one checks that they agree with it.
  double scale = 1.0;                 // the simulated model's kinematic dimensions (paper: 1.0 and 1.1)
  Differences differences = Differences::paper;
  double model_error_fraction = 0.0;  // the controller's model masses/inertias off by +-fraction
  std::uint64_t model_error_seed = 1;
  VelocitySource velocity = VelocitySource::backward_difference;
  // Restart at the first frame after the last; else, once the last frame
  // is reached, hold its pose at rest (zero velocity and acceleration).
  bool loop = false;
  // Per-joint torque limit (N m; the root's force in N): 0 = off (default).
  // A joint's torque vector (and the root's moment and force, each) is held
  // to this magnitude as a saturated actuator; the other joints' torques
  // account for the motion that leaves (tracker.cpp, docs/reliability.md).
  double torque_limit = 0.0;
  // Per-body overrides of torque_limit (body_count entries; empty = none; a
  // negative entry means "use torque_limit", 0 = no limit on that body).
  std::vector<double> torque_limit_per_body;
  // Where the divergence guard's log lines go; empty: stderr ("pdtrack: ...").
  std::function<void(const std::string& line)> log;
};

// What the game can read about the tracker's health (docs/reliability.md).
// The guard (docs/reliability.md): every tick checks the desired sample, the
// measured state and the computed torques for non-finite or absurd values
// (tracker_guard_limits) before anything reaches Bullet, and recovers:
//  - a bad target: the tick tracks the last valid desired pose, at rest;
//  - a bad measured state or torque: the character is put back on the
//    desired motion (its pose and velocity) and gets no torque this tick.
struct TrackerStatus {
  long long ticks = 0;
  int divergence_events = 0;  // ticks where a non-finite or absurd value was caught
  std::string last_event;     // a log line describing the last one
  long long last_event_tick = -1;      // status().ticks at the last event
  int held_targets = 0;                // ticks that tracked the last valid target instead of a bad one
  int resets = 0;                      // ticks that put the character back on the desired motion
  long long torque_limited_ticks = 0;  // ticks where torque_limit scaled down some joint's torque
};

// The TrackedMotion that `options` asks for (its scale, differences and model error).
TrackedMotionOptions tracked_motion_options(const TrackerOptions& options);
// Builds it, to share between trackers made with the same options.
std::shared_ptr<const TrackedMotion> prepare_motion(const RetargetedMotion& motion, const TrackerOptions& options = {});

class Tracker {
 public:
  // Adds the character to `world` and registers on its pre-tick hub. The
  // trajectory's rate must be the world's tick rate.
  Tracker(PhysicsWorld& world, const RetargetedMotion& motion, TrackerOptions options = {});
  // Shares a prepared motion; throws std::invalid_argument when `options`
  // asks for another one (scale, differences, model error).
  Tracker(PhysicsWorld& world, std::shared_ptr<const TrackedMotion> motion, TrackerOptions options = {});
  // For a game that owns its Bullet world: the hub must be installed on it
  // (PreTickHub::install_on) and the world must step `tick_s` per internal step.
  Tracker(btMultiBodyDynamicsWorld& world, PreTickHub& hub, double tick_s, const RetargetedMotion& motion,
          TrackerOptions options = {});
  Tracker(btMultiBodyDynamicsWorld& world, PreTickHub& hub, double tick_s, std::shared_ptr<const TrackedMotion> motion,
          TrackerOptions options = {});
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  // Live settings: take effect at the next tick, without a reset.
  void set_method(ErrorMethod method) { options_.error.method = method; }
  void set_beta(double beta);
  void set_reference(ReferenceFrame frame) { options_.error.reference = frame; }
  void set_gains(const Gains& gains) { options_.gains = gains; }
  const TrackerOptions& options() const { return options_; }

  // Puts the character on the desired configuration and velocity of `frame`
  // (of the nearest valid frame when that one is not finite: the guard).
  void restart(int frame = 0);
  // The trajectory frame the simulated state is at now (the next tick tracks it).
  int frame() const { return frame_; }
  double time_s() const { return frame_ * trajectory().step_s(); }
  // True once a non-looping clip's state has reached its last frame: there
  // is no motion left, and from then on the tracker holds that pose at rest.
  bool finished() const { return !options_.loop && frame_ >= trajectory().frame_count() - 1; }
  // The frame whose desired sample the last tick tracked (or held: at the
  // end of the clip, or the guard's last valid one); -1 before the first tick.
  int last_tracked_frame() const { return last_tracked_frame_; }

  const TrackedMotion& motion() const { return *motion_; }
  const std::shared_ptr<const TrackedMotion>& shared_motion() const { return motion_; }
  const Model& simulated_model() const { return motion_->simulated_model(); }
  const Model& controller_model() const { return motion_->controller_model(); }
  const Model& trajectory_model() const { return motion_->trajectory_model(); }
  const Trajectory& trajectory() const { return motion_->trajectory(); }
  BulletCharacter& character() { return *character_; }
  const TrackerStatus& status() const { return status_; }
  // The last tick's measurement, torques and Linear Compensation targets.
  const Measurement& last_measurement() const { return *measured_; }
  std::span<const double> last_torques() const { return tau_; }
  std::span<const CompensationTarget> compensation() const { return compensation_; }
  // World poses of the simulated bodies now (Bullet's current transforms).
  void read_poses(std::span<BodyPose> poses) const { character_->read_poses(poses); }

 private:
  void pre_tick(double step_s);
  void report(const std::string& what, const char* recovery);
  void hold_target(int frame);
  void limit_torques();

  btMultiBodyDynamicsWorld& world_;
  PreTickHub& hub_;
  int clear_handle_ = 0, hub_handle_ = 0;
  TrackerOptions options_;
  std::shared_ptr<const TrackedMotion> motion_;
  std::unique_ptr<BulletCharacter> character_;
  std::unique_ptr<ControllerWorkspace> workspace_;
  State simulated_state_;
  std::unique_ptr<Measurement> measured_, previous_;
  bool has_previous_ = false;
  std::vector<double> tau_;
  std::vector<CompensationTarget> compensation_;
  int frame_ = 0;
  int last_tracked_frame_ = -1;
  TrackerStatus status_;
  // The guard's hold target: the last valid desired pose, at rest.
  int last_valid_frame_ = -1, held_frame_ = -1;
  State held_state_;
  std::vector<double> zero_acceleration_;
  std::vector<BodyVelocity> zero_velocities_;
  long long suppressed_log_lines_ = 0, last_logged_tick_ = -1000000;
  struct TorqueLimitScratch;
  std::unique_ptr<TorqueLimitScratch> limit_;
};

}  // namespace pdtrack
