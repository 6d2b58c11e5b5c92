#include "pdtrack/tracker.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "control/controller.hpp"
#include "control/measurement.hpp"
#include "control/trajectory.hpp"
#include "control/stance_constraint.hpp"
#include "dynamics/rnea.hpp"
#include "math/rotation.hpp"
#include "dynamics/torque_limit.hpp"
#include "physics/character_colliders.hpp"
#include "physics/character_joint_limits.hpp"
#include "physics/contact_points.hpp"
#include "tracker/contact_plan.hpp"
#include "physics/ground_clearance.hpp"
#include "tracker/contact_model.hpp"
#include "tracker/desired_motion.hpp"
#include "tracker/getup.hpp"
#include "tracker/recovery.hpp"
#include "tracker/tracker_guard.hpp"
#include "tracker/tracker_guard_limits.hpp"

namespace pdtrack {
namespace {

using Limits = TrackerGuardLimits;
using guard::check_state;
using guard::check_world;
using guard::describe;
using guard::first_bad_value;

// The largest angular impulse one joint-limit row may apply in a step
// (N m s): 50 N m s is 5000 N m over a 10 ms tick, ten times the largest
// torque a human joint's muscles make (the hip's, a few hundred N m), so
// that a limit holds the whole body's weight and a fall's impact on one
// joint; the rows only ever push out of a violation (docs/recovery.md).
constexpr double joint_limit_max_impulse_nms = 50.0;

// The log is rate-limited: the first few events, then at most one line a second of simulated time.
constexpr int log_every_event_first = 20;
constexpr long long log_interval_ticks = 100;

std::string vec_text(const Vec3& v) {
  char text[96];
  std::snprintf(text, sizeof text, "(%g, %g, %g)", v.x, v.y, v.z);
  return text;
}

Vec3 world_gravity(const btMultiBodyDynamicsWorld& world) {
  const btVector3 g = world.getGravity();
  return Vec3(g.x(), g.y(), g.z());
}

// The options' motion, with the world's gravity: the one source of it.
std::shared_ptr<const TrackedMotion> prepare_for(const btMultiBodyDynamicsWorld& world,
                                                 const RetargetedMotion& motion, TrackedMotionOptions options) {
  options.gravity_world_m_s2 = world_gravity(world);
  return prepare_motion(motion, options);
}

}  // namespace

// The controller's buffers, sized once for the models.
struct Tracker::Scratch {
  ControllerWorkspace controller;
  State simulated;
  Measurement measured, previous;
  std::vector<double> tau;
  std::vector<CompensationTarget> compensation;
  State held;    // the guard's hold target
  State placed;  // a pose being lifted clear of the ground
  std::vector<double> zero_acceleration;
  std::vector<BodyVelocity> zero_velocities;
  std::unique_ptr<TorqueLimitWorkspace> limit;  // made when a limit is first set
  std::unique_ptr<ContactPlan> plan;     // contact mode only
  TrajectorySample followed{};  // the last tick's desired sample (for display)

