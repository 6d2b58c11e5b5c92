#pragma once
// The sandbox's simulation: one pdtrack::PhysicsWorld (100 Hz fixed ticks)
// and one pdtrack::Tracker on the current clip -- the same code a game runs --
// plus what the sandbox adds from a pre-tick callback registered after the
// tracker's: the per-tick error measures, the previous poses for rendering
// interpolation, and pushes.
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "error_monitor.hpp"
#include "pdtrack/physics_world.hpp"
#include "pdtrack/tracker.hpp"

namespace sandbox {

// The library's defaults, but looping: a demo plays on.
inline pdtrack::TrackerSettings looping_tracker_settings() {
  pdtrack::TrackerSettings s;
  s.loop = true;
  return s;
}

struct SimulationSettings {
  pdtrack::TrackerSettings tracker = looping_tracker_settings();  // live; kv = 2 sqrt(kp) (critically damped, as the paper)
  double scale = 1.0;  // the simulated model's kinematic dimensions (TrackedMotionOptions::scale)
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
  const SimulationSettings& settings() const { return settings_; }

  void restart();  // the clip's first frame, the error measures cleared

  // The game loop's step: as many 100 Hz ticks as `elapsed_s` holds (world.advance).
  int advance(double elapsed_s);
  void single_tick();
  double interpolation_alpha() const { return world_->interpolation_alpha(); }
  const RealTimeReport& real_time() const { return real_time_report_; }
  long long ticks() const { return world_->ticks(); }

  // A push: `impulse_ns` along `direction_world` at a point on `body`, spread
  // as a constant force over `push_ticks` ticks.
  void push(int body, const pdtrack::Vec3& point_world_m, const pdtrack::Vec3& direction_world, double impulse_ns);
  int push_ticks = 10;
  static constexpr int max_ticks_per_frame = 25;
  bool pushing() const { return push_.has_value(); }

  const pdtrack::Tracker& tracker() const { return *tracker_; }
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
  void refresh_poses();

  struct Push {
    int body;
    pdtrack::Vec3 force_world_n, point_body_m;
    int ticks_left;
  };

  pdtrack::RetargetedMotion motion_;
  SimulationSettings settings_;
  std::unique_ptr<pdtrack::PhysicsWorld> world_;
  std::unique_ptr<pdtrack::Tracker> tracker_;
  int callback_handle_ = 0;
  std::vector<pdtrack::BodyPose> start_of_tick_poses_, current_poses_;
  std::optional<Push> push_;
  ErrorMonitor errors_;
  // Real-time bookkeeping over one-second windows.
  double window_wall_s_ = 0, window_physics_s_ = 0;
  int window_ticks_ = 0, window_dropped_ = 0, window_calls_ = 0;
  RealTimeReport real_time_report_;
};

}  // namespace sandbox
