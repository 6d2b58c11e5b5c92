#pragma once
// The drop-in tracker: owns a Bullet character and a controller, and tracks
// a prepared motion from the physics loop's pre-tick callback with no other
// code from the game.
//
//   pdtrack::PhysicsWorld world;                                   // Bullet at 100 Hz
//   pdtrack::Tracker tracker(world, pdtrack::load_motion("data/motions/default_punch_kick.json"));
//   tracker.set_method(pdtrack::ErrorMethod::linear_compensation);
//   while (game_runs) world.advance(frame_seconds);                // the tracker runs every tick
//
// Many characters on one clip share its TrackedMotion (the models and the
// trajectory, tracked_motion.hpp):
//
//   auto prepared = pdtrack::prepare_motion(motion, {.scale = 1.1});
//   for (int k = 0; k < n; ++k) crowd.push_back(std::make_unique<pdtrack::Tracker>(world, prepared));
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "pdtrack/bullet_character.hpp"
#include "pdtrack/motion.hpp"
#include "pdtrack/physics_world.hpp"
#include "pdtrack/settings.hpp"
#include "pdtrack/tracked_motion.hpp"

class btMultiBodyDynamicsWorld;

namespace pdtrack {

struct Measurement;         // control/measurement.hpp (internal)
struct CompensationTarget;  // control/state_error.hpp (internal)
class DesiredMotion;        // tracker/desired_motion.hpp (internal)
class CharacterColliders;   // physics/character_colliders.hpp (internal)
class CharacterJointLimits; // physics/character_joint_limits.hpp (internal)
class Recovery;             // tracker/recovery.hpp (internal)

// The generalised force the fully actuated root applies (the paper's sec.
// 4.1 assumption): the "invisible hand". World frame.
struct RootWrench {
  Vec3 moment_about_origin_nm = Vec3(0.0);
  Vec3 force_n = Vec3(0.0);
};

// What the game can read about the tracker's health (docs/reliability.md).
// The guard: every tick checks the desired sample, the measured state and
// the computed torques for non-finite or absurd values before anything
// reaches Bullet, and recovers:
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
  long long torque_limited_ticks = 0;  // ticks where the torque limit scaled down some joint's torque
  // The recovery state machine (pdtrack/recovery.hpp, docs/recovery.md).
  RecoveryState state = RecoveryState::tracking;
  long long state_since_tick = 0;  // ticks at the last state change
  int state_changes = 0;
  StateChange last_change;         // the last state change and why
  int knockdowns = 0;              // tracking or recovering -> unpinned
  int getups = 0;                  // recoveries that ended through a get-up clip
  int lifts = 0;                   // recoveries without one (lifted by the root, or back from a stagger)
  // The root's wrench as the controller computed it on the last tick,
  // before the root's strength (root_wrench() is what was applied).
  double requested_root_force_n = 0.0, requested_root_moment_nm = 0.0;
  long long root_limited_ticks = 0;  // ticks where a limited root held its wrench to its budget
  // Joint limits (contact mode, RecoverySettings::joint_limits): whether
  // they were in the solver for the last step, and the largest angular
  // impulse one of their rows applied in it (N m s).
  bool joint_limits_on = false;
  double joint_limit_impulse_nms = 0.0;
  // Ticks where some body's angular speed was held to TrackerSettings::max_angular_speed_rad_s.
  long long angular_speed_clamped_ticks = 0;
};

// The DeepMimic get-up clips for Tracker::set_getup_clips
// (tools/fetch_deepmimic.sh puts humanoid3d_getup_facedown.txt and
// humanoid3d_getup_faceup.txt in ../shared/mocap/deepmimic-extra).
struct GetUpMotions {
  RetargetedMotion face_down, face_up;
};
// The first of the two files that `dir` lacks, or "" when it holds both.
std::string missing_getup_clip(const std::filesystem::path& dir);
// Both, resampled at rate_hz (the tracker's); load_motion's errors name the file.
GetUpMotions load_getup_clips(const std::filesystem::path& dir, double rate_hz);