  explicit Scratch(const TrackedMotion& m)
      : controller(m.controller_model()),
        simulated(State::zero(m.simulated_model())),
        measured(m.simulated_model()),
        previous(m.simulated_model()),
        tau(static_cast<size_t>(m.simulated_model().dof()), 0.0),
        compensation(static_cast<size_t>(m.simulated_model().body_count())),
        held(State::zero(m.trajectory_model())),
        zero_acceleration(static_cast<size_t>(m.trajectory_model().dof()), 0.0),
        zero_velocities(static_cast<size_t>(m.trajectory_model().body_count())) {
    if (m.contact_mode()) plan = std::make_unique<ContactPlan>(m.controller_model());
  }
};

Tracker::Tracker(PhysicsWorld& world, const RetargetedMotion& motion, TrackerOptions options)
    : Tracker(world.bullet(), world.pre_tick(), world.tick_s(), motion, std::move(options)) {}

Tracker::Tracker(PhysicsWorld& world, std::shared_ptr<const TrackedMotion> motion, TrackerSettings settings,
                 std::function<void(const std::string&)> log)
    : Tracker(world.bullet(), world.pre_tick(), world.tick_s(), std::move(motion), std::move(settings),
              std::move(log)) {}

Tracker::Tracker(btMultiBodyDynamicsWorld& world, PreTickHub& hub, double tick_s, const RetargetedMotion& motion,
                 TrackerOptions options)
    : Tracker(world, hub, tick_s, prepare_for(world, motion, options.motion), std::move(options.settings),
              std::move(options.log)) {}

Tracker::Tracker(btMultiBodyDynamicsWorld& world, PreTickHub& hub, double tick_s,
                 std::shared_ptr<const TrackedMotion> motion, TrackerSettings settings,
                 std::function<void(const std::string&)> log)
    : world_(world), hub_(hub), log_(std::move(log)), motion_(std::move(motion)) {
  if (!motion_) throw std::invalid_argument("tracker: no motion (a null TrackedMotion)");
  if (std::abs(motion_->rate_hz() * tick_s - 1.0) > 1e-9)
    throw std::invalid_argument("tracker: the motion's rate (" + std::to_string(motion_->rate_hz()) +
                                " Hz) differs from the physics tick (" + std::to_string(1.0 / tick_s) + " Hz)");
  const Vec3 g_world = world_gravity(world_), g_model = motion_->simulated_model().gravity_world();
  if (g_world != g_model)
    throw std::invalid_argument("tracker: the world's gravity " + vec_text(g_world) +
                                " m/s^2 differs from the TrackedMotion's " + vec_text(g_model) +
                                ": prepare the motion with TrackedMotionOptions::gravity_world_m_s2 = the world's");
  recovery_ = std::make_unique<Recovery>(motion_->trajectory_model(), motion_->simulated_model(),
                                         motion_->controller_model());
  set_settings(std::move(settings));  // makes the scratch
  character_ = std::make_unique<BulletCharacter>(motion_->simulated_model());
  character_->add_to(world_);
  if (const ContactModel* contact = motion_->contact_model())
    colliders_ = std::make_unique<CharacterColliders>(*character_, world_, contact->geometry, contact->self_collision,
                                                      motion_->options().contact);
  if (colliders_)  // Bullet solves a multibody constraint in its colliders' island: contact mode only
    joint_limits_ = std::make_unique<CharacterJointLimits>(*character_, world_, human_joint_limits(),
                                                           joint_limit_max_impulse_nms);
  restart(0);
  // Two callbacks: the forces are reset to gravity before any callback adds
  // to them (pre_tick_hub.hpp), then the torques are applied.
  clear_handle_ = hub_.add([this](double) { character_->begin_tick(); }, TickPhase::clear_forces);
  hub_handle_ = hub_.add([this](double step_s) { pre_tick(step_s); });
}

Tracker::~Tracker() {
  hub_.remove(clear_handle_);
  hub_.remove(hub_handle_);
  joint_limits_.reset();  // out of the world before the multibody
  colliders_.reset();     // out of the world before the multibody
  character_->remove_from(world_);
}

TrackerSettings Tracker::checked(TrackerSettings s, const Model& model) {
  const auto bodies = static_cast<size_t>(model.body_count());
  if (!(s.error.beta >= 0.0 && s.error.beta <= 1.0)) throw std::invalid_argument("tracker: beta must be in [0, 1]");
  // A NaN gain would make every torque NaN, every tick reset by the guard:
  // a run that completes with nothing tracked.
  auto gain = [](double g) { return g >= 0.0 && std::isfinite(g); };
  auto overrides = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double g) { return std::isfinite(g); });
  };
  if (!gain(s.gains.kp) || !gain(s.gains.kv) || !overrides(s.gains.kp_per_body) || !overrides(s.gains.kv_per_body))
    throw std::invalid_argument(
        "tracker: gains kp and kv must be finite and >= 0, their per-body overrides finite (negative: the default)");
  if (!(s.torque_limit >= 0.0) || !overrides(s.torque_limit_per_body))
    throw std::invalid_argument("tracker: torque_limit must be >= 0 (0 = off), its per-body overrides finite");
  auto sized = [bodies](const std::vector<double>& v, const char* what) {
    if (!v.empty() && v.size() != bodies)
      throw std::invalid_argument(std::string("tracker: ") + what + " has " + std::to_string(v.size()) +
                                  " entries, expected none or one per body (" + std::to_string(bodies) + ")");
  };
  sized(s.torque_limit_per_body, "torque_limit_per_body");
  if (!(s.max_angular_speed_rad_s >= 0.0 && std::isfinite(s.max_angular_speed_rad_s)))
    throw std::invalid_argument("tracker: max_angular_speed_rad_s must be finite and >= 0 (0: off)");
  const ContactControl& c = s.contact;
  if (!(c.regularization > 0.0 && std::isfinite(c.regularization)) || !(c.desired_contact_m >= 0.0) ||
      !(c.still_m_s >= 0.0) || !(c.max_sole_tilt_deg >= 0.0 && c.max_sole_tilt_deg < 90.0) || !(c.stance_rest_ticks >= 1.0) ||
      !(c.load_ramp >= 0.0) || !(c.touching_m >= 0.0 && std::isfinite(c.touching_m)) ||
      !(c.min_sink_fraction < 1.0))
    throw std::invalid_argument(
        "tracker: contact control needs a finite regularization > 0, desired_contact_m >= 0, still_m_s >= 0, "
        "max_sole_tilt_deg in [0, 90), stance_rest_ticks >= 1, load_ramp >= 0, a finite touching_m >= 0 and "
        "min_sink_fraction < 1");
  sized(s.muscles.per_body, "muscles.per_body");
  for (double x : s.muscles.per_body)
    if (!(x >= 0.0 && x <= 1.0)) throw std::invalid_argument("tracker: muscle strengths must be in [0, 1]");
  if (!(s.muscles.blend_weight >= 0.0 && s.muscles.blend_weight <= 1.0))
    throw std::invalid_argument("tracker: muscles.blend_weight must be in [0, 1]");
  if (!(s.root.max_force >= 0.0) || !(s.root.max_moment >= 0.0))
    throw std::invalid_argument("tracker: the root's budgets must be >= 0");
  const RecoverySettings& r = s.recovery;
  for (double x : {r.unpin_speed_m_s, r.drift_m, r.drift_rad, r.rest_speed_m_s, r.rest_hold_s, r.unpinned_max_s,
                   r.lying_tilt_rad, r.ramp_s, r.blend_s, r.lift_s, r.dead_damping_per_s, r.max_angular_speed_rad_s})
    if (!(x >= 0.0) || !std::isfinite(x))
      throw std::invalid_argument("tracker: the recovery's thresholds and times must be finite and >= 0");
  if (!(r.unpinned_strength >= 0.0 && r.unpinned_strength <= 1.0 && r.hit_strength >= 0.0 && r.hit_strength <= 1.0))
    throw std::invalid_argument("tracker: the recovery's strengths must be in [0, 1]");
  sized(s.gains.kp_per_body, "gains.kp_per_body");
  sized(s.gains.kv_per_body, "gains.kv_per_body");
  return s;
}

