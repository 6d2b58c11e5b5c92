#include "pdtrack/tracker.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "pdtrack/model_perturbation.hpp"

namespace pdtrack {
namespace {

// Values past these are not motion but a diverging simulation (docs/reliability.md).
constexpr double absurd_torque = 1e7;    // N m or N
constexpr double absurd_state = 1e4;     // m, m/s, rad/s

}  // namespace

Tracker::Tracker(PhysicsWorld& world, const RetargetedMotion& motion, TrackerOptions options)
    : Tracker(world.bullet(), world.pre_tick(), world.tick_s(), motion, std::move(options)) {}

Tracker::Tracker(btMultiBodyDynamicsWorld& world, PreTickHub& hub, double tick_s, const RetargetedMotion& motion,
                 TrackerOptions options)
    : world_(world), hub_(hub), options_(std::move(options)) {
  if (std::abs(motion.rate_hz * tick_s - 1.0) > 1e-9)
    throw std::invalid_argument("tracker: the motion's rate (" + std::to_string(motion.rate_hz) +
                                " Hz) differs from the physics tick (" + std::to_string(1.0 / tick_s) + " Hz)");
  set_beta(options_.error.beta);
  original_ = std::make_unique<Model>(build_human_model(motion.subject, motion.skeleton, 1.0));
  simulated_ = std::make_unique<Model>(build_human_model(motion.subject, motion.skeleton, options_.scale));
  controller_ = std::make_unique<Model>(
      options_.model_error_fraction > 0
          ? perturbed_model(*simulated_, options_.model_error_fraction, options_.model_error_seed)
          : *simulated_);
  trajectory_ = std::make_unique<Trajectory>(*original_, motion.frames, motion.rate_hz, options_.differences);
  character_ = std::make_unique<BulletCharacter>(*simulated_);
  workspace_ = std::make_unique<ControllerWorkspace>(*controller_);
  simulated_state_ = State::zero(*simulated_);
  measured_ = std::make_unique<Measurement>(*simulated_);
  previous_ = std::make_unique<Measurement>(*simulated_);
  tau_.assign(static_cast<size_t>(simulated_->dof()), 0.0);
  compensation_.resize(static_cast<size_t>(simulated_->body_count()));
  character_->add_to(world_);
  restart(0);
  hub_handle_ = hub_.add([this](double step_s) { pre_tick(step_s); });
}

Tracker::~Tracker() {
  hub_.remove(hub_handle_);
  character_->remove_from(world_);
}

void Tracker::set_beta(double beta) {
  if (!(beta >= 0.0 && beta <= 1.0)) throw std::invalid_argument("tracker: beta must be in [0, 1]");
  options_.error.beta = beta;
}

void Tracker::restart(int frame) {
  frame_ = std::clamp(frame, 0, trajectory_->frame_count() - 1);
  character_->set_state(trajectory_->state(frame_));
  has_previous_ = false;
}

bool Tracker::guard(const char* what, std::span<const double> values, double limit) {
  for (size_t k = 0; k < values.size(); ++k) {
    if (std::isfinite(values[k]) && std::abs(values[k]) <= limit) continue;
    ++status_.divergence_events;
    char line[200];
    std::snprintf(line, sizeof line, "tick %lld, frame %d: %s[%zu] = %g; character reset to the desired pose",
                  status_.ticks, frame_, what, k, values[k]);
    status_.last_event = line;
    std::fprintf(stderr, "pdtrack: %s\n", line);
    return false;
  }
  return true;
}

void Tracker::pre_tick(double step_s) {
  ++status_.ticks;
  if (frame_ >= trajectory_->frame_count() - 1 && options_.loop) restart(0);
  character_->read_state(simulated_state_);
  std::swap(measured_, previous_);
  measure(*simulated_, simulated_state_, options_.velocity, has_previous_ ? previous_.get() : nullptr, step_s,
          *measured_);
  const TrajectorySample desired = trajectory_->sample(std::min(frame_, trajectory_->frame_count() - 1));
  bool ok = guard("state velocity", measured_->state.velocity, absurd_state);
  if (ok) {
    tracking_torques(*controller_, *trajectory_, desired, *measured_, options_.error, options_.gains, *workspace_,
                     tau_, compensation_);
    ok = guard("torque", tau_, absurd_torque);
  }
  character_->begin_tick();
  if (!ok) {
    // Never feed a non-finite value to Bullet: put the character back on the
    // desired motion and apply no torque this tick (gravity only).
    std::fill(tau_.begin(), tau_.end(), 0.0);
    character_->set_state(*desired.state);
    has_previous_ = false;
  } else {
    if (options_.torque_limit > 0)
      for (double& t : tau_) t = std::clamp(t, -options_.torque_limit, options_.torque_limit);
    character_->add_generalized_forces(tau_);
    has_previous_ = true;
  }
  if (frame_ < trajectory_->frame_count() - 1 || options_.loop) ++frame_;
}

}  // namespace pdtrack
