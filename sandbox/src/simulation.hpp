#pragma once
// The sandbox's simulation: one pdtrack::PhysicsWorld (100 Hz fixed ticks)
// and one pdtrack::Tracker on the current clip -- the same code a game runs --
// plus what the sandbox adds from pre-tick callbacks registered after the
// tracker's: the per-tick error measures, the previous poses for rendering
// interpolation, pushes, and in contact mode the contact measures
// (tracker/contact_metrics.hpp) and the hits of props on the character.
// Props (thrown balls, dropped boxes) live in the world, at most max_props.
#include <memory>
#include <string>
#include <optional>
#include <span>
#include <vector>

#include "error_monitor.hpp"
#include "pdtrack/physics_world.hpp"
#include "pdtrack/tracker.hpp"
#include "tracker/contact_metrics.hpp"

namespace sandbox {

// The library's defaults, but looping: a demo plays on. The root stays the
// paper's (full); the limited root's budgets, for when U switches to it,
// are those docs/recovery.md measured with the paper's controller: 1.2 m g
// of force (that controller asks the root for the whole weight; 0.1 m g
// sinks) and 0.1 m g x 1 m of moment, the part a push must beat.
inline pdtrack::TrackerSettings looping_tracker_settings() {
  pdtrack::TrackerSettings s;
  s.loop = true;
  s.root.max_force = 1.2;
  s.root.max_moment = 0.1;
  return s;
}

// "full", "limited", "free" (the status line, the panel).
inline const char* root_mode_name(pdtrack::RootMode mode) {
  switch (mode) {
    case pdtrack::RootMode::full: return "full";
    case pdtrack::RootMode::limited: return "limited";
    case pdtrack::RootMode::free: return "free";
  }
  return "?";
}

struct SimulationSettings {
  pdtrack::TrackerSettings tracker = looping_tracker_settings();  // live; kv = 2 sqrt(kp) (critically damped, as the paper)
  double scale = 1.0;  // the simulated model's kinematic dimensions (TrackedMotionOptions::scale)
  // Contact mode (TrackedMotionOptions::contact.enabled): collision shapes,
  // self-collision and the ground at the clip's fitted floor. On, as a game
  // wants it; off is the paper's isolated character (no shapes; a ground at
  // z = 0 then catches the props only).
  bool contact = true;
  // Contact mode: the desired motion's planted feet held still and flat on
  // the floor (ContactSettings::plant_feet; docs/contact-control.md,
  // "Planted feet"). Off, as the library's default.
  bool plant_feet = false;
};

// A prop the sandbox added, with its poses at the start and the end of the
// last tick (for interpolated drawing, as the bodies').
struct PropEntry {
  pdtrack::PropId id;
  pdtrack::Prop prop;  // as added: shape, size, mass
  pdtrack::BodyPose start_of_tick, current;
};

// A body of the character began to touch a prop (a dynamic contact) at the
// end of a tick.
struct PropHit {
  long long tick = 0;  // world ticks when it was seen
  int body = -1;
  double normal_impulse_ns = 0, depth_m = 0;
};

// Contact mode's measures since the last reset (ContactMonitor's totals,
// merged over the clip's loops), and the residual root force and moment per
// tick for the plots.
struct ContactMeasures {
  pdtrack::ContactTotals totals;
  const History* root_force_percent = nullptr;  // |force| / (m g), % body weight
  const History* root_moment_nm = nullptr;
  double latest_root_force_percent = 0, latest_root_moment_nm = 0;
};

// Whether the physics keeps up with the wall clock, over the last second.
struct RealTimeReport {
  bool real_time = true;
  int ticks_run = 0, ticks_dropped = 0;  // in the last complete window
  double physics_ms_per_tick = 0;        // wall time the ticks took
  double frame_ms = 0;                   // mean wall time between advance() calls (display frames)
};

class Simulation {
 public:
  Simulation(pdtrack::RetargetedMotion motion, const SimulationSettings& settings);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // A new clip, from its first frame.
  void replace_motion(pdtrack::RetargetedMotion motion);
  const pdtrack::RetargetedMotion& motion() const { return motion_; }

  // Live settings (no reset), except the scale, which rebuilds the tracker at
  // the same clip frame.
  void set_method(pdtrack::ErrorMethod method);
  void set_beta(double beta);
  void set_reference(pdtrack::ReferenceFrame frame);
  void set_kp(double kp);
  void set_scale(double scale);
  // Contact mode on or off, and its planted feet: each rebuilds the
  // tracker at the same clip frame.
  void set_contact(bool contact);
  void set_plant_feet(bool plant_feet);
  // The contact-aware controller (TrackerSettings::contact.aware; live, in
  // contact mode only: docs/contact-control.md).
  void set_contact_aware(bool aware);
  // Root and muscle strength (TrackerSettings::root, ::muscles; live, kept
  // through rebuilds; docs/recovery.md). Budgets are clamped to [0, 5]
  // (fractions of the body weight), strengths to [0, 1].
  void set_root(pdtrack::RootStrength root);
  // Every joint's strength (body < 0) or one body's; body 0 is the root,
  // whose strength is RootStrength's (MuscleStrength::per_body).
  void set_muscle_strength(int body, double strength);
  // Get-up clips for every tracker from now on (Tracker::set_getup_clips;
  // kept through rebuilds): a fallen character tracks one to get up instead
  // of being lifted by the root.
  void set_getup_clips(pdtrack::GetUpMotions clips);
  double muscle_strength(int body) const;  // 1 when never set
  double mean_muscle_strength() const;     // over the joints (bodies 1 ..)
  const SimulationSettings& settings() const { return settings_; }

