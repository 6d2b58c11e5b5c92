#include "tracker/recovery.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "math/rotation.hpp"
#include "model/human_topology.hpp"
#include "pdtrack/bullet_character.hpp"
#include "pdtrack/tracker.hpp"
#include "dynamics/torque_limit.hpp"
#include "physics/contact_points.hpp"

namespace pdtrack {

Recovery::Recovery(const Model& trajectory_model, const Model& simulated_model, const Model& controller_model)
    : trajectory_model_(trajectory_model),
      simulated_model_(simulated_model),
      controller_model_(controller_model),
      mass_(controller_model),
      H_(static_cast<size_t>(controller_model.dof() * controller_model.dof())),
      impulse_ns_(static_cast<size_t>(simulated_model.body_count()), 0.0),
      contacts_(64),
      strength_from_(static_cast<size_t>(simulated_model.body_count()), 1.0),
      strength_(strength_from_),
      effective_(strength_from_),
      limit_per_body_(strength_from_),
      from_(State::zero(trajectory_model)),
      anchored_(trajectory_model),
      blended_(trajectory_model) {
  pending_.reserve(8);
  push_duration_s_.reserve(8);
}

void Recovery::force(RecoveryState to) {
  has_forced_ = true;
  forced_ = to;
}

void Recovery::push(int body, const Vec3& impulse_world_ns, const Vec3& point_world_m, double duration_s) {
  // Stored as a duration here and as a force per tick once the tick is known (apply_pushes).
  pending_.push_back(Push{body, impulse_world_ns, point_world_m, -1, glm::length(impulse_world_ns), false});
  pending_.back().force_n = impulse_world_ns;
  push_duration_s_.push_back(duration_s);
}

void Recovery::reset(double now_s) {
  machine_ = RecoveryMachine{RecoveryState::tracking, now_s, -1.0};
  has_forced_ = false;
  pending_.clear();
  push_duration_s_.clear();
  anchor_ = Anchor{};
  getup_ = nullptr;
  blending_ = false;
  std::fill(strength_.begin(), strength_.end(), 1.0);
  root_scale_ = 1.0;
}

void Recovery::apply_pushes(BulletCharacter& character, std::span<const BodyPose> poses, double step_s) {
  std::fill(impulse_ns_.begin(), impulse_ns_.end(), 0.0);
  // A push is its impulse spread evenly over whole ticks: a constant force
  // J / (k h) at a point fixed on the body, for k = round(duration / h) >= 1 ticks.
  size_t kept = 0;
  for (size_t k = 0; k < pending_.size(); ++k) {
    Push p = pending_[k];
    const BodyPose& pose = poses[static_cast<size_t>(p.body)];
    if (p.ticks_left < 0) {
      p.ticks_left = std::max(1, static_cast<int>(std::lround(push_duration_s_[k] / step_s)));
      p.force_n = p.force_n / (p.ticks_left * step_s);
      p.point_m = glm::conjugate(pose.world_from_body) * (p.point_m - pose.origin_world_m);
    }
    character.add_external_force(p.body, p.force_n, world_point(pose, p.point_m));
    if (!p.counted) impulse_ns_[static_cast<size_t>(p.body)] += p.impulse_ns;
    p.counted = true;
    if (--p.ticks_left > 0) {
      pending_[kept] = p;
      push_duration_s_[kept] = push_duration_s_[k];
      ++kept;
    }
  }
  pending_.resize(kept);
  push_duration_s_.resize(kept);
}

void Recovery::observe(const TickInput& in, RecoveryEvents& e) {
  const Measurement& m = *in.measured;
  const RecoverySettings& s = in.settings->recovery;
  e.now_s = in.now_s;
  e.knockable = in.settings->root.mode != RootMode::full;
  const bool watch_hits = s.events && e.knockable &&
                          (machine_.state == RecoveryState::tracking || machine_.state == RecoveryState::recovering);
  // Hits by props and other characters (the last step's impulses; the
  // ground and the character's own bodies are not hits).
  if (watch_hits && in.colliders && in.world) {
    const int n = std::min<int>(read_contact_points(*in.world, *in.colliders, contacts_), static_cast<int>(contacts_.size()));
    for (int k = 0; k < n; ++k) {
      const ContactPoint& p = contacts_[static_cast<size_t>(k)];
      if (p.kind == ContactKind::dynamic) impulse_ns_[static_cast<size_t>(p.body)] += p.normal_impulse_ns;
    }
  }
  for (size_t b = 0; b < impulse_ns_.size(); ++b)
    if (impulse_ns_[b] > e.hit_impulse_ns) {
      e.hit_impulse_ns = impulse_ns_[b];
      e.hit_body = static_cast<int>(b);
    }
  // The root against the desired one (as re-anchored): only tracking drifts.
  if (machine_.state == RecoveryState::tracking) {
    const Vec3 p = anchor_.yaw * in.main->state->root_position_world_m + anchor_.shift_m;
    const Quat q = anchor_.yaw * in.main->state->rotation[0];
    e.root_drift_m = glm::length(m.state.root_position_world_m - p);
    e.root_drift_rad = angle_between_rad(m.state.rotation[0], q);
  }
  double sum = 0.0;
  for (int b = 0; b < simulated_model_.body_count(); ++b) {
    const Vec3& v = m.velocities[static_cast<size_t>(b)].origin_velocity_world;
    sum += simulated_model_.body(b).mass_kg * glm::dot(v, v);
  }
  e.rms_speed_m_s = std::sqrt(sum / simulated_model_.total_mass_kg());
  e.recovery_done = machine_.state == RecoveryState::recovering && blending_ &&
                    in.now_s - blend_start_s_ >= blend_s_ - 1e-9;
  e.has_forced = has_forced_;
  e.forced = forced_;
  has_forced_ = false;
}

void Recovery::start_blend(const State& from, const TickInput& in, double duration_s) {
  from_.root_position_world_m = from.root_position_world_m;
  std::copy(from.rotation.begin(), from.rotation.end(), from_.rotation.begin());
  std::fill(from_.velocity.begin(), from_.velocity.end(), 0.0);
  // The clip re-anchored to where the character is and the way it faces,
  // at the clip's own heights (its floor).
  BodyPose clip_root{in.main->state->rotation[0], in.main->state->root_position_world_m};
  BodyPose character_root{in.measured->state.rotation[0], in.measured->state.root_position_world_m};
  anchor_ = anchor_onto(clip_root, character_root, true);
  blending_ = true;
  blend_start_s_ = in.now_s;
  blend_s_ = duration_s;
}

void Recovery::start_recovering(const TickInput& in, std::string& reason) {
  const RecoverySettings& s = in.settings->recovery;
  const Measurement& m = *in.measured;
  const BodyPose& thorax = m.poses[static_cast<size_t>(HumanBody::thorax)];
  // Down: the trunk tilted, or the body folded at the hips and knees with
  // its trunk upright (a limp body held by its joint limits can kneel or
  // sit: not on its feet, and not to be blended up in blend_s).
  const bool lying = trunk_tilt_rad(thorax) > s.lying_tilt_rad ||
                     pelvis_over_feet_m(m.poses) < 0.5 * pelvis_over_feet_m(in.main->poses);
  const bool face_down = lies_face_down(thorax);
  getup_ = nullptr;
  blending_ = false;
  char text[160];
  if (lying && has_getup_clips()) {
    getup_ = face_down ? &clips_.face_down : &clips_.face_up;
    const Trajectory& clip = getup_->motion->trajectory();
    getup_frame_ = best_matching_frame(clip, m.state);
    const State& start = clip.state(getup_frame_);
    getup_anchor_ = anchor_onto(BodyPose{start.rotation[0], start.root_position_world_m},
                                BodyPose{m.state.rotation[0], m.state.root_position_world_m}, false);
    std::snprintf(text, sizeof text, ", lying face %s: %s from frame %d of %d", face_down ? "down" : "up",
                  getup_->name.c_str(), getup_frame_, clip.frame_count());
  } else {
    // Not lying (a stagger), or no get-up clip: the pose at rest blends
    // into the clip, the root lifting it.
    start_blend(m.state, in, lying ? s.lift_s : s.blend_s);
    std::snprintf(text, sizeof text, "%s: lifted back by the root over %.2f s",
                  lying ? (has_getup_clips() ? "" : ", lying, no get-up clip") : ", on its feet", blend_s_);
  }
  reason += text;
}

void Recovery::enter(const Transition& t, const TickInput& in, TrackerStatus& status) {
  const RecoverySettings& s = in.settings->recovery;
  std::string reason = to_string(t.cause);
  StateChange change;
  change.from = t.from;
  change.to = t.to;
  change.tick = status.ticks;
  if (t.cause == TransitionCause::hit || (t.to == RecoveryState::unpinned && hit_body_ >= 0)) {
    change.body = hit_body_;
    change.impulse_ns = impulse_ns_[static_cast<size_t>(std::max(0, hit_body_))];
  }
  switch (t.to) {
    case RecoveryState::tracking:
      // Recovered, or forced back: full strength; the clip stays anchored where it was blended to.
      if (t.cause == TransitionCause::recovered) {
        if (getup_) ++status.getups;
        else ++status.lifts;
      } else {
        BodyPose clip_root{in.main->state->rotation[0], in.main->state->root_position_world_m};
        anchor_ = anchor_onto(clip_root, BodyPose{in.measured->state.rotation[0], in.measured->state.root_position_world_m}, true);
      }
      getup_ = nullptr;
      blending_ = false;
      std::fill(strength_.begin(), strength_.end(), 1.0);
      break;
    case RecoveryState::unpinned: {
      if (t.from == RecoveryState::tracking || t.from == RecoveryState::recovering) ++status.knockdowns;
      std::fill(strength_.begin(), strength_.end(), s.unpinned_strength);
      if (change.body >= 0) {
        // The hit body and its neighbours most.
        for (int b = 0; b < simulated_model_.body_count(); ++b)
          if (b == change.body || simulated_model_.parent(b) == change.body || simulated_model_.parent(change.body) == b)
            strength_[static_cast<size_t>(b)] = std::min(s.unpinned_strength, s.hit_strength);
        char text[96];
        std::snprintf(text, sizeof text, ": %.1f N s on %s", change.impulse_ns,
                      std::string(human_body_name(change.body)).c_str());
        reason += text;
      }
      break;
    }
    case RecoveryState::recovering:
      start_recovering(in, reason);
      break;
    case RecoveryState::dead:
      std::fill(strength_.begin(), strength_.end(), 0.0);
      getup_ = nullptr;
      blending_ = false;
      break;
  }
  strength_from_ = strength_;
  change.reason = std::move(reason);
  status.state = t.to;
  status.state_since_tick = status.ticks;
  ++status.state_changes;
  status.last_change = change;
  if (callback_) callback_(status.last_change);
}

TrajectorySample Recovery::target(const TickInput& in, TrackerStatus& status) {
  const TrajectorySample sample = select(in, status);
  const TrackerSettings& settings = *in.settings;
  const auto& user = settings.muscles.per_body;
  const TorqueLimits limits{settings.torque_limit, settings.torque_limit_per_body};
  for (size_t b = 0; b < effective_.size(); ++b) {
    effective_[b] = strength_[b] * (b < user.size() ? user[b] : 1.0);
    // A strength of 0 is a limit of (almost) 0, not TorqueLimits' 0 = none.
    const double base = limits.of(static_cast<int>(b));
    limit_per_body_[b] = base > 0.0 ? std::max(effective_[b], 1e-9) * base : 0.0;
  }
  scaled_gains(settings.gains, effective_, gains_);
  return sample;
}

TrajectorySample Recovery::select(const TickInput& in, TrackerStatus& status) {
  RecoveryEvents e;
  observe(in, e);
  hit_body_ = e.hit_body;
  const RecoverySettings& s = in.settings->recovery;
  const Transition t = step_recovery(machine_, e, s, simulated_model_.total_mass_kg());
  if (t.changed()) enter(t, in, status);

  const double since = in.now_s - machine_.since_s;
  switch (machine_.state) {
    case RecoveryState::tracking:
      root_scale_ = 1.0;
      return anchor_.identity() ? *in.main : anchored_sample(*in.main, anchor_, false, anchored_);
    case RecoveryState::unpinned:
    case RecoveryState::dead:
      root_scale_ = 0.0;
      return anchored_sample(*in.main, anchor_, true, anchored_);
    case RecoveryState::recovering:
      break;
  }
  // Recovering: the muscles and the root ramp back from where they were.
  const double r = s.ramp_s > 0.0 ? std::min(1.0, since / s.ramp_s) : 1.0;
  for (size_t b = 0; b < strength_.size(); ++b) strength_[b] = strength_from_[b] + r * (1.0 - strength_from_[b]);
  root_scale_ = r;
  if (getup_ && !blending_) {
    const Trajectory& clip = getup_->motion->trajectory();
    const int last = clip.frame_count() - 1;
    if (getup_frame_ < last) {
      const TrajectorySample sample = anchored_sample(clip.sample(getup_frame_), getup_anchor_, false, anchored_);
      ++getup_frame_;
      return sample;
    }
    // The clip's end: its last pose (where the character should now stand)
    // blends into the interrupted clip, anchored again.
    anchored_sample(clip.sample(last), getup_anchor_, true, anchored_);
    start_blend(anchored_.state, in, s.blend_s);
  }
  const BlendWeight w = smoothstep(in.now_s - blend_start_s_, blend_s_);
  const TrajectorySample to = anchored_sample(*in.main, anchor_, true, anchored_);
  return blended_sample(trajectory_model_, from_, to, w.w, w.rate, w.accel, blended_);
}

void Recovery::shape_torques(const TrackerSettings& settings, const Measurement& measured, double weight_n,
                             std::span<double> tau, TrackerStatus& status) {
  status.requested_root_force_n = glm::length(block3(tau, 3));
  status.requested_root_moment_nm = glm::length(block3(tau, 0));
  const RecoveryState state = machine_.state;
  RootMode mode = settings.root.mode;
  if (state == RecoveryState::unpinned || state == RecoveryState::dead) mode = RootMode::free;
  if (state == RecoveryState::recovering && settings.recovery.assist_root) mode = RootMode::full;
  const RootBudget budget = root_budget(settings.root, weight_n);
  const bool dead = state == RecoveryState::dead;
  if (!dead && !root_needs_holding(mode, budget, root_scale_, tau)) return;
  mass_matrix(controller_model_, measured.state, mass_, H_);
  if (dead) limp_torques(H_, measured.state.velocity, settings.recovery.dead_damping_per_s, tau);
  if (hold_root(H_, mode, budget, root_scale_, root_hold_, tau) && mode == RootMode::limited) ++status.root_limited_ticks;
}

}  // namespace pdtrack