void Tracker::set_settings(TrackerSettings settings) {
  settings = checked(std::move(settings), motion_->simulated_model());
  // The desired motion to follow. theta* depends on beta: made (or shared)
  // before anything is committed, so that a failure keeps the old settings.
  const double beta = settings.error.beta;
  std::shared_ptr<const DesiredMotion> compensated = compensated_beta_ == beta ? compensated_ : nullptr;
  const bool feedforward = settings.error.method == ErrorMethod::feedforward_compensation;
  if (feedforward && !compensated) compensated = motion_->feedforward_compensated(beta);
  std::shared_ptr<const DesiredMotion> target = feedforward ? compensated : motion_->desired();
  settings_ = std::move(settings);
  compensated_ = std::move(compensated);
  compensated_beta_ = beta;
  if (target != target_) held_frame_ = -1;  // the hold target was another motion's
  target_ = std::move(target);
  if (!scratch_) scratch_ = std::make_unique<Scratch>(*motion_);
  const TorqueLimits limits{settings_.torque_limit, settings_.torque_limit_per_body};
  if (limits.any() && !scratch_->limit)
    scratch_->limit = std::make_unique<TorqueLimitWorkspace>(motion_->controller_model());
}

void Tracker::set_method(ErrorMethod method) {
  TrackerSettings s = settings_;
  s.error.method = method;
  set_settings(std::move(s));
}