  void restart();  // the clip's first frame, the measures cleared
  // Clears the running error (and contact) measures.
  void reset_measures();

  // The game loop's step: as many 100 Hz ticks as `elapsed_s` holds (world.advance).
  int advance(double elapsed_s);
  void single_tick();
  double interpolation_alpha() const { return world_->interpolation_alpha(); }
  const RealTimeReport& real_time() const { return real_time_report_; }
  long long ticks() const { return world_->ticks(); }

  // A push: `impulse_ns` along `direction_world` at a point on `body`, spread
  // as a constant force over `push_ticks` ticks: Tracker::push, so that the
  // state machine counts it as a hit (a limited root's character falls
  // when the impulse over the body's mass passes RecoverySettings::unpin_speed_m_s).
  void push(int body, const pdtrack::Vec3& point_world_m, const pdtrack::Vec3& direction_world, double impulse_ns);
  int push_ticks = 10;
  static constexpr int max_ticks_per_frame = 25;
  bool pushing() const { return push_ticks_left_ > 0; }

  // The recovery states (pdtrack/recovery.hpp): kill and revive are taken
  // at the next tick (Tracker::force_state).
  void kill() { tracker_->kill(); }
  void revive() { tracker_->revive(); }
  pdtrack::RecoveryState state() const { return tracker_->state(); }
  // The state changes since the last call (the application prints them).
  std::vector<pdtrack::StateChange> take_state_changes();

  // Props. add_prop removes the oldest past max_props; all survive a rebuild
  // of the tracker (scale, contact mode, clip).
  static constexpr int max_props = 32;
  void add_prop(const pdtrack::Prop& prop);
  void clear_props();
  // A box dropped from above the character's shoulders (`box_drop_height_m`
  // above the head's origin), turned a little so that it tumbles.
  void drop_box();
  static constexpr double box_drop_height_m = 0.6;
  std::span<const PropEntry> props() const { return props_; }
  // Between the pose at the start and at the end of the last tick, as the bodies.
  pdtrack::BodyPose prop_pose(const PropEntry& prop, double alpha) const;
  // Hits since the last call (the application prints them).
  std::vector<PropHit> take_hits();
  pdtrack::Vec3 gravity_world() const { return gravity_world_m_s2_; }

  // Contact mode: the last step's contact points (Tracker::contact_points),
  // at most contact_capacity; empty in isolation.
  std::span<const pdtrack::ContactPoint> contact_points() const { return {points_.data(), size_t(point_count_)}; }
  static constexpr int contact_capacity = 256;
  // nullopt in isolation.
  std::optional<ContactMeasures> contact_measures() const;

  const pdtrack::Tracker& tracker() const { return *tracker_; }
  const pdtrack::PhysicsWorld& world() const { return *world_; }
  double clip_time_s() const { return tracker_->time_s(); }
  // World poses at the rendering time: between the poses at the start and
  // at the end of the last tick, by `alpha` in [0, 1].
  void simulated_poses(double alpha, std::span<pdtrack::BodyPose> poses) const;
  void desired_poses(double alpha, std::span<pdtrack::BodyPose> poses) const;

  ErrorMonitor& errors() { return errors_; }
  const ErrorMonitor& errors() const { return errors_; }

 private:
  void build(int frame);
  void after_tracker_pre_tick(double step_s);
  void after_step();  // at the next tick's start, before the tracker runs
  void refresh_poses();
  void read_tick_end();  // poses, props and contacts after the last step
  void read_contacts();
  void restart_contact_monitor();

  pdtrack::RetargetedMotion motion_;
  SimulationSettings settings_;
  std::optional<pdtrack::GetUpMotions> getup_clips_;
  std::unique_ptr<pdtrack::PhysicsWorld> world_;
  std::unique_ptr<pdtrack::Tracker> tracker_;
  pdtrack::Vec3 gravity_world_m_s2_ = pdtrack::standard_gravity_world();
  int callback_handle_ = 0, after_step_handle_ = 0;
  std::vector<pdtrack::BodyPose> start_of_tick_poses_, current_poses_;
  int push_ticks_left_ = 0;  // the push being delivered (for the highlight)
  std::vector<pdtrack::StateChange> state_changes_;
  ErrorMonitor errors_;
  std::vector<PropEntry> props_;  // oldest first (at most max_props: erasing the front is cheap)
  std::vector<pdtrack::ContactPoint> points_ = std::vector<pdtrack::ContactPoint>(contact_capacity);
  int point_count_ = 0;
  // Contact measures: the monitor, the totals of the loops before its
  // (re)start, the plots' histories. A tick is measured at the start of the
  // next one (when the tracker has stepped since it was placed).
  std::optional<pdtrack::ContactMonitor> contact_monitor_;
  pdtrack::ContactTotals earlier_loops_;
  History root_force_percent_{500}, root_moment_nm_{500};
  double last_force_sum_ = 0, last_moment_sum_ = 0, last_tick_force_ = 0, last_tick_moment_nm_ = 0;
  bool stepped_since_placed_ = false;
  int last_tracked_frame_ = -1;
  std::vector<char> touched_by_prop_;  // per body, at the last measured tick
  std::vector<PropHit> hits_;
  // Real-time bookkeeping over one-second windows.
  double window_wall_s_ = 0, window_physics_s_ = 0;
  int window_ticks_ = 0, window_dropped_ = 0, window_calls_ = 0;
  RealTimeReport real_time_report_;
};

}  // namespace sandbox