class Tracker {
 public:
  // Prepares its own TrackedMotion from options.motion (its gravity replaced
  // by the world's), adds the character to `world` and registers on its
  // pre-tick hub. The motion's rate must be the world's tick rate.
  Tracker(PhysicsWorld& world, const RetargetedMotion& motion, TrackerOptions options = {});
  // Shares a prepared motion. Throws std::invalid_argument when its rate is
  // not the world's tick rate or its gravity not the world's.
  Tracker(PhysicsWorld& world, std::shared_ptr<const TrackedMotion> motion, TrackerSettings settings = {},
          std::function<void(const std::string&)> log = {});
  // For a game that owns its Bullet world: the hub must be installed on it
  // (PreTickHub::install_on) and the world must step `tick_s` per internal step.
  Tracker(btMultiBodyDynamicsWorld& world, PreTickHub& hub, double tick_s, const RetargetedMotion& motion,
          TrackerOptions options = {});
  Tracker(btMultiBodyDynamicsWorld& world, PreTickHub& hub, double tick_s, std::shared_ptr<const TrackedMotion> motion,
          TrackerSettings settings = {}, std::function<void(const std::string&)> log = {});
  ~Tracker();
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  // Live settings: take effect at the next tick, without a reset. Throws
  // std::invalid_argument (and keeps the old settings) for a beta outside
  // [0, 1], a negative torque limit or a per-body list of the wrong length.
  void set_settings(TrackerSettings settings);
  const TrackerSettings& settings() const { return settings_; }
  // The feed-forward compensation's theta* is made (or taken from the shared
  // TrackedMotion) here, when the method or beta asks for it, never per tick.
  void set_method(ErrorMethod method);
  void set_beta(double beta);
  void set_reference(ReferenceFrame frame) { settings_.error.reference = frame; }
  void set_gains(Gains gains);

  // Puts the character on the desired configuration and velocity of `frame`
  // (of the nearest valid frame when that one is not finite: the guard). In
  // contact mode the character is then lifted clear of any static object it
  // would start inside (the ground at x1.1: the longer legs reach lower).
  void restart(int frame = 0);
  // The trajectory frame the simulated state is at now (the next tick tracks it).
  int frame() const { return frame_; }
  double time_s() const { return frame_ / motion_->rate_hz(); }
  // True once a non-looping clip's state has reached its last frame: there
  // is no motion left, and from then on the tracker holds that pose at rest.
  bool finished() const { return !settings_.loop && frame_ >= motion_->frame_count() - 1; }
  // The frame whose desired sample the last tick tracked (or held: at the
  // end of the clip, or the guard's last valid one); -1 before the first tick.
  int last_tracked_frame() const { return last_tracked_frame_; }

  const TrackedMotion& motion() const { return *motion_; }
  const std::shared_ptr<const TrackedMotion>& shared_motion() const { return motion_; }
  const Model& simulated_model() const { return motion_->simulated_model(); }
  const Model& controller_model() const { return motion_->controller_model(); }
  const Model& trajectory_model() const { return motion_->trajectory_model(); }
  // theta, the desired motion: what the tracking is measured against.
  const Trajectory& trajectory() const { return motion_->trajectory(); }
  // What the controller follows: theta, or theta* under the feed-forward
  // compensation (on the simulated model; docs/methods.md).
  const Trajectory& tracked_trajectory() const;
  BulletCharacter& character() { return *character_; }
  const TrackerStatus& status() const { return status_; }
  // World poses of the simulated bodies now (Bullet's current transforms).
  void read_poses(std::span<BodyPose> poses) const { character_->read_poses(poses); }

