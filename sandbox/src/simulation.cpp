#include "simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "math/rotation.hpp"
#include "control/measurement.hpp"
#include "control/trajectory.hpp"
#include "pdtrack/human.hpp"

namespace sandbox {
namespace {

pdtrack::BodyPose blend(const pdtrack::BodyPose& a, const pdtrack::BodyPose& b, double alpha) {
  return {pdtrack::slerp_short(a.world_from_body, b.world_from_body, alpha),
          glm::mix(a.origin_world_m, b.origin_world_m, alpha)};
}

}  // namespace

Simulation::Simulation(pdtrack::RetargetedMotion motion, const SimulationSettings& settings)
    : motion_(std::move(motion)), settings_(settings) {
  world_ = std::make_unique<pdtrack::PhysicsWorld>(0.01, gravity_world_m_s2_);
  build(0);
}

Simulation::~Simulation() {
  // The callbacks and the tracker live on the world: they go before it.
  world_->pre_tick().remove(callback_handle_);
  world_->pre_tick().remove(after_step_handle_);
  tracker_.reset();
}

void Simulation::build(int frame) {
  if (tracker_) {
    world_->pre_tick().remove(callback_handle_);
    world_->pre_tick().remove(after_step_handle_);
    contact_monitor_.reset();
    tracker_.reset();  // takes its character out of the world
  }
  pdtrack::TrackedMotionOptions options;
  options.scale = settings_.scale;
  options.gravity_world_m_s2 = gravity_world_m_s2_;
  options.contact.enabled = settings_.contact;
  options.contact.plant_feet = settings_.plant_feet;
  const auto prepared = pdtrack::prepare_motion(motion_, options);
  // The ground before the tracker, whose restart lifts the character clear
  // of it (the longer legs at x1.1 reach lower). In isolation the character
  // has no shapes and the ground only catches props.
  world_->set_ground(settings_.contact ? pdtrack::ground_on(prepared->floor()) : pdtrack::Ground{});
  tracker_ = std::make_unique<pdtrack::Tracker>(*world_, prepared, settings_.tracker);
  if (getup_clips_) tracker_->set_getup_clips(getup_clips_->face_down, getup_clips_->face_up);
  tracker_->restart(frame);
  tracker_->set_state_callback([this](const pdtrack::StateChange& change) {
    if (state_changes_.size() < 64) state_changes_.push_back(change);
  });
  // Registered after the tracker's (the hub runs callbacks in order): it
  // reads the measurement the tracker made this tick. (Its push would
  // survive either order: the tracker clears forces in the hub's
  // clear_forces phase.)
  callback_handle_ = world_->pre_tick().add([this](double step_s) { after_tracker_pre_tick(step_s); });
  // Before the tracker's pre-tick (the clear_forces phase runs first), the
  // state is the last step's result: what ContactMonitor reads after a step.
  after_step_handle_ = world_->pre_tick().add([this](double) { after_step(); }, pdtrack::TickPhase::clear_forces);
  push_ticks_left_ = 0;
  const auto n = size_t(tracker_->simulated_model().body_count());
  start_of_tick_poses_.assign(n, {});
  current_poses_.assign(n, {});
  touched_by_prop_.assign(n, 0);
  reset_measures();
  refresh_poses();
}

void Simulation::reset_measures() {
  errors_.reset();
  root_force_percent_ = History(root_force_percent_.size());
  root_moment_nm_ = History(root_moment_nm_.size());
  earlier_loops_ = {};
  restart_contact_monitor();
}

void Simulation::restart_contact_monitor() {
  // A fresh monitor: its foot speeds start again (a loop or a restart moves
  // the character to the first frame, which is no skating).
  contact_monitor_.reset();
  if (tracker_->contact_mode()) {
    contact_monitor_.emplace(*tracker_);
    earlier_loops_.tick_s = contact_monitor_->totals().tick_s;
  }
  last_force_sum_ = last_moment_sum_ = 0;
  stepped_since_placed_ = false;
  last_tracked_frame_ = -1;
}

void Simulation::refresh_poses() {
  tracker_->read_poses(current_poses_);
  start_of_tick_poses_ = current_poses_;
  for (PropEntry& p : props_) p.start_of_tick = p.current = world_->prop_state(p.id).pose;
  read_contacts();
}

void Simulation::read_contacts() {
  point_count_ = std::min(tracker_->contact_points(points_), contact_capacity);
}

void Simulation::replace_motion(pdtrack::RetargetedMotion motion) {
  motion_ = std::move(motion);
  build(0);
}

void Simulation::set_method(pdtrack::ErrorMethod method) {
  if (settings_.tracker.error.method == method) return;  // nothing changes: the running measures go on
  settings_.tracker.error.method = method;
  tracker_->set_method(method);
  reset_measures();  // the running measures are per method, as the paper's tables
}

void Simulation::set_beta(double beta) {
  beta = std::clamp(beta, 0.0, 1.0);
  if (settings_.tracker.error.beta == beta) return;
  settings_.tracker.error.beta = beta;
  tracker_->set_beta(settings_.tracker.error.beta);
  reset_measures();
}

void Simulation::set_reference(pdtrack::ReferenceFrame frame) {
  if (settings_.tracker.error.reference == frame) return;  // nothing changes: the running measures go on
  settings_.tracker.error.reference = frame;
  tracker_->set_reference(frame);
  reset_measures();
}

void Simulation::set_kp(double kp) {
  if (settings_.tracker.gains.kp == kp) return;  // nothing changes: the running measures go on
  settings_.tracker.gains = pdtrack::Gains::critically_damped(kp);
  tracker_->set_gains(settings_.tracker.gains);
  reset_measures();
}

void Simulation::set_scale(double scale) {
  settings_.scale = scale;
  build(tracker_->frame());  // a new character of the new size, at the same clip time
}

void Simulation::set_contact(bool contact) {
  if (settings_.contact == contact) return;
  settings_.contact = contact;
  build(tracker_->frame());  // shapes (or none) and the ground, at the same clip time
}

void Simulation::set_plant_feet(bool plant_feet) {
  if (settings_.plant_feet == plant_feet) return;
  settings_.plant_feet = plant_feet;
  build(tracker_->frame());  // the cleaned desired motion (or the capture), at the same clip time
}

void Simulation::set_contact_aware(bool aware) {
  if (settings_.tracker.contact.aware == aware) return;  // nothing changes: the running measures go on
  settings_.tracker.contact.aware = aware;
  tracker_->set_settings(settings_.tracker);
  reset_measures();  // the root force is the controller's
}

void Simulation::set_root(pdtrack::RootStrength root) {
  root.max_force = std::clamp(root.max_force, 0.0, 5.0);
  root.max_moment = std::clamp(root.max_moment, 0.0, 5.0);
  const pdtrack::RootStrength& now = settings_.tracker.root;
  if (root.mode == now.mode && root.max_force == now.max_force && root.max_moment == now.max_moment &&
      root.fractions_of_weight == now.fractions_of_weight)
    return;  // nothing changes: the running measures go on
  settings_.tracker.root = root;
  tracker_->set_settings(settings_.tracker);
  reset_measures();
}

void Simulation::set_getup_clips(pdtrack::GetUpMotions clips) {
  tracker_->set_getup_clips(clips.face_down, clips.face_up);  // checks them (rate, frames) before they are kept
  getup_clips_ = std::move(clips);
}

void Simulation::set_muscle_strength(int body, double strength) {
  strength = std::clamp(strength, 0.0, 1.0);
  std::vector<double> per_body = settings_.tracker.muscles.per_body;
  per_body.resize(size_t(tracker_->simulated_model().body_count()), 1.0);
  // Body 0's entry stays 1: the root's strength is RootStrength's.
  for (size_t b = 1; b < per_body.size(); ++b)
    if (body < 0 || size_t(body) == b) per_body[b] = strength;
  if (per_body == settings_.tracker.muscles.per_body) return;
  settings_.tracker.muscles.per_body = std::move(per_body);
  tracker_->set_settings(settings_.tracker);
  reset_measures();
}

double Simulation::muscle_strength(int body) const {
  const std::vector<double>& s = tracker_->settings().muscles.per_body;  // what the tracker uses
  return body >= 0 && size_t(body) < s.size() ? s[size_t(body)] : 1.0;
}

double Simulation::mean_muscle_strength() const {
  const int n = tracker_->simulated_model().body_count();
  double sum = 0;
  for (int b = 1; b < n; ++b) sum += muscle_strength(b);
  return n > 1 ? sum / (n - 1) : 1.0;
}

std::vector<pdtrack::StateChange> Simulation::take_state_changes() {
  std::vector<pdtrack::StateChange> out;
  out.swap(state_changes_);
  return out;
}

void Simulation::restart() {
  tracker_->restart(0);
  push_ticks_left_ = 0;
  reset_measures();
  refresh_poses();
}

void Simulation::add_prop(const pdtrack::Prop& prop) {
  while (int(props_.size()) >= max_props) {
    world_->remove_prop(props_.front().id);
    props_.erase(props_.begin());
  }
  const pdtrack::PropId id = world_->add_prop(prop);
  props_.push_back({id, prop, prop.pose, prop.pose});
}

void Simulation::clear_props() {
  for (const PropEntry& p : props_) world_->remove_prop(p.id);
  props_.clear();
}

void Simulation::drop_box() {
  const pdtrack::BodyPose& head = current_poses_[size_t(pdtrack::head)];
  pdtrack::Prop box;
  box.shape = pdtrack::Prop::Shape::box;
  box.half_extents_m = pdtrack::Vec3(0.14, 0.11, 0.08);
  box.mass_kg = 3.0;
  box.pose.origin_world_m = head.origin_world_m + pdtrack::Vec3(0.0, 0.0, box_drop_height_m);
  box.pose.world_from_body = glm::angleAxis(0.3, glm::normalize(pdtrack::Vec3(1.0, 0.4, 0.0)));
  add_prop(box);
}

pdtrack::BodyPose Simulation::prop_pose(const PropEntry& prop, double alpha) const {
  return blend(prop.start_of_tick, prop.current, alpha);
}

std::vector<PropHit> Simulation::take_hits() {
  std::vector<PropHit> out;
  out.swap(hits_);
  return out;
}

std::optional<ContactMeasures> Simulation::contact_measures() const {
  if (!contact_monitor_) return std::nullopt;
  ContactMeasures m;
  m.totals = earlier_loops_;
  m.totals.merge(contact_monitor_->totals());
  m.root_force_percent = &root_force_percent_;
  m.root_moment_nm = &root_moment_nm_;
  m.latest_root_force_percent = 100.0 * last_tick_force_;
  m.latest_root_moment_nm = last_tick_moment_nm_;
  return m;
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
  if (ran > 0) read_tick_end();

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
  read_tick_end();
}

void Simulation::read_tick_end() {
  tracker_->read_poses(current_poses_);
  for (PropEntry& p : props_) p.current = world_->prop_state(p.id).pose;
  read_contacts();
}

void Simulation::after_step() {
  if (!stepped_since_placed_) return;  // placed (built, restarted) since the last step: nothing to measure
  read_contacts();
  // A body touched by a prop now that was not at the last tick: a hit.
  for (size_t b = 0; b < touched_by_prop_.size(); ++b) {
    const pdtrack::ContactPoint* strongest = nullptr;
    for (const pdtrack::ContactPoint& p : contact_points())
      if (p.kind == pdtrack::ContactKind::dynamic && size_t(p.body) == b &&
          (!strongest || p.normal_impulse_ns > strongest->normal_impulse_ns))
        strongest = &p;
    if (strongest && !touched_by_prop_[b] && hits_.size() < 64)
      hits_.push_back({world_->ticks(), int(b), strongest->normal_impulse_ns, strongest->depth_m});
    touched_by_prop_[b] = strongest != nullptr;
  }
  if (!contact_monitor_) return;
  contact_monitor_->add_tick(*tracker_);
  // This tick's residual root force and moment: the monitor's own numbers
  // (the growth of its sums), so the plot shows what the totals average.
  const pdtrack::ContactTotals& t = contact_monitor_->totals();
  last_tick_force_ = t.root_force_sum - last_force_sum_;
  last_tick_moment_nm_ = t.root_moment_sum_nm - last_moment_sum_;
  last_force_sum_ = t.root_force_sum;
  last_moment_sum_ = t.root_moment_sum_nm;
  root_force_percent_.push(float(100.0 * last_tick_force_));
  root_moment_nm_.push(float(last_tick_moment_nm_));
}

void Simulation::after_tracker_pre_tick(double) {
  // The tracker has measured the state at the start of this tick, against
  // the desired frame it tracked.
  const pdtrack::Measurement& measured = tracker_->last_measurement();
  start_of_tick_poses_ = measured.poses;
  for (PropEntry& p : props_) p.start_of_tick = world_->prop_state(p.id).pose;
  const int tracked = std::max(0, tracker_->last_tracked_frame());
  errors_.add_tick(tracker_->simulated_model(), measured.poses, tracker_->trajectory().sample(tracked).poses);
  // The clip looped (the tracker went back to its first frame): the contact
  // monitor starts again, its totals kept, so that the jump back to the
  // first frame does not count as the feet skating.
  if (tracked < last_tracked_frame_) {
    if (contact_monitor_) earlier_loops_.merge(contact_monitor_->totals());
    const pdtrack::ContactTotals kept = earlier_loops_;
    restart_contact_monitor();
    earlier_loops_ = kept;
  }
  last_tracked_frame_ = tracked;
  stepped_since_placed_ = true;  // the step that follows is measured at the next tick's start

  if (push_ticks_left_ > 0) --push_ticks_left_;  // the tracker delivers the push itself
}

void Simulation::push(int body, const pdtrack::Vec3& point_world_m, const pdtrack::Vec3& direction_world,
                      double impulse_ns) {
  tracker_->push(body, impulse_ns * glm::normalize(direction_world), point_world_m, push_ticks * world_->tick_s());
  push_ticks_left_ = push_ticks;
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
