#include "pdtrack/tracker.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "pdtrack/mass_matrix.hpp"
#include "tracker_guard.hpp"

namespace pdtrack {
namespace {

using Limits = TrackerGuardLimits;
using guard::check_state;
using guard::check_world;
using guard::describe;
using guard::first_bad_value;

// The log is rate-limited: the first few events, then at most one line a second of simulated time.
constexpr int log_every_event_first = 20;
constexpr long long log_interval_ticks = 100;

// Scales a 3-vector block of `tau` down to `limit` in magnitude; true when it did.
bool clip_block(std::span<double> tau, int offset, double limit) {
  const Vec3 t = block3(tau, offset);
  const double n = glm::length(t);
  if (!(n > limit)) return false;
  set_block3(tau, offset, t * (limit / n));
  return true;
}

}  // namespace

TrackedMotionOptions tracked_motion_options(const TrackerOptions& o) {
  return {o.scale, o.differences, o.model_error_fraction, o.model_error_seed};
}

std::shared_ptr<const TrackedMotion> prepare_motion(const RetargetedMotion& motion, const TrackerOptions& options) {
  return std::make_shared<const TrackedMotion>(motion, tracked_motion_options(options));
}

Tracker::Tracker(PhysicsWorld& world, const RetargetedMotion& motion, TrackerOptions options)
    : Tracker(world.bullet(), world.pre_tick(), world.tick_s(), prepare_motion(motion, options), std::move(options)) {}

Tracker::Tracker(PhysicsWorld& world, std::shared_ptr<const TrackedMotion> motion, TrackerOptions options)
    : Tracker(world.bullet(), world.pre_tick(), world.tick_s(), std::move(motion), std::move(options)) {}

Tracker::Tracker(btMultiBodyDynamicsWorld& world, PreTickHub& hub, double tick_s, const RetargetedMotion& motion,
                 TrackerOptions options)
    : Tracker(world, hub, tick_s, prepare_motion(motion, options), std::move(options)) {}

Tracker::Tracker(btMultiBodyDynamicsWorld& world, PreTickHub& hub, double tick_s,
                 std::shared_ptr<const TrackedMotion> motion, TrackerOptions options)
    : world_(world), hub_(hub), options_(std::move(options)), motion_(std::move(motion)) {
  if (!motion_) throw std::invalid_argument("tracker: no motion (a null TrackedMotion)");
  const TrackedMotionOptions& built = motion_->options();
  auto mismatch = [](const char* field, const std::string& asked, const std::string& built_with) {
    return std::invalid_argument("tracker: options." + std::string(field) + " (" + asked +
                                 ") differs from the shared TrackedMotion's (" + built_with +
                                 "): prepare the motion with the same options");
  };
  auto name = [](Differences d) { return std::string(d == Differences::paper ? "paper" : "aligned"); };
  if (options_.scale != built.scale)
    throw mismatch("scale", std::to_string(options_.scale), std::to_string(built.scale));
  if (options_.differences != built.differences)
    throw mismatch("differences", name(options_.differences), name(built.differences));
  if (options_.model_error_fraction != built.model_error_fraction)
    throw mismatch("model_error_fraction", std::to_string(options_.model_error_fraction),
                   std::to_string(built.model_error_fraction));
  if (built.model_error_fraction > 0 && options_.model_error_seed != built.model_error_seed)
    throw mismatch("model_error_seed", std::to_string(options_.model_error_seed),
                   std::to_string(built.model_error_seed));
  if (std::abs(motion_->rate_hz() * tick_s - 1.0) > 1e-9)
    throw std::invalid_argument("tracker: the motion's rate (" + std::to_string(motion_->rate_hz()) +
                                " Hz) differs from the physics tick (" + std::to_string(1.0 / tick_s) + " Hz)");
  if (!(options_.torque_limit >= 0.0)) throw std::invalid_argument("tracker: torque_limit must be >= 0 (0 = off)");
  set_beta(options_.error.beta);
  const Model& simulated = motion_->simulated_model();
  character_ = std::make_unique<BulletCharacter>(simulated);
  workspace_ = std::make_unique<ControllerWorkspace>(motion_->controller_model());
  simulated_state_ = State::zero(simulated);
  measured_ = std::make_unique<Measurement>(simulated);
  previous_ = std::make_unique<Measurement>(simulated);
  tau_.assign(static_cast<size_t>(simulated.dof()), 0.0);
  compensation_.resize(static_cast<size_t>(simulated.body_count()));
  if (options_.torque_limit > 0 || !options_.torque_limit_per_body.empty())
    limit_ = std::make_unique<TorqueLimitScratch>(motion_->controller_model());
  held_state_ = State::zero(motion_->trajectory_model());
  zero_acceleration_.assign(static_cast<size_t>(motion_->trajectory_model().dof()), 0.0);
  zero_velocities_.assign(static_cast<size_t>(motion_->trajectory_model().body_count()), BodyVelocity{});
  character_->add_to(world_);
  restart(0);
  // Two callbacks: the forces are reset to gravity before any callback adds
  // to them (pre_tick_hub.hpp), then the torques are applied.
  clear_handle_ = hub_.add([this](double) { character_->begin_tick(); }, TickPhase::clear_forces);
  hub_handle_ = hub_.add([this](double step_s) { pre_tick(step_s); });
}

Tracker::~Tracker() {
  hub_.remove(clear_handle_);
  hub_.remove(hub_handle_);
  character_->remove_from(world_);
}

void Tracker::set_beta(double beta) {
  if (!(beta >= 0.0 && beta <= 1.0)) throw std::invalid_argument("tracker: beta must be in [0, 1]");
  options_.error.beta = beta;
}

void Tracker::restart(int frame) {
  frame_ = std::clamp(frame, 0, trajectory().frame_count() - 1);
  const int valid = motion_->nearest_valid_frame(frame_);  // >= 0: TrackedMotion checked
  character_->set_state(trajectory().state(valid));
  last_valid_frame_ = valid;
  has_previous_ = false;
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
  if (options_.log) options_.log(line);
  else std::fprintf(stderr, "pdtrack: %s\n", line.c_str());
}

// The last valid desired pose with zero velocity and acceleration: a still target.
void Tracker::hold_target(int frame) {
  if (held_frame_ == frame) return;
  const State& s = trajectory().state(frame);
  held_state_.root_position_world_m = s.root_position_world_m;
  held_state_.rotation = s.rotation;
  std::fill(held_state_.velocity.begin(), held_state_.velocity.end(), 0.0);
  held_frame_ = frame;
}

// The torque limit as actuator saturation that the rest of the body knows
// about (hybrid dynamics, Featherstone 2008 sec. 9.2): a saturated joint
// gets its limit (its computed torque scaled down, direction kept) and the
// acceleration that torque produces; every other joint still gets the torque
// for its commanded acceleration, given that motion of the saturated ones.
// tau = H qdd + C is affine in qdd, so with S the saturated coordinates
//   H_SS dqdd_S = tau_target_S - tau(qdd)_S,   qdd_S += dqdd_S,   tau = ID(qdd)
// is exact in one step; joints pushed over their limit by it join S and the
// step repeats (at most once per joint). Plain clipping instead leaves the
// ancestors' torques computed for accelerations the clipped subtree no
// longer has: the root then spins the character up within a fraction of a
// second (docs/reliability.md).
struct Tracker::TorqueLimitScratch {
  MassMatrixWorkspace mass;
  RneaWorkspace rnea;
  std::vector<double> H, qdd, tau, target, L, rhs;
  explicit TorqueLimitScratch(const Model& m)
      : mass(m), rnea(m), H(static_cast<size_t>(m.dof() * m.dof())), qdd(static_cast<size_t>(m.dof())), tau(qdd.size()),
        target(qdd.size()) {}
};

namespace {

// Solves A x = b in place (b becomes x) for a symmetric positive definite A
// (n x n, row-major, overwritten by its Cholesky factor). False if not SPD.
bool cholesky_solve(std::vector<double>& A, std::vector<double>& b, size_t n) {
  for (size_t j = 0; j < n; ++j) {
    double d = A[j * n + j];
    for (size_t k = 0; k < j; ++k) d -= A[j * n + k] * A[j * n + k];
    if (!(d > 0)) return false;
    d = std::sqrt(d);
    A[j * n + j] = d;
    for (size_t i = j + 1; i < n; ++i) {
      double v = A[i * n + j];
      for (size_t k = 0; k < j; ++k) v -= A[i * n + k] * A[j * n + k];
      A[i * n + j] = v / d;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    double v = b[i];
    for (size_t k = 0; k < i; ++k) v -= A[i * n + k] * b[k];
    b[i] = v / A[i * n + i];
  }
  for (size_t i = n; i-- > 0;) {
    double v = b[i];
    for (size_t k = i + 1; k < n; ++k) v -= A[k * n + i] * b[k];
    b[i] = v / A[i * n + i];
  }
  return true;
}

}  // namespace

void Tracker::limit_torques() {
  // Blocks of 3 coordinates, each with its limit: the root's moment and
  // force (offsets 0 and 3), then each joint's torque.
  if (!limit_) return;  // no limit configured (the scratch exists exactly when one is)
  const int bodies = simulated_model().body_count();
  auto limit_of = [&](int i) {
    const auto u = static_cast<size_t>(i);
    return u < options_.torque_limit_per_body.size() && options_.torque_limit_per_body[u] >= 0
               ? options_.torque_limit_per_body[u]
               : options_.torque_limit;
  };
  auto block_offset = [](int b) { return b <= 1 ? 3 * b : Model::dof_offset(b - 1); };  // block b: 0 moment, 1 force, b >= 2 joint b - 1
  auto block_limit = [&](int b) { return limit_of(b <= 1 ? 0 : b - 1); };
  const int blocks = bodies + 1;
  auto over = [&](std::span<const double> tau, int b) {
    const double l = block_limit(b);
    return l > 0 && glm::length(block3(tau, block_offset(b))) > l;
  };
  bool any = false;
  for (int b = 0; b < blocks && !any; ++b) any = over(tau_, b);
  if (!any) return;
  ++status_.torque_limited_ticks;

  TorqueLimitScratch& w = *limit_;
  const Model& model = controller_model();
  const auto dof = static_cast<size_t>(model.dof());
  mass_matrix(model, measured_->state, w.mass, w.H);
  const auto cmd = workspace_->commanded_acceleration();
  std::copy(cmd.begin(), cmd.end(), w.qdd.begin());
  std::copy(tau_.begin(), tau_.end(), w.tau.begin());
  std::vector<int> saturated;  // coordinates in S
  std::vector<bool> in_s(static_cast<size_t>(blocks), false);
  for (int round = 0; round <= blocks; ++round) {
    bool grew = false;
    for (int b = 0; b < blocks; ++b) {
      if (in_s[static_cast<size_t>(b)] || !over(w.tau, b)) continue;
      in_s[static_cast<size_t>(b)] = grew = true;
      const int o = block_offset(b);
      const Vec3 t = block3(w.tau, o);
      set_block3(w.target, o, t * (block_limit(b) / glm::length(t)));
      for (int k = 0; k < 3; ++k) saturated.push_back(o + k);
    }
    if (!grew) break;
    const size_t m = saturated.size();
    w.L.resize(m * m);
    w.rhs.resize(m);
    for (size_t r = 0; r < m; ++r) {
      const auto sr = static_cast<size_t>(saturated[r]);
      w.rhs[r] = w.target[sr] - w.tau[sr];
      for (size_t c = 0; c < m; ++c) w.L[r * m + c] = w.H[sr * dof + static_cast<size_t>(saturated[c])];
    }
    if (!cholesky_solve(w.L, w.rhs, m)) break;  // H is SPD; never expected
    for (size_t r = 0; r < m; ++r) w.qdd[static_cast<size_t>(saturated[r])] += w.rhs[r];
    rnea(model, measured_->state, w.qdd, w.rnea, w.tau);
  }
  std::copy(w.tau.begin(), w.tau.end(), tau_.begin());
  // Round-off (and a failed solve) never leaves a block above its limit.
  for (int b = 0; b < blocks; ++b)
    if (block_limit(b) > 0) clip_block(tau_, block_offset(b), block_limit(b));
}

void Tracker::pre_tick(double step_s) {
  ++status_.ticks;
  const Trajectory& trajectory = motion_->trajectory();
  const int last = trajectory.frame_count() - 1;
  if (frame_ >= last && options_.loop) restart(0);
  const int n = std::min(frame_, last);

  // 1. The target. A corrupt frame is never tracked, nor reset to (the
  // TrackedMotion checked every frame once). Once a non-looping clip has
  // reached its last frame the motion has ended: its pose is held at rest,
  // since that frame's velocity and acceleration would have the character
  // strain after a pose that no longer moves.
  TrajectorySample desired = trajectory.sample(n);
  const bool valid = motion_->frame_valid(n);
  if (valid) last_valid_frame_ = n;
  if (!valid || finished()) {
    hold_target(last_valid_frame_);
    desired = TrajectorySample{&held_state_, zero_acceleration_, trajectory.sample(last_valid_frame_).poses,
                               zero_velocities_};
  }
  if (!valid) {
    ++status_.held_targets;
    report(motion_->frame_problem(n),
           ("holding the target of frame " + std::to_string(last_valid_frame_) + ", at rest").c_str());
  }
  last_tracked_frame_ = last_valid_frame_;

  // 2. The measured state (Bullet's, after whatever the last step and the game did).
  character_->read_state(simulated_state_);
  std::string bad = check_state("state", simulated_state_);
  if (bad.empty()) {
    std::swap(measured_, previous_);
    measure(simulated_model(), simulated_state_, options_.velocity, has_previous_ ? previous_.get() : nullptr, step_s,
            *measured_);
    // The measured configuration is the one just checked (measure copies
    // it); only its velocity, by differences, and the world poses are new.
    const std::span<const double> v = measured_->state.velocity;
    if (const long long k = first_bad_value(v, Limits::velocity); k >= 0)
      bad = describe("measured velocity", k, v[static_cast<size_t>(k)]);
    if (bad.empty()) bad = check_world("measured", measured_->poses, measured_->velocities);
  }

  // 3. The torques.
  if (bad.empty()) {
    tracking_torques(controller_model(), trajectory, desired, *measured_, options_.error, options_.gains, *workspace_,
                     tau_, compensation_);
    long long k = first_bad_value(tau_, Limits::torque);
    if (k >= 0) {
      bad = describe("torque", k, tau_[static_cast<size_t>(k)]);
    } else {
      limit_torques();  // its solve is checked like the torques themselves
      if ((k = first_bad_value(tau_, Limits::torque)) >= 0)
        bad = describe("limited torque", k, tau_[static_cast<size_t>(k)]);
    }
  }

  if (!bad.empty()) {
    // Never feed a non-finite value to Bullet: put the character back on the
    // (valid) desired motion and apply no torque this tick (gravity only).
    std::fill(tau_.begin(), tau_.end(), 0.0);
    character_->set_state(*desired.state);
    has_previous_ = false;
    ++status_.resets;
    report(bad, "character reset to the desired pose");
  } else {
    character_->add_generalized_forces(tau_);
    has_previous_ = true;
  }
  if (frame_ < last || options_.loop) ++frame_;
}

}  // namespace pdtrack