  // Contact mode (TrackedMotionOptions::contact): the character's colliders
  // are in the world. contact_points() reads the last step's contacts from
  // Bullet's manifolds into `out` and returns how many there are (possibly
  // more than out.size(); those are not written). 0 in isolation.
  bool contact_mode() const { return colliders_ != nullptr; }
  int contact_points(std::span<ContactPoint> out) const;
  // The root's part of the last tick's torques (the residual the root supplies).
  RootWrench root_wrench() const;
  // The contact-aware controller's last plan (TrackerSettings::contact.aware
  // in contact mode): where it had the ground push, and how hard. Empty otherwise.
  std::span<const PlannedContact> planned_contacts() const;

  // Knocked down and back up (pdtrack/recovery.hpp, docs/recovery.md).
  // The state is TrackerStatus::state; the game can force any transition
  // (taken at the next tick), and is called back on each change.
  RecoveryState state() const { return status_.state; }
  void force_state(RecoveryState state);
  void kill() { force_state(RecoveryState::dead); }
  void revive() { force_state(RecoveryState::recovering); }  // gets up from where it lies
  void set_state_callback(std::function<void(const StateChange&)> callback);
  // The DeepMimic get-up clips (humanoid3d_getup_facedown / _faceup, any
  // retargeted motion at the tracker's rate): tracked on this motion's
  // trajectory model when the character lies face down or up. Without them
  // a fallen character is lifted back by the root.
  void set_getup_clips(const RetargetedMotion& face_down, const RetargetedMotion& face_up);
  bool has_getup_clips() const;
  // An impulse (N s, world) at a point of a body (world, now; it then moves
  // with the body), delivered as a constant force over `duration_s` from the
  // next tick (at least one tick: 0 is a blow within one tick); it counts
  // as a hit of its whole impulse for the state machine at its first tick.
  void push(int body, const Vec3& impulse_world_ns, const Vec3& point_world_m, double duration_s = 0.1);
  // The poses to draw: the simulated ones blended towards the desired
  // (as followed now) by 1 - MuscleStrength::blend_weight.
  void read_display_poses(std::span<BodyPose> poses) const;

  // The last tick's measurement, torques and Linear Compensation targets
  // (their types are internal: control/measurement.hpp, control/state_error.hpp).
  const Measurement& last_measurement() const;
  std::span<const double> last_torques() const;
  std::span<const CompensationTarget> compensation() const;

 private:
  struct Scratch;
  void pre_tick(double step_s);
  double angular_speed_limit_rad_s() const;  // the tracking limit, or the lower one off tracking
  void report(const std::string& what, const char* recovery);
  void hold_target(int frame);
  void place(const State& state);
  void plan_contacts(const struct TrajectorySample& desired);
  static TrackerSettings checked(TrackerSettings settings, const Model& model);

  btMultiBodyDynamicsWorld& world_;
  PreTickHub& hub_;
  int clear_handle_ = 0, hub_handle_ = 0;
  TrackerSettings settings_;
  std::function<void(const std::string&)> log_;
  std::shared_ptr<const TrackedMotion> motion_;
  std::unique_ptr<BulletCharacter> character_;
  std::unique_ptr<CharacterColliders> colliders_;  // contact mode only
  std::unique_ptr<CharacterJointLimits> joint_limits_;  // contact mode only: solver rows, on when not tracking
  std::unique_ptr<Scratch> scratch_;  // the controller's workspaces and buffers (no allocation per tick)
  std::unique_ptr<Recovery> recovery_;  // root and muscle strength, the states
  // The desired motion followed (theta or theta*), and the last theta* made
  // and its beta, kept while beta is unchanged so that switching back to
  // the feed-forward compensation costs nothing.
  std::shared_ptr<const DesiredMotion> target_, compensated_;
  double compensated_beta_ = -1.0;
  bool has_previous_ = false;
  int frame_ = 0;
  int last_tracked_frame_ = -1;
  TrackerStatus status_;
  // The guard's hold target: the last valid desired pose, at rest.
  int last_valid_frame_ = -1, held_frame_ = -1;
  long long suppressed_log_lines_ = 0, last_logged_tick_ = -1000000;
};

}  // namespace pdtrack
