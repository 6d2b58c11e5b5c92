#pragma once
// A tracker's recovery (pdtrack/recovery.hpp, docs/recovery.md): runs the
// state machine (tracker/recovery_state.hpp) on what each tick observes,
// picks what the controller follows in each state (the clip, re-anchored;
// the interrupted pose at rest; a get-up clip; a blend back into the clip),
// and shapes the controller's torques to the state's root and muscle
// strength. The tracker calls it at three points of its tick; everything
// it needs per tick is allocated here once.
#include <functional>
#include <span>
#include <vector>

#include "control/measurement.hpp"
#include "control/strength.hpp"
#include "pdtrack/contact.hpp"
#include "pdtrack/settings.hpp"
#include "tracker/getup.hpp"
#include "tracker/recovery_state.hpp"

class btCollisionWorld;

namespace pdtrack {

class BulletCharacter;
class CharacterColliders;
struct TrackerStatus;

class Recovery {
 public:
  // The models: the trajectory's (targets), the simulated one (rest, masses), the controller's (its torques).
  Recovery(const Model& trajectory_model, const Model& simulated_model, const Model& controller_model);

  void set_getup_clips(GetUpClips clips) { clips_ = std::move(clips); }
  bool has_getup_clips() const { return clips_.face_down.motion && clips_.face_up.motion; }
  void set_callback(std::function<void(const StateChange&)> callback) { callback_ = std::move(callback); }

  // The game's requests, taken at the next tick.
  void force(RecoveryState to);
  void push(int body, const Vec3& impulse_world_ns, const Vec3& point_world_m, double duration_s);
  // Back to tracking the clip as it is (a restart): no anchor, full strength.
  void reset(double now_s);

  RecoveryState state() const { return machine_.state; }
  // Whether the tracker's clip runs on (tracking); frozen at the interrupted frame otherwise.
  bool clip_runs() const { return machine_.state == RecoveryState::tracking; }
  const Anchor& anchor() const { return anchor_; }

  // 1. Adds the pending pushes to the character for this step.
  void apply_pushes(BulletCharacter& character, std::span<const BodyPose> poses, double step_s);
  // 2. The tick's observations (contacts from `world`'s manifolds when the
  // character has colliders), the state machine, and the sample to follow.
  struct TickInput {
    double now_s = 0.0;
    const TrajectorySample* main = nullptr;  // the clip's desired sample at the tracker's frame
    const Measurement* measured = nullptr;
    const TrackerSettings* settings = nullptr;
    const btCollisionWorld* world = nullptr;
    const CharacterColliders* colliders = nullptr;
  };
  TrajectorySample target(const TickInput& in, TrackerStatus& status);
  // The gains and torque limits of this tick's muscle strength (after target()).
  const Gains& gains() const { return gains_; }
  std::span<const double> torque_limit_per_body() const { return limit_per_body_; }
  // 3. The controller's torques shaped to the state's root strength (dead: limp).
  void shape_torques(const TrackerSettings& settings, const Measurement& measured, double weight_n,
                     std::span<double> tau, TrackerStatus& status);

 private:
  TrajectorySample select(const TickInput& in, TrackerStatus& status);
  void enter(const Transition& t, const TickInput& in, TrackerStatus& status);
  void start_recovering(const TickInput& in, std::string& reason);
  void start_blend(const State& from, const TickInput& in, double duration_s);
  void observe(const TickInput& in, RecoveryEvents& e);

  const Model& trajectory_model_;
  const Model& simulated_model_;
  const Model& controller_model_;
  RootHoldWorkspace root_hold_;
  MassMatrixWorkspace mass_;
  std::vector<double> H_;  // the controller model's mass matrix, made when a state needs it
  GetUpClips clips_;
  std::function<void(const StateChange&)> callback_;
  RecoveryMachine machine_;
  bool has_forced_ = false;
  RecoveryState forced_ = RecoveryState::tracking;
  struct Push {
    int body;
    Vec3 force_n, point_m;  // the point in the body's frame: it moves with the body
    int ticks_left;
    double impulse_ns;      // counted as a hit on its first tick
    bool counted;
  };
  std::vector<Push> pending_;
  std::vector<double> push_duration_s_;
  std::vector<double> impulse_ns_;  // per body, this tick
  std::vector<ContactPoint> contacts_;
  // Strengths: the state's per body (the ramp's start in recovering), now.
  std::vector<double> strength_from_, strength_;
  std::vector<double> effective_, limit_per_body_;  // times the settings' per-body strengths; the limits
  Gains gains_;
  double root_scale_ = 1.0;
  Anchor anchor_;  // of the clip, since the last recovery
  // Recovering: a get-up clip from `getup_frame_`, then a blend.
  const GetUpClip* getup_ = nullptr;
  Anchor getup_anchor_;
  int getup_frame_ = 0;
  bool blending_ = false;
  double blend_start_s_ = 0.0, blend_s_ = 0.0;
  State from_;
  TargetBuffer anchored_, blended_;
  int hit_body_ = -1;
};

}  // namespace pdtrack
