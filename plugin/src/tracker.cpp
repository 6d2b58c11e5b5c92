#include "pdtrack/tracker.hpp"

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "pdtrack/mass_matrix.hpp"
#include "pdtrack/model_perturbation.hpp"

namespace pdtrack {
namespace {

using Limits = TrackerGuardLimits;

// The log is rate-limited: the first few events, then at most one line a second of simulated time.
constexpr int log_every_event_first = 20;
constexpr long long log_interval_ticks = 100;

bool finite(double v, double limit) { return std::isfinite(v) && std::abs(v) <= limit; }
bool finite(const Vec3& v, double limit) { return finite(v.x, limit) && finite(v.y, limit) && finite(v.z, limit); }
bool finite(const Quat& q) {
  // Any non-zero finite quaternion is a rotation once normalised; zero or huge ones are not.
  const double n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  return std::isfinite(n) && n > 1e-12;
}

// The first bad value of `values` (non-finite or |v| > limit), or -1.
long long first_bad_value(std::span<const double> values, double limit) {
  for (size_t k = 0; k < values.size(); ++k)
    if (!finite(values[k], limit)) return static_cast<long long>(k);
  return -1;
}

std::string describe(const char* what, long long k, double v) {
  char line[160];
  std::snprintf(line, sizeof line, "%s[%lld] = %g", what, k, v);
  return line;
}

// The first bad value of a state (root position, rotations, velocity), described; empty when none.
std::string check_state(const char* what, const State& s) {
  const Vec3& p = s.root_position_world_m;
  for (int k = 0; k < 3; ++k)
    if (!finite(p[k], Limits::position_m)) return describe((std::string(what) + " root position").c_str(), k, p[k]);
  for (size_t i = 0; i < s.rotation.size(); ++i) {
    const Quat& q = s.rotation[i];
    if (!finite(q)) {
      char line[200];
      std::snprintf(line, sizeof line, "%s rotation[%zu] = (%g, %g, %g, %g)", what, i, q.w, q.x, q.y, q.z);
      return line;
    }
  }
  for (size_t k = 0; k < s.velocity.size(); ++k)
    if (!finite(s.velocity[k], Limits::velocity))
      return describe((std::string(what) + " velocity").c_str(), static_cast<long long>(k), s.velocity[k]);
  return {};
}

std::string check_world(const char* what, std::span<const BodyPose> poses, std::span<const BodyVelocity> velocities) {
  for (size_t i = 0; i < poses.size(); ++i) {
    if (!finite(poses[i].world_from_body) || !finite(poses[i].origin_world_m, Limits::position_m))
      return describe((std::string(what) + " world pose of body").c_str(), static_cast<long long>(i),
                      poses[i].origin_world_m.x);
  }
  for (size_t i = 0; i < velocities.size(); ++i) {
    if (!finite(velocities[i].omega_world, Limits::velocity) ||
        !finite(velocities[i].origin_velocity_world, Limits::velocity))
      return describe((std::string(what) + " world velocity of body").c_str(), static_cast<long long>(i),
                      glm::length(velocities[i].omega_world) + glm::length(velocities[i].origin_velocity_world));
  }
  return {};
}

std::string check_sample(const TrajectorySample& d) {
  std::string bad = check_state("target", *d.state);
  if (!bad.empty()) return bad;
  const long long k = first_bad_value(d.acceleration, Limits::acceleration);
  if (k >= 0) return describe("target acceleration", k, d.acceleration[static_cast<size_t>(k)]);
  return check_world("target", d.poses, d.velocities);
}

// Scales a 3-vector block of `tau` down to `limit` in magnitude; true when it did.
bool clip_block(std::span<double> tau, int offset, double limit) {
  const Vec3 t = block3(tau, offset);
  const double n = glm::length(t);
  if (!(n > limit)) return false;
  set_block3(tau, offset, t * (limit / n));
  return true;
}

}  // namespace

Tracker::Tracker(PhysicsWorld& world, const RetargetedMotion& motion, TrackerOptions options)
    : Tracker(world.bullet(), world.pre_tick(), world.tick_s(), motion, std::move(options)) {}

Tracker::Tracker(btMultiBodyDynamicsWorld& world, PreTickHub& hub, double tick_s, const RetargetedMotion& motion,
                 TrackerOptions options)
    : world_(world), hub_(hub), options_(std::move(options)) {
  if (std::abs(motion.rate_hz * tick_s - 1.0) > 1e-9)
    throw std::invalid_argument("tracker: the motion's rate (" + std::to_string(motion.rate_hz) +
                                " Hz) differs from the physics tick (" + std::to_string(1.0 / tick_s) + " Hz)");
  if (!(options_.torque_limit >= 0.0)) throw std::invalid_argument("tracker: torque_limit must be >= 0 (0 = off)");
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
  limit_ = std::make_unique<TorqueLimitScratch>(*controller_);
  held_state_ = State::zero(*original_);
  zero_acceleration_.assign(static_cast<size_t>(original_->dof()), 0.0);
  zero_velocities_.assign(static_cast<size_t>(original_->body_count()), BodyVelocity{});
  if (nearest_valid_frame(0) < 0)
    throw std::invalid_argument("tracker: the motion has no frame with finite, sensible values to track");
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

bool Tracker::sample_ok(int frame) const { return check_sample(trajectory_->sample(frame)).empty(); }

int Tracker::nearest_valid_frame(int frame) const {
  const int n = trajectory_->frame_count();
  for (int d = 0; d < n; ++d) {
    if (frame + d < n && sample_ok(frame + d)) return frame + d;
    if (frame - d >= 0 && d > 0 && sample_ok(frame - d)) return frame - d;
  }
  return -1;
}

void Tracker::restart(int frame) {
  frame_ = std::clamp(frame, 0, trajectory_->frame_count() - 1);
  const int valid = nearest_valid_frame(frame_);  // >= 0: the constructor checked
  character_->set_state(trajectory_->state(valid));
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
  const State& s = trajectory_->state(frame);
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
  const int bodies = simulated_->body_count();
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
  const Model& model = *controller_;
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
  if (frame_ >= trajectory_->frame_count() - 1 && options_.loop) restart(0);
  const int n = std::min(frame_, trajectory_->frame_count() - 1);

  // 1. The target: a corrupt frame is never tracked, nor reset to.
  TrajectorySample desired = trajectory_->sample(n);
  if (const std::string bad = check_sample(desired); bad.empty()) {
    last_valid_frame_ = n;
  } else {
    hold_target(last_valid_frame_);
    const TrajectorySample last = trajectory_->sample(last_valid_frame_);
    desired = TrajectorySample{&held_state_, zero_acceleration_, last.poses, zero_velocities_};
    ++status_.held_targets;
    report(bad, ("holding the target of frame " + std::to_string(last_valid_frame_) + ", at rest").c_str());
  }

  // 2. The measured state (Bullet's, after whatever the last step and the game did).
  character_->read_state(simulated_state_);
  std::string bad = check_state("state", simulated_state_);
  if (bad.empty()) {
    std::swap(measured_, previous_);
    measure(*simulated_, simulated_state_, options_.velocity, has_previous_ ? previous_.get() : nullptr, step_s,
            *measured_);
    bad = check_state("measured", measured_->state);
    if (bad.empty()) bad = check_world("measured", measured_->poses, measured_->velocities);
  }

  // 3. The torques.
  if (bad.empty()) {
    tracking_torques(*controller_, *trajectory_, desired, *measured_, options_.error, options_.gains, *workspace_,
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

  character_->begin_tick();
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
  if (frame_ < trajectory_->frame_count() - 1 || options_.loop) ++frame_;
}

}  // namespace pdtrack