void Tracker::set_beta(double beta) {
  TrackerSettings s = settings_;
  s.error.beta = beta;
  set_settings(std::move(s));
}

void Tracker::set_gains(Gains gains) {
  TrackerSettings s = settings_;
  s.gains = std::move(gains);
  set_settings(std::move(s));
}

const Measurement& Tracker::last_measurement() const { return scratch_->measured; }
std::span<const double> Tracker::last_torques() const { return scratch_->tau; }
std::span<const CompensationTarget> Tracker::compensation() const { return scratch_->compensation; }
const Trajectory& Tracker::tracked_trajectory() const { return target_->trajectory(); }

void Tracker::restart(int frame) {
  frame_ = std::clamp(frame, 0, motion_->frame_count() - 1);
  // On the motion followed (theta* under the feed-forward compensation).
  const int valid = target_->nearest_valid_frame(frame_);  // >= 0: DesiredMotion checked
  place(target_->trajectory().state(valid));
  last_valid_frame_ = valid;
  has_previous_ = false;
  recovery_->reset(static_cast<double>(status_.ticks) / motion_->rate_hz());
  if (status_.state != RecoveryState::tracking) {
    status_.last_change = StateChange{status_.state, RecoveryState::tracking, status_.ticks, -1, 0.0, "restart"};
    status_.state = RecoveryState::tracking;
    status_.state_since_tick = status_.ticks;
    ++status_.state_changes;
  }
}

void Tracker::force_state(RecoveryState state) { recovery_->force(state); }
void Tracker::set_state_callback(std::function<void(const StateChange&)> callback) {
  recovery_->set_callback(std::move(callback));
}
namespace {
constexpr const char* getup_facedown_file = "humanoid3d_getup_facedown.txt";
constexpr const char* getup_faceup_file = "humanoid3d_getup_faceup.txt";
}  // namespace

std::string missing_getup_clip(const std::filesystem::path& dir) {
  for (const char* f : {getup_facedown_file, getup_faceup_file})
    if (!std::filesystem::exists(dir / f)) return f;
  return "";
}

GetUpMotions load_getup_clips(const std::filesystem::path& dir, double rate_hz) {
  MotionOptions o;
  o.rate_hz = rate_hz;
  return GetUpMotions{load_motion(dir / getup_facedown_file, o), load_motion(dir / getup_faceup_file, o)};
}

void Tracker::set_getup_clips(const RetargetedMotion& face_down, const RetargetedMotion& face_up) {
  for (const RetargetedMotion* m : {&face_down, &face_up})
    if (std::abs(m->rate_hz - motion_->rate_hz()) > 1e-9)
      throw std::invalid_argument("tracker: the get-up clip " + m->info.source_file.string() + " is at " +
                                  std::to_string(m->rate_hz) + " Hz, the tracker's motion at " +
                                  std::to_string(motion_->rate_hz()) + " Hz");
  const Differences d = motion_->options().differences;
  recovery_->set_getup_clips(GetUpClips{make_getup_clip(trajectory_model(), face_down, d),
                                        make_getup_clip(trajectory_model(), face_up, d)});
}
bool Tracker::has_getup_clips() const { return recovery_->has_getup_clips(); }
void Tracker::push(int body, const Vec3& impulse_world_ns, const Vec3& point_world_m, double duration_s) {
  if (body < 0 || body >= simulated_model().body_count())
    throw std::invalid_argument("tracker: push on body " + std::to_string(body) + ", expected 0.." +
                                std::to_string(simulated_model().body_count() - 1));
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s) || !std::isfinite(glm::length(impulse_world_ns)) ||
      !std::isfinite(glm::length(point_world_m)))
    throw std::invalid_argument("tracker: a push needs a finite impulse, point and duration >= 0");
  recovery_->push(body, impulse_world_ns, point_world_m, duration_s);
}
void Tracker::read_display_poses(std::span<BodyPose> poses) const {
  character_->read_poses(poses);
  const double w = std::clamp(settings_.muscles.blend_weight, 0.0, 1.0);
  const TrajectorySample& d = scratch_->followed;
  if (w >= 1.0 || d.poses.empty()) return;
  for (size_t b = 0; b < poses.size() && b < d.poses.size(); ++b) {
    poses[b].origin_world_m = d.poses[b].origin_world_m + w * (poses[b].origin_world_m - d.poses[b].origin_world_m);
    poses[b].world_from_body = slerp_short(d.poses[b].world_from_body, poses[b].world_from_body, w);
  }
}

