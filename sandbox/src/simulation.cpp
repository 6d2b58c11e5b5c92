#include "simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "math/rotation.hpp"
#include "control/measurement.hpp"
#include "control/trajectory.hpp"

namespace sandbox {
namespace {

pdtrack::BodyPose blend(const pdtrack::BodyPose& a, const pdtrack::BodyPose& b, double alpha) {
  return {pdtrack::slerp_short(a.world_from_body, b.world_from_body, alpha),
          glm::mix(a.origin_world_m, b.origin_world_m, alpha)};
}

}  // namespace

Simulation::Simulation(pdtrack::RetargetedMotion motion, const SimulationSettings& settings)
    : motion_(std::move(motion)), settings_(settings), world_(std::make_unique<pdtrack::PhysicsWorld>()) {
  build(0);
}

Simulation::~Simulation() {
  // The callback and the tracker live on the world: both go before it.
  world_->pre_tick().remove(callback_handle_);
  tracker_.reset();
}

void Simulation::build(int frame) {
  if (tracker_) {
    world_->pre_tick().remove(callback_handle_);
    tracker_.reset();  // takes its character out of the world
  }
  pdtrack::TrackerOptions options;
  options.settings = settings_.tracker;
  options.motion.scale = settings_.scale;
  tracker_ = std::make_unique<pdtrack::Tracker>(*world_, motion_, options);
  tracker_->restart(frame);
  // Registered after the tracker's (the hub runs callbacks in order): it
  // reads the measurement the tracker made this tick. (Its push would
  // survive either order: the tracker clears forces in the hub's
  // clear_forces phase.)
  callback_handle_ = world_->pre_tick().add([this](double step_s) { after_tracker_pre_tick(step_s); });
  push_.reset();
  errors_.reset();
  const auto n = size_t(tracker_->simulated_model().body_count());
  start_of_tick_poses_.assign(n, {});
  current_poses_.assign(n, {});
  refresh_poses();
}

void Simulation::refresh_poses() {
  tracker_->read_poses(current_poses_);
  start_of_tick_poses_ = current_poses_;
}

void Simulation::replace_motion(pdtrack::RetargetedMotion motion) {
  motion_ = std::move(motion);
  build(0);
}

void Simulation::set_method(pdtrack::ErrorMethod method) {
  if (settings_.tracker.error.method == method) return;  // nothing changes: the running measures go on
  settings_.tracker.error.method = method;
  tracker_->set_method(method);
  errors_.reset();  // the running measures are per method, as the paper's tables
}

void Simulation::set_beta(double beta) {
  beta = std::clamp(beta, 0.0, 1.0);
  if (settings_.tracker.error.beta == beta) return;
  settings_.tracker.error.beta = beta;
  tracker_->set_beta(settings_.tracker.error.beta);
  errors_.reset();
}

void Simulation::set_reference(pdtrack::ReferenceFrame frame) {
  if (settings_.tracker.error.reference == frame) return;  // nothing changes: the running measures go on
  settings_.tracker.error.reference = frame;
  tracker_->set_reference(frame);
  errors_.reset();
}

void Simulation::set_kp(double kp) {
  if (settings_.tracker.gains.kp == kp) return;  // nothing changes: the running measures go on
  settings_.tracker.gains = pdtrack::Gains::critically_damped(kp);
  tracker_->set_gains(settings_.tracker.gains);
  errors_.reset();
}

void Simulation::set_scale(double scale) {
  settings_.scale = scale;
  build(tracker_->frame());  // a new character of the new size, at the same clip time
}

void Simulation::restart() {
  tracker_->restart(0);
  push_.reset();
  errors_.reset();
  refresh_poses();
}

int Simulation::advance(double elapsed_s) {
  const double tick_s = world_->tick_s();
  const int due = int(std::floor((world_->interpolation_alpha() * tick_s + elapsed_s) / tick_s + 1e-9));
  const auto t0 = std::chrono::steady_clock::now();
  // Up to 25 ticks (0.25 s, the loop's cap on a frame) per frame: a tick
  // costs tens of microseconds, so a slow display (software GL) need not
  // slow the simulation down; ticks beyond that are dropped and reported.
  const int ran = world_->advance(elapsed_s, max_ticks_per_frame);
  const double physics_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (ran > 0) tracker_->read_poses(current_poses_);

  window_wall_s_ += elapsed_s;
  window_physics_s_ += physics_s;
  window_ticks_ += ran;
  ++window_calls_;
  window_dropped_ += std::max(0, due - ran);  // PhysicsWorld::advance drops a backlog past max_ticks
  if (window_wall_s_ >= 1.0) {
    real_time_report_.ticks_run = window_ticks_;
    real_time_report_.ticks_dropped = window_dropped_;
    real_time_report_.physics_ms_per_tick = window_ticks_ ? 1e3 * window_physics_s_ / window_ticks_ : 0.0;
    real_time_report_.frame_ms = 1e3 * window_wall_s_ / window_calls_;
    real_time_report_.real_time = window_dropped_ == 0 && window_physics_s_ < window_wall_s_;
    window_wall_s_ = window_physics_s_ = 0;
    window_ticks_ = window_dropped_ = window_calls_ = 0;
  }
  return ran;
}

void Simulation::single_tick() {
  world_->step();
  tracker_->read_poses(current_poses_);
}

void Simulation::after_tracker_pre_tick(double) {
  // The tracker has measured the state at the start of this tick, against
  // the desired frame it tracked.
  const pdtrack::Measurement& measured = tracker_->last_measurement();
  start_of_tick_poses_ = measured.poses;
  const int tracked = std::max(0, tracker_->last_tracked_frame());
  errors_.add_tick(tracker_->simulated_model(), measured.poses, tracker_->trajectory().sample(tracked).poses);

  if (push_) {
    const pdtrack::BodyPose& pose = measured.poses[size_t(push_->body)];
    tracker_->character().add_external_force(push_->body, push_->force_world_n,
                                             pdtrack::world_point(pose, push_->point_body_m));
    if (--push_->ticks_left <= 0) push_.reset();
  }
}

void Simulation::push(int body, const pdtrack::Vec3& point_world_m, const pdtrack::Vec3& direction_world,
                      double impulse_ns) {
  const pdtrack::BodyPose& pose = current_poses_[size_t(body)];
  const pdtrack::Vec3 point_body_m = glm::conjugate(pose.world_from_body) * (point_world_m - pose.origin_world_m);
  const double force_n = impulse_ns / (push_ticks * world_->tick_s());
  push_ = Push{body, force_n * glm::normalize(direction_world), point_body_m, push_ticks};
}

void Simulation::simulated_poses(double alpha, std::span<pdtrack::BodyPose> poses) const {
  for (size_t i = 0; i < poses.size(); ++i) poses[i] = blend(start_of_tick_poses_[i], current_poses_[i], alpha);
}

void Simulation::desired_poses(double alpha, std::span<pdtrack::BodyPose> poses) const {
  const auto& trajectory = tracker_->trajectory();
  const int now = tracker_->frame();
  const auto a = trajectory.sample(std::max(0, now - 1)).poses, b = trajectory.sample(now).poses;
  for (size_t i = 0; i < poses.size(); ++i) poses[i] = blend(a[i], b[i], alpha);
}

}  // namespace sandbox