// Sets the character on `state`; in contact mode, lifted along the world's
// up until no collider starts inside a static object (two tests: a slope
// can need a second step), plus a millimetre.
void Tracker::place(const State& state) {
  character_->set_state(state);
  if (!colliders_) return;
  const btVector3 g = world_.getGravity();
  const Vec3 up = g.length2() > 0 ? -glm::normalize(Vec3(g.x(), g.y(), g.z())) : Vec3(0, 0, 1);
  State& placed = scratch_->placed;
  placed = state;
  for (int round = 0; round < 3; ++round) {
    const double lift = clearance_lift_m(world_, *colliders_, up);
    if (!(lift > 0.0)) return;
    placed.root_position_world_m += (lift + 1e-3) * up;
    character_->set_state(placed);
  }
}

// The contact-aware controller (pdtrack/settings.hpp ContactControl): the
// root's required wrench, tau's root block from eq. (11) as if floating, is
// distributed over the static contacts that touch now and whose body the
// desired motion holds at that surface too (planning at a foot that is
// leaving, or at a stale manifold point, would have Bullet deliver none of
// it: docs/contacts.md); then the torques again with those forces acting.
void Tracker::plan_contacts(const TrajectorySample& desired) {
  ContactPlan* plan = scratch_->plan.get();
  if (!plan) return;
  plan->clear();
  if (!settings_.contact.aware) return;
  // Unpinned or dead the character follows no stance the plan could hold:
  // it falls towards a clip frozen at the hit, or lies limp, and a plan
  // would put ground forces under feet the motion no longer stands on.
  // The paper's torques then, without ground forces (docs/recovery.md).
  const RecoveryState state = recovery_->state();
  if (state == RecoveryState::unpinned || state == RecoveryState::dead) return;
  Scratch& w = *scratch_;
  const ContactControl& control = settings_.contact;
  const Model& model = controller_model();
  // The desired bodies' shapes: theta's (scale 1) or theta*'s (the simulated model's).
  const ContactModel& contact = *motion_->contact_model();
  const auto& desired_shapes = target_ == motion_->desired() ? contact.desired_geometry : contact.geometry;
  // At the bodies' poses now, not where the last step's collision detection
  // found them: that was before the step moved the feet, and a point it saw
  // touching may be lifted off now (docs/contact-control.md, "Which contacts").
  // The points within touching_m, where forces can be planned, and those
  // the last step pushed at, whose impulses bound the load (step 4).
  plan->found = std::min(
      read_contact_points(world_, *colliders_, plan->points, control.touching_m, ContactPointPose::current),
      ContactPlan::point_capacity);
  // The plan is made with Bullet's own velocities, not the paper's backward
  // differences (which the error measurement keeps): the contacts act on
  // Bullet's velocities, and a plan from velocities half a tick old asks
  // the ground for forces it does not deliver (docs/contact-control.md).
  const double step_s = 1.0 / motion_->rate_hz();
  with_simulator_velocities(simulated_model(), w.measured, w.simulated, plan->physical);
  select_standing_soles(plan->physical, desired.poses, contact.geometry, desired_shapes, control, *plan);
  // The points it stands on come to rest (control/stance_constraint.hpp), and
  // the root's required wrench for those accelerations.
  const auto commanded = w.controller.commanded_acceleration();
  std::copy(commanded.begin(), commanded.end(), plan->qdd.begin());
  constrain_contact_accelerations(model, plan->physical, plan->active(), 1.0 / (control.stance_rest_ticks * step_s),
                                  plan->qdd);
  if (plan->planned_count > 0) rnea(model, plan->physical.state, plan->qdd, plan->rnea, w.tau);
  const ConeCut cut = unrefusable_cones(model, control, *plan);
  plan->last = distribute_root_wrench(plan->active(), plan->physical.poses[0].origin_world_m, block3(w.tau, 0),
                                      block3(w.tau, 3), control.regularization, cut, plan->distribution);
  const double weight_n = model.total_mass_kg() * glm::length(model.gravity_world());
  limit_to_delivered_load(control, weight_n, step_s, *plan);
  planned_body_wrenches(plan->physical, *plan);
  // tau = ID(q, qdot, qddot*, f_ext): the legs push, the root keeps the residual.
  rnea(model, plan->physical.state, plan->qdd, plan->rnea, w.tau, plan->wrenches);
}

std::span<const PlannedContact> Tracker::planned_contacts() const {
  const ContactPlan* plan = scratch_->plan.get();
  return plan ? std::span<const PlannedContact>(plan->planned.data(), static_cast<size_t>(plan->planned_count))
              : std::span<const PlannedContact>{};
}

int Tracker::contact_points(std::span<ContactPoint> out) const {
  return colliders_ ? read_contact_points(world_, *colliders_, out) : 0;
}

RootWrench Tracker::root_wrench() const {
  return RootWrench{block3(scratch_->tau, 0), block3(scratch_->tau, 3)};
}

void Tracker::report(const std::string& what, const char* recovery) {
  ++status_.divergence_events;
  status_.last_event_tick = status_.ticks;
  char head[96];
  std::snprintf(head, sizeof head, "tick %lld, frame %d: ", status_.ticks, frame_);
  status_.last_event = head + what + "; " + recovery;
  if (status_.divergence_events > log_every_event_first && status_.ticks - last_logged_tick_ < log_interval_ticks) {
    ++suppressed_log_lines_;
    return;
  }
  std::string line = "tracker: " + status_.last_event;
  if (suppressed_log_lines_ > 0)
    line += " (" + std::to_string(suppressed_log_lines_) + " more events since the last line)";
  suppressed_log_lines_ = 0;
  last_logged_tick_ = status_.ticks;
  if (log_) log_(line);
  else std::fprintf(stderr, "pdtrack: %s\n", line.c_str());
}

// The last valid desired pose with zero velocity and acceleration: a still target.
void Tracker::hold_target(int frame) {
  if (held_frame_ == frame) return;
  const State& s = target_->trajectory().state(frame);
  State& held = scratch_->held;
  held.root_position_world_m = s.root_position_world_m;
  held.rotation = s.rotation;
  std::fill(held.velocity.begin(), held.velocity.end(), 0.0);
  held_frame_ = frame;
}

double Tracker::angular_speed_limit_rad_s() const {
  const double tracking_rad_s = settings_.max_angular_speed_rad_s;  // 0: off
  const double off_tracking_rad_s = settings_.recovery.max_angular_speed_rad_s;
  if (recovery_->state() == RecoveryState::tracking || off_tracking_rad_s <= 0.0) return tracking_rad_s;
  return tracking_rad_s > 0.0 ? std::min(tracking_rad_s, off_tracking_rad_s) : off_tracking_rad_s;
}

void Tracker::pre_tick(double step_s) {
  ++status_.ticks;
  const double max_angular_speed_rad_s = angular_speed_limit_rad_s();
  if (max_angular_speed_rad_s > 0.0 && character_->clamp_angular_speeds(max_angular_speed_rad_s) > 0)
    ++status_.angular_speed_clamped_ticks;
  Scratch& w = *scratch_;
  const DesiredMotion& target = *target_;  // theta, or theta* (feed-forward compensation)
  const Trajectory& trajectory = target.trajectory();
  const int last = trajectory.frame_count() - 1;
  if (frame_ >= last && settings_.loop) restart(0);
  const int n = std::min(frame_, last);

  // 1. The target. A corrupt frame is never tracked, nor reset to (the
  // TrackedMotion checked every frame once). Once a non-looping clip has
  // reached its last frame the motion has ended: its pose is held at rest,
  // since that frame's velocity and acceleration would have the character
  // strain after a pose that no longer moves.
  TrajectorySample desired = trajectory.sample(n);
  const bool valid = target.frame_valid(n);
  if (valid) last_valid_frame_ = n;
  if (!valid || finished()) {
    hold_target(last_valid_frame_);
    desired = TrajectorySample{&w.held, w.zero_acceleration, trajectory.sample(last_valid_frame_).poses,
                               w.zero_velocities};
  }
  if (!valid) {
    ++status_.held_targets;
    report(target.frame_problem(n),
           ("holding the target of frame " + std::to_string(last_valid_frame_) + ", at rest").c_str());
  }
  last_tracked_frame_ = last_valid_frame_;

  // 2. The measured state (Bullet's, after whatever the last step and the game did).
  character_->read_state(w.simulated);
  std::string bad = check_state("state", w.simulated);
  if (bad.empty()) {
    std::swap(w.measured, w.previous);
    measure(simulated_model(), w.simulated, settings_.velocity, has_previous_ ? &w.previous : nullptr, step_s,
            w.measured);
    // The measured configuration is the one just checked (measure copies
    // it); only its velocity, by differences, and the world poses are new.
    const std::span<const double> v = w.measured.state.velocity;
    if (const long long k = first_bad_value(v, Limits::velocity); k >= 0)
      bad = describe("measured velocity", k, v[static_cast<size_t>(k)]);
    if (bad.empty()) bad = check_world("measured", w.measured.poses, w.measured.velocities);
  }

  // What to follow in the recovery's state (the clip re-anchored, a get-up, a blend).
  if (bad.empty()) {
    recovery_->apply_pushes(*character_, w.measured.poses, step_s);
    // The recovery runs on the tracker's own clock: the clip's frame stops while it is down.
    Recovery::TickInput in{static_cast<double>(status_.ticks) * step_s, &desired, &w.measured, &settings_, &world_, colliders_.get()};
    desired = recovery_->target(in, status_);
  }
  if (joint_limits_) {
    status_.joint_limit_impulse_nms = joint_limits_->last_max_impulse_nms();  // of the step just taken
    joint_limits_->set_enabled(settings_.recovery.joint_limits && recovery_->state() != RecoveryState::tracking);
    status_.joint_limits_on = joint_limits_->enabled();
  }
  w.followed = desired;

  // 3. The torques, then the torque limit's hybrid solve (checked like them).
  if (bad.empty()) {
    tracking_torques(controller_model(), trajectory, desired, w.measured, settings_.error, recovery_->gains(),
                     w.controller, w.tau, w.compensation);
    plan_contacts(desired);
    long long k = first_bad_value(w.tau, Limits::torque);
    if (k >= 0) {
      bad = describe("torque", k, w.tau[static_cast<size_t>(k)]);
    } else if (w.limit) {
      const TorqueLimits limits{settings_.torque_limit, recovery_->torque_limit_per_body()};
      if (limit_torques(controller_model(), w.measured.state, w.controller.commanded_acceleration(), limits, *w.limit,
                        w.tau))
        ++status_.torque_limited_ticks;
      if ((k = first_bad_value(w.tau, Limits::torque)) >= 0)
        bad = describe("limited torque", k, w.tau[static_cast<size_t>(k)]);
    }
  }

  if (!bad.empty()) {
    // Never feed a non-finite value to Bullet: put the character back on the
    // (valid) desired motion and apply no torque this tick (gravity only).
    std::fill(w.tau.begin(), w.tau.end(), 0.0);
    place(*desired.state);
    has_previous_ = false;
    if (joint_limits_) joint_limits_->apply_warm_start(step_s, /*placed=*/true);
    ++status_.resets;
    report(bad, "character reset to the desired pose");
  } else {
    const double weight_n = simulated_model().total_mass_kg() * glm::length(simulated_model().gravity_world());
    recovery_->shape_torques(settings_, w.measured, weight_n, w.tau, status_);
    character_->add_generalized_forces(w.tau);
    if (joint_limits_) joint_limits_->apply_warm_start(step_s, /*placed=*/false);
    has_previous_ = true;
  }
  if ((frame_ < last || settings_.loop) && recovery_->clip_runs()) ++frame_;
}

}  // namespace pdtrack
