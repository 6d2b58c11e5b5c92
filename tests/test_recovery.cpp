// Root and muscle strength, the recovery state machine, getting up
// (pdtrack/recovery.hpp, docs/recovery.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "control/strength.hpp"
#include "dynamics/energy.hpp"
#include "dynamics/kinematics.hpp"
#include "dynamics/mass_matrix.hpp"
#include "dynamics/rnea.hpp"
#include "pdtrack/bullet_character.hpp"
#include "math/rotation.hpp"
#include "pdtrack/human.hpp"
#include "pdtrack/tracker.hpp"
#include "synthetic_motion.hpp"
#include "test_support.hpp"
#include "tracker/getup.hpp"
#include "tracker/recovery_state.hpp"

namespace pdtrack {
namespace {

// ---- The state machine alone ----

constexpr double mass_kg = 75.0;

RecoveryEvents at(double t) {
  RecoveryEvents e;
  e.now_s = t;
  return e;
}

TEST(RecoveryMachine, AHitAboveTheCapturePointSpeedUnpinsAndOneBelowDoesNot) {
  RecoverySettings s;  // 0.4 m/s: 30 N s on 75 kg
  RecoveryMachine m;
  RecoveryEvents e = at(0.01);
  e.hit_impulse_ns = 29.0;
  e.hit_body = thorax;
  EXPECT_FALSE(step_recovery(m, e, s, mass_kg).changed());
  e.hit_impulse_ns = 31.0;
  const Transition t = step_recovery(m, e, s, mass_kg);
  EXPECT_EQ(t.cause, TransitionCause::hit);
  EXPECT_EQ(m.state, RecoveryState::unpinned);
  EXPECT_EQ(m.since_s, 0.01);
}

TEST(RecoveryMachine, AFullRootIsNeverKnockedButTheGameCanForceAnyState) {
  RecoverySettings s;
  RecoveryMachine m;
  RecoveryEvents e = at(1.0);
  e.knockable = false;  // RootMode::full
  e.hit_impulse_ns = 1e4;
  e.root_drift_m = 10.0;
  e.root_drift_rad = 3.0;
  EXPECT_FALSE(step_recovery(m, e, s, mass_kg).changed());
  e.has_forced = true;
  e.forced = RecoveryState::dead;
  EXPECT_EQ(step_recovery(m, e, s, mass_kg).cause, TransitionCause::forced);
  EXPECT_EQ(m.state, RecoveryState::dead);
}

TEST(RecoveryMachine, DriftBeyondEitherThresholdUnpins) {
  RecoverySettings s;
  for (int which = 0; which < 2; ++which) {
    RecoveryMachine m;
    RecoveryEvents e = at(0.5);
    e.root_drift_m = which == 0 ? s.drift_m * 1.01 : 0.0;
    e.root_drift_rad = which == 1 ? s.drift_rad * 1.01 : 0.0;
    EXPECT_EQ(step_recovery(m, e, s, mass_kg).cause, TransitionCause::drift) << which;
    RecoveryMachine n;
    e.root_drift_m = 0.99 * s.drift_m;
    e.root_drift_rad = 0.99 * s.drift_rad;
    EXPECT_FALSE(step_recovery(n, e, s, mass_kg).changed());
  }
}

TEST(RecoveryMachine, UnpinnedRecoversAfterRestHeldOrTheTimeout) {
  RecoverySettings s;
  RecoveryMachine m{RecoveryState::unpinned, 0.0, -1.0};
  // Moving, then still from 1.0 s: recovering once still for rest_hold_s.
  double t = 0.0;
  for (; t < 1.0; t += 0.01) {
    RecoveryEvents e = at(t);
    e.rms_speed_m_s = 1.0;
    ASSERT_FALSE(step_recovery(m, e, s, mass_kg).changed()) << t;
  }
  Transition last;
  double entered = -1;
  for (int k = 0; k < 100 && entered < 0; ++k) {
    RecoveryEvents e = at(1.0 + 0.01 * k);
    e.rms_speed_m_s = 0.5 * s.rest_speed_m_s;
    last = step_recovery(m, e, s, mass_kg);
    if (last.changed()) entered = e.now_s;
  }
  EXPECT_EQ(last.cause, TransitionCause::at_rest);
  EXPECT_NEAR(entered, 1.0 + s.rest_hold_s, 1e-9);
  // A twitching character: the timeout.
  RecoveryMachine n{RecoveryState::unpinned, 0.0, -1.0};
  entered = -1;
  for (int k = 0; k < 1000 && entered < 0; ++k) {
    RecoveryEvents e = at(0.01 * k);
    e.rms_speed_m_s = (k % 2) ? 0.0 : 1.0;
    if (step_recovery(n, e, s, mass_kg).cause == TransitionCause::unpinned_timeout) entered = e.now_s;
  }
  EXPECT_NEAR(entered, s.unpinned_max_s, 1e-9);
}

TEST(RecoveryMachine, DeadStaysDeadWhateverHappensUntilRevived) {
  RecoverySettings s;
  RecoveryMachine m{RecoveryState::dead, 0.0, -1.0};
  for (int k = 0; k < 1000; ++k) {
    RecoveryEvents e = at(0.01 * k);
    e.rms_speed_m_s = 0.0;  // at rest
    e.hit_impulse_ns = 1e3;
    e.recovery_done = true;
    ASSERT_FALSE(step_recovery(m, e, s, mass_kg).changed());
  }
  RecoveryEvents e = at(10.0);
  e.has_forced = true;
  e.forced = RecoveryState::recovering;
  EXPECT_EQ(step_recovery(m, e, s, mass_kg).cause, TransitionCause::forced);
  EXPECT_EQ(m.state, RecoveryState::recovering);
  RecoveryEvents done = at(11.0);
  done.recovery_done = true;
  EXPECT_EQ(step_recovery(m, done, s, mass_kg).cause, TransitionCause::recovered);
  EXPECT_EQ(m.state, RecoveryState::tracking);
}

// ---- Strength ----

TEST(RootStrength, BudgetsAreNewtonsOrFractionsOfTheWeight) {
  EXPECT_EQ(root_budget(RootStrength{RootMode::limited, 0.1, 0.2, true}, 750.0).force_n, 75.0);
  EXPECT_EQ(root_budget(RootStrength{RootMode::limited, 0.1, 0.2, true}, 750.0).moment_nm, 150.0);
  EXPECT_EQ(root_budget(RootStrength{RootMode::limited, 40.0, 30.0, false}, 750.0).force_n, 40.0);
  EXPECT_EQ(root_budget(RootStrength{RootMode::limited, 40.0, 30.0, false}, 750.0).moment_nm, 30.0);
}

// The held root is a saturated actuator the joints know about: Bullet's
// forward dynamics under the new torques gives every joint its commanded
// acceleration, and the root's wrench is at its target.
TEST(RootStrength, TheHeldRootLeavesEveryJointItsCommandedAcceleration) {
  const Model model = test::default_human();
  std::mt19937_64 rng(5);
  const State state = test::random_state(model, rng, 0.8, 2.0);
  const std::vector<double> qdd = test::random_vector(model.dof(), rng, 5.0);
  RneaWorkspace rw(model);
  std::vector<double> tau0(static_cast<size_t>(model.dof()));
  rnea(model, state, qdd, rw, tau0);
  const double weight = model.total_mass_kg() * 9.81;
  BulletCharacter character(model);
  character.set_state(state);
  RootHoldWorkspace w;
  MassMatrixWorkspace mw(model);
  std::vector<double> H(static_cast<size_t>(model.dof() * model.dof()));
  mass_matrix(model, state, mw, H);
  struct Case {
    RootMode mode;
    double scale;
  };
  for (const Case c : {Case{RootMode::limited, 1.0}, Case{RootMode::limited, 0.5}, Case{RootMode::free, 1.0},
                       Case{RootMode::full, 0.3}}) {
    std::vector<double> tau = tau0;
    const RootBudget budget{0.05 * weight, 0.05 * weight};
    ASSERT_GT(glm::length(block3(tau0, 3)), c.scale * budget.force_n);  // the case is one that saturates
    EXPECT_TRUE(hold_root(H, c.mode, budget, c.scale, w, tau));
    const double force = glm::length(block3(tau, 3)), moment = glm::length(block3(tau, 0));
    if (c.mode == RootMode::limited) {
      EXPECT_NEAR(force, c.scale * budget.force_n, 1e-9);
      EXPECT_LE(moment, c.scale * budget.moment_nm + 1e-9);
      EXPECT_NEAR(glm::dot(glm::normalize(block3(tau, 3)), glm::normalize(block3(tau0, 3))), 1.0, 1e-9);
    } else if (c.mode == RootMode::free) {
      EXPECT_EQ(force, 0.0);
      EXPECT_EQ(moment, 0.0);
    } else {
      EXPECT_NEAR(force, c.scale * glm::length(block3(tau0, 3)), 1e-9);
    }
    std::vector<double> qdd_bullet(static_cast<size_t>(model.dof()));
    character.forward_dynamics(tau, qdd_bullet);
    double worst_joint = 0.0, root_change = 0.0;
    for (size_t k = 6; k < qdd.size(); ++k) worst_joint = std::max(worst_joint, std::abs(qdd_bullet[k] - qdd[k]));
    for (size_t k = 0; k < 6; ++k) root_change = std::max(root_change, std::abs(qdd_bullet[k] - qdd[k]));
    EXPECT_LT(worst_joint, 1e-6) << static_cast<int>(c.mode);
    EXPECT_GT(root_change, 0.1) << static_cast<int>(c.mode);  // the root no longer does what it was asked
  }
  std::vector<double> tau = tau0;
  EXPECT_FALSE(hold_root(H, RootMode::full, RootBudget{}, 1.0, w, tau));
  EXPECT_EQ(tau, tau0);
  const RootBudget huge{1e9, 1e9};
  EXPECT_FALSE(hold_root(H, RootMode::limited, huge, 1.0, w, tau));
  EXPECT_EQ(tau, tau0);
}

TEST(MuscleStrength, ScalesEachBodysPdGainsAndLeavesTheRoot) {
  Gains g = Gains::critically_damped(100.0);
  g.kp_per_body.assign(18, -1.0);
  g.kp_per_body[3] = 50.0;  // an override is scaled too
  std::vector<double> s(18, 1.0);
  s[0] = 0.0;  // ignored: the root is RootStrength's
  s[2] = 0.25;
  s[3] = 0.5;
  Gains out;
  scaled_gains(g, s, out);
  EXPECT_EQ(out.kp_of(0), 100.0);
  EXPECT_EQ(out.kp_of(1), 100.0);
  EXPECT_EQ(out.kp_of(2), 25.0);
  EXPECT_EQ(out.kv_of(2), 0.25 * g.kv);
  EXPECT_EQ(out.kp_of(3), 25.0);
  s[2] = 0.0;
  scaled_gains(g, s, out);
  EXPECT_EQ(out.kp_of(2), 0.0);  // 0, not "the default"
  EXPECT_EQ(out.kv_of(2), 0.0);
}

// ---- The tracker: pushes, falls, get-ups ----

struct Timeline {
  std::vector<RecoveryState> states;  // per tick
  std::vector<StateChange> changes;
  TrackerStatus status;
  std::vector<BodyPose> final_poses;
  double final_tilt_rad = 0.0;
  double tracking_error_rad = 0.0;  // the worst joint angle to the desired pose at the end
  // When recovering begins: the desired root (as followed) against the simulated one.
  double anchor_distance_m = -1.0, anchor_heading_rad = -1.0, anchor_tilt_rad = -1.0;
  bool lay_face_down = false;
  // The chest's facing when recovering begins, from the poses alone: the
  // world's z of the direction the character faced at rest (+Y) carried by
  // the thorax (its frame is the world's at rest), and the sternum's height
  // above the thoracic spine's (the thorax's origin): < 0 when the chest faces the ground.
  double chest_facing_z = 0.0;
  int first_tick(RecoveryState s, int from = 0) const {
    for (size_t k = static_cast<size_t>(from); k < states.size(); ++k)
      if (states[k] == s) return static_cast<int>(k);
    return -1;
  }
};

bool verbose() { return std::getenv("PDTRACK_RECOVERY_VERBOSE") != nullptr; }

struct Scenario {
  RootStrength root;
  double impulse_ns = 0.0;
  Vec3 direction = Vec3(0.0, -1.0, 0.0);  // -Y: from the front, it falls on its back
  int body = thorax;
  double push_at_s = 0.5;
  double duration_s = 10.0;
  bool getup_clips = false;
  bool kill_at_push = false;
  double revive_at_s = -1.0;
  // The clip moved and turned in the world, so that a get-up clip that is
  // not re-anchored is far from where the character lies.
  Vec3 clip_offset_m = Vec3(0.0);
  double clip_yaw_rad = 0.0;
  double max_angular_speed_rad_s = TrackerSettings{}.max_angular_speed_rad_s;
};

RetargetedMotion getup_clip(const char* name) {
  return load_motion(test::shared_dir() / "mocap/deepmimic-extra" / name);
}

Timeline run(const Scenario& sc) {
  RetargetedMotion motion = test::still_motion(sc.duration_s + 1.0);
  const Quat yaw = quat_from_rotation_vector(Vec3(0.0, 0.0, sc.clip_yaw_rad));
  for (State& f : motion.frames) {
    f.root_position_world_m = yaw * f.root_position_world_m + sc.clip_offset_m;
    f.rotation[0] = yaw * f.rotation[0];
  }
  auto prepared = prepare_motion(motion, test::contact_options());
  PhysicsWorld world;
  world.set_ground(ground_on(prepared->floor()));
  TrackerSettings settings;
  settings.root = sc.root;
  settings.muscles.blend_weight = 0.0;  // read_display_poses: the desired poses followed
  settings.max_angular_speed_rad_s = sc.max_angular_speed_rad_s;
  Tracker tracker(world, prepared, settings);
  if (sc.getup_clips)
    tracker.set_getup_clips(getup_clip("humanoid3d_getup_facedown.txt"), getup_clip("humanoid3d_getup_faceup.txt"));
  Timeline out;
  tracker.set_state_callback([&](const StateChange& c) {
    out.changes.push_back(c);
    if (verbose()) std::printf("  tick %lld: %s -> %s (%s)\n", c.tick, to_string(c.from), to_string(c.to), c.reason.c_str());
  });
  std::vector<BodyPose> poses(18);
  const int ticks = static_cast<int>(std::lround(sc.duration_s * 100.0));
  for (int k = 0; k < ticks; ++k) {
    if (k == static_cast<int>(std::lround(sc.push_at_s * 100.0))) {
      if (sc.kill_at_push) tracker.kill();
      if (sc.impulse_ns > 0.0) {
        tracker.read_poses(poses);
        const Vec3 point = world_point(poses[static_cast<size_t>(sc.body)], Vec3(0.0, 0.0, 0.1));
        tracker.push(sc.body, sc.impulse_ns * sc.direction, point);
      }
    }
    if (sc.revive_at_s >= 0.0 && k == static_cast<int>(std::lround(sc.revive_at_s * 100.0))) tracker.revive();
    world.step();
    out.states.push_back(tracker.state());
    if (tracker.state() == RecoveryState::recovering && out.anchor_distance_m < 0.0) {
      std::vector<BodyPose> desired(18);
      tracker.read_display_poses(desired);
      tracker.read_poses(poses);
      out.anchor_distance_m = glm::length(desired[0].origin_world_m - poses[0].origin_world_m);
      const Quat difference = desired[0].world_from_body * glm::conjugate(poses[0].world_from_body);
      out.anchor_heading_rad = angle_between_rad(yaw_part(difference), identity_quat());
      out.anchor_tilt_rad = std::acos(std::clamp(
          glm::dot(rotated_unit_z(desired[0].world_from_body), rotated_unit_z(poses[0].world_from_body)), -1.0, 1.0));
      out.lay_face_down = lies_face_down(poses[thorax]);
      const Quat thorax_from_rest = poses[thorax].world_from_body;  // the rest frame is the world's (docs/conventions.md)
      out.chest_facing_z = (thorax_from_rest * Vec3(0.0, 1.0, 0.0)).z;
    }
    if (verbose() && k % 50 == 0) {
      tracker.read_poses(poses);
      std::printf("  t %.2f %s pelvis z %.3f tilt %.2f root req %.0f N\n", k / 100.0, to_string(tracker.state()),
                  poses[0].origin_world_m.z, trunk_tilt_rad(poses[thorax]), tracker.status().requested_root_force_n);
    }
  }
  out.status = tracker.status();
  out.final_poses.resize(18);
  tracker.read_poses(out.final_poses);
  out.final_tilt_rad = trunk_tilt_rad(out.final_poses[thorax]);
  State s;
  tracker.character().read_state(s);
  const State& d = tracker.trajectory().state(tracker.frame());
  for (size_t i = 1; i < s.rotation.size(); ++i)
    out.tracking_error_rad = std::max(out.tracking_error_rad, angle_between_rad(s.rotation[i], d.rotation[i]));
  return out;
}

// The paper's controller asks the root for the whole weight (the ground is
// a disturbance to it): a force budget below m g cannot stand even unpushed
// (measured: 0.1 m g drifts out of tracking at 0.85 s). 1.2 m g carries it
// with a margin for the vertical accelerations; the moment budget, 0.1 m g
// x 1 m = 77 N m, is what a push must beat to topple it.
RootStrength limited() {
  return RootStrength{RootMode::limited, 1.2, 0.1, true};
}

TEST(Recovery, UnderAFullRootNoPushEverLeavesTracking) {
  for (double j : {20.0, 100.0, 300.0}) {
    Scenario sc;
    sc.impulse_ns = j;
    sc.duration_s = 3.0;
    const Timeline t = run(sc);
    EXPECT_EQ(t.status.state_changes, 0) << j;
    EXPECT_EQ(t.first_tick(RecoveryState::unpinned), -1) << j;
    EXPECT_EQ(t.status.divergence_events, 0) << j;
  }
}

// A hard hit on a light body: 137 N s on a 0.5 kg hand spins it at
// hundreds of rad/s, and Bullet's explicit step of the velocity terms grows
// without bound within a few ticks (the push study's divergence events under
// a full root). Held to TrackerSettings::max_angular_speed_rad_s it stays
// finite; without the hold the guard has to reset the character.
TEST(Recovery, AHardHitOnAHandStaysFiniteUnderTheAngularSpeedLimit) {
  for (const Vec3 direction : {Vec3(-1.0, 0.0, 0.0), Vec3(0.0, -1.0, 0.0), Vec3(1.0, 0.0, 0.0)}) {
    Scenario sc;
    sc.impulse_ns = 137.0;
    sc.body = left_hand;
    sc.direction = direction;
    sc.duration_s = 2.0;
    const Timeline held = run(sc);
    EXPECT_EQ(held.status.divergence_events, 0) << held.status.last_event;
    EXPECT_GT(held.status.angular_speed_clamped_ticks, 0);
    EXPECT_EQ(held.first_tick(RecoveryState::unpinned), -1);  // a full root: it stays tracking
    sc.max_angular_speed_rad_s = 0.0;
    const Timeline free_spin = run(sc);
    if (verbose())
      std::printf("hand hit: clamped %lld ticks, 0 events; without: %d events (%s)\n", held.status.angular_speed_clamped_ticks,
                  free_spin.status.divergence_events, free_spin.status.last_event.c_str());
    EXPECT_EQ(free_spin.status.angular_speed_clamped_ticks, 0);
    EXPECT_GT(free_spin.status.divergence_events, 0);  // measured 2, 4 and 4
  }
}

TEST(Recovery, UnderALimitedRootA20NsPushAtTheThoraxStaysTracking) {
  Scenario sc;
  sc.root = limited();
  sc.impulse_ns = 20.0;
  sc.duration_s = 4.0;
  const Timeline t = run(sc);
  EXPECT_EQ(t.status.state_changes, 0);
  EXPECT_EQ(t.status.divergence_events, 0);
  EXPECT_LT(t.final_tilt_rad, 0.2);
}

TEST(Recovery, UnderALimitedRootA300NsPushFallsAndIsLiftedBackWithoutGetUpClips) {
  Scenario sc;
  sc.root = limited();
  sc.impulse_ns = 300.0;
  sc.duration_s = 10.0;
  const Timeline t = run(sc);
  const int unpinned = t.first_tick(RecoveryState::unpinned);
  const int recovering = t.first_tick(RecoveryState::recovering, std::max(unpinned, 0));
  const int tracking = t.first_tick(RecoveryState::tracking, std::max(recovering, 0));
  EXPECT_EQ(unpinned, 50);  // the push's own tick
  EXPECT_GT(recovering, unpinned);
  EXPECT_GT(tracking, recovering);
  EXPECT_EQ(t.status.lifts, 1);
  EXPECT_EQ(t.status.divergence_events, 0);
}

}  // namespace
}  // namespace pdtrack

namespace pdtrack {
namespace {

bool have_getup_clips() {
  return !test::shared_dir().empty() &&
         std::filesystem::exists(test::shared_dir() / "mocap/deepmimic-extra/humanoid3d_getup_facedown.txt") &&
         std::filesystem::exists(test::shared_dir() / "mocap/deepmimic-extra/humanoid3d_getup_faceup.txt");
}
#define REQUIRE_GETUP_CLIPS()                                                                                   \
  do {                                                                                                          \
    if (!have_getup_clips())                                                                                    \
      GTEST_SKIP() << "../shared/mocap/deepmimic-extra/humanoid3d_getup_face{down,up}.txt are absent "          \
                      "(tools/fetch_deepmimic.sh fetches them)";                                                \
  } while (0)

// The push study's worst throw (docs/results.md, "Push recovery"): the walk
// (CMU 02_01, its first 6 s from 0.1 s) under World Space and a limited
// root, 187 N s for 0.1 s at the right forearm's centre of mass at 1.09 s.
// Unpinned, the root free, the body tumbles faster than the 100 Hz step
// integrates, and at the tracking limit (157 rad/s) it gained 86 kJ from the
// push's ~2 kJ and ended 33 m away (the same run at 200 and 400 Hz peaks at
// 2.3 and 2.4 kJ). Held to RecoverySettings::max_angular_speed_rad_s off
// tracking it stays near the push's own energy and gets back up.
struct ThrowRun {
  double peak_kinetic_j = 0.0, worst_distance_m = 0.0;
  long long clamped_ticks = 0;
  RecoveryState final_state = RecoveryState::tracking;
  int divergence_events = 0;
};

ThrowRun the_worst_throw(double off_tracking_limit_rad_s) {
  MotionOptions mo;
  mo.start_s = 0.1;  // the runner's BVH default
  RetargetedMotion motion = load_motion(test::shared_dir() / "mocap/cmu/02_01.bvh", mo);
  if (motion.frames.size() > 601) motion.frames.resize(601);  // the study's first 6 s
  auto prepared = prepare_motion(motion, test::contact_options());
  PhysicsWorld world;
  world.set_ground(ground_on(prepared->floor()));
  TrackerSettings settings;
  settings.error.method = ErrorMethod::world;
  settings.root = limited();
  settings.muscles.blend_weight = 0.0;  // read_display_poses: the desired poses followed
  settings.recovery.max_angular_speed_rad_s = off_tracking_limit_rad_s;
  Tracker tracker(world, prepared, settings);
  tracker.set_getup_clips(getup_clip("humanoid3d_getup_facedown.txt"), getup_clip("humanoid3d_getup_faceup.txt"));
  const Model& model = tracker.simulated_model();
  std::vector<BodyPose> poses(18), desired(18);
  std::vector<BodyVelocity> velocities(18);
  State state;
  ThrowRun out;
  for (int k = 0; k < 900; ++k) {
    if (k == 109) {
      tracker.read_poses(poses);
      const Vec3 point = world_point(poses[right_forearm], model.body(right_forearm).com_m);
      tracker.push(right_forearm, 187.0 * Vec3(-0.7106, 0.7036, 0.0), point, 0.1);
    }
    world.step();
    tracker.character().read_state(state);
    tracker.read_poses(poses);
    tracker.read_display_poses(desired);
    body_velocities(model, state, poses, velocities);
    out.peak_kinetic_j = std::max(out.peak_kinetic_j, kinetic_energy_j(model, poses, velocities));
    for (size_t b = 0; b < 18; ++b)
      out.worst_distance_m = std::max(out.worst_distance_m, glm::length(desired[b].origin_world_m - poses[b].origin_world_m));
  }
  out.clamped_ticks = tracker.status().angular_speed_clamped_ticks;
  out.final_state = tracker.state();
  out.divergence_events = tracker.status().divergence_events;
  return out;
}

TEST(Recovery, AKnockedDownBodyIsHeldToTheRagdollSpinAndNeverThrown) {
  PDTRACK_REQUIRE_SHARED();
  REQUIRE_GETUP_CLIPS();
  const ThrowRun held = the_worst_throw(RecoverySettings{}.max_angular_speed_rad_s);
  const ThrowRun tracking_limit_only = the_worst_throw(0.0);
  if (verbose())
    std::printf("held: %.0f J, %.2f m, %lld clamped ticks, final %s; tracking limit only: %.0f J, %.1f m\n",
                held.peak_kinetic_j, held.worst_distance_m, held.clamped_ticks, to_string(held.final_state),
                tracking_limit_only.peak_kinetic_j, tracking_limit_only.worst_distance_m);
  EXPECT_LT(held.peak_kinetic_j, 3500.0);  // measured 1870 J; at 200-400 Hz 2.3-2.4 kJ
  EXPECT_LT(held.worst_distance_m, 5.0);   // measured 2.67 m (fallen while the clip walks on)
  EXPECT_GT(held.clamped_ticks, 0);
  EXPECT_EQ(held.final_state, RecoveryState::tracking);  // got up and back into the walk
  EXPECT_EQ(held.divergence_events, 0);
  EXPECT_GT(tracking_limit_only.peak_kinetic_j, 20000.0);  // measured 86 kJ
  EXPECT_GT(tracking_limit_only.worst_distance_m, 10.0);   // measured 21 m
}

// The lower limit is the knocked-down body's only: while tracking, the
// tracked clip keeps TrackerSettings::max_angular_speed_rad_s (the paper's
// tables are unchanged by the ragdoll's), off tracking the lower one holds.
TEST(Recovery, TheRagdollSpinLimitHoldsOffTrackingOnly) {
  for (const RecoveryState state : {RecoveryState::tracking, RecoveryState::unpinned, RecoveryState::dead}) {
    auto prepared = prepare_motion(test::still_motion(2.0), test::contact_options());
    PhysicsWorld world;
    world.set_ground(ground_on(prepared->floor()));
    Tracker tracker(world, prepared, TrackerSettings{});
    if (state != RecoveryState::tracking) tracker.force_state(state);
    world.step();  // the forced state is entered on this tick
    ASSERT_EQ(tracker.state(), state);
    const long long before = tracker.status().angular_speed_clamped_ticks;
    State s;
    tracker.character().read_state(s);
    // The left hand spun at 100 rad/s about its wrist: between the two limits.
    const size_t wrist = static_cast<size_t>(Model::dof_offset(left_hand));
    s.velocity[wrist + 2] = 100.0;
    tracker.character().set_state(s);
    world.step();
    EXPECT_EQ(tracker.status().angular_speed_clamped_ticks - before, state == RecoveryState::tracking ? 0 : 1)
        << to_string(state);
  }
}

void expect_knocked_down_and_back(const Timeline& t, double within_s) {
  const int unpinned = t.first_tick(RecoveryState::unpinned);
  const int recovering = t.first_tick(RecoveryState::recovering, std::max(unpinned, 0));
  const int tracking = t.first_tick(RecoveryState::tracking, std::max(recovering, 0));
  EXPECT_EQ(unpinned, 50);
  ASSERT_GT(recovering, unpinned);
  ASSERT_GT(tracking, recovering);
  EXPECT_LT((tracking - unpinned) / 100.0, within_s);
  EXPECT_EQ(t.status.divergence_events, 0);
}

// A 300 N s push at the thorax under the limited root: down, through a
// get-up clip (whichever way it fell), and back to tracking.
TEST(Recovery, UnderALimitedRootA300NsPushFallsAndGetsUpThroughAClip) {
  REQUIRE_GETUP_CLIPS();
  Scenario sc;
  sc.root = limited();
  sc.impulse_ns = 300.0;
  sc.getup_clips = true;
  sc.duration_s = 12.0;
  // The clip moved and turned in the world: a get-up clip left where
  // DeepMimic has it would start metres away, facing elsewhere.
  sc.clip_offset_m = Vec3(3.0, -2.0, 0.0);
  sc.clip_yaw_rad = 2.0;
  sc.direction = quat_from_rotation_vector(Vec3(0.0, 0.0, sc.clip_yaw_rad)) * sc.direction;
  const Timeline t = run(sc);
  ASSERT_GE(t.changes.size(), 3u);
  EXPECT_NE(t.changes[1].reason.find(t.lay_face_down ? "face down: humanoid3d_getup_facedown" : "face up: humanoid3d_getup_faceup"),
            std::string::npos) << t.changes[1].reason;
  // Started where the character lies and the way it faces (measured after
  // the tick that began it: the character moved for that tick).
  EXPECT_LT(t.anchor_distance_m, 0.02);
  EXPECT_LT(t.anchor_heading_rad, 0.1);
  expect_knocked_down_and_back(t, 10.0);
  EXPECT_EQ(t.status.getups, 1);
  EXPECT_LT(t.final_tilt_rad, 0.2);
}

TEST(Recovery, DeadNeverRecoversUntilRevived) {
  for (const bool clips : {false, true}) {
    if (clips && !have_getup_clips()) continue;
    Scenario sc;  // under the full root: death does not need a weak one
    sc.kill_at_push = true;
    sc.getup_clips = clips;
    sc.revive_at_s = 6.0;
    sc.duration_s = 14.0;
    const Timeline t = run(sc);
    const int dead = t.first_tick(RecoveryState::dead);
    EXPECT_EQ(dead, 50);
    for (int k = dead; k < 600; ++k) ASSERT_EQ(t.states[static_cast<size_t>(k)], RecoveryState::dead) << k;
    ASSERT_GE(t.changes.size(), 3u);
    EXPECT_EQ(t.changes[1].from, RecoveryState::dead);
    EXPECT_EQ(t.changes[1].to, RecoveryState::recovering);
    EXPECT_EQ(t.changes[1].tick, 601);  // the tick after revive() was called
    EXPECT_EQ(t.changes[2].to, RecoveryState::tracking);
    EXPECT_EQ(t.states.back(), RecoveryState::tracking);
    EXPECT_EQ(clips ? t.status.getups : t.status.lifts, 1);
    EXPECT_LT(t.final_tilt_rad, 0.2);
    EXPECT_EQ(t.status.divergence_events, 0);
  }
}

// Killed and pushed over at the thorax: from behind it falls on its face,
// from the front on its back; revived, it gets up through the clip that
// matches (face down: humanoid3d_getup_facedown). The way it lies is
// checked from the poses (the chest towards the ground or the sky), not
// from the library's lies_face_down.
TEST(Recovery, AFaceDownCharacterGetsUpThroughTheFaceDownClipAndFaceUpThroughTheFaceUpOne) {
  REQUIRE_GETUP_CLIPS();
  for (const bool from_behind : {true, false}) {
    Scenario sc;  // the full root: dead needs no weak one
    sc.kill_at_push = true;
    sc.impulse_ns = 150.0;
    sc.direction = Vec3(0.0, from_behind ? 1.0 : -1.0, 0.0);  // it faces +Y
    sc.getup_clips = true;
    sc.revive_at_s = 3.0;
    sc.duration_s = 3.2;
    const Timeline t = run(sc);
    ASSERT_GE(t.changes.size(), 2u);
    ASSERT_EQ(t.changes[1].to, RecoveryState::recovering);
    if (from_behind) EXPECT_LT(t.chest_facing_z, -0.8) << "not lying on its face";
    else EXPECT_GT(t.chest_facing_z, 0.8) << "not lying on its back";
    const char* expected = from_behind ? "face down: humanoid3d_getup_facedown" : "face up: humanoid3d_getup_faceup";
    EXPECT_NE(t.changes[1].reason.find(expected), std::string::npos) << t.changes[1].reason;
    EXPECT_EQ(t.status.divergence_events, 0);
  }
}

TEST(Recovery, RerunsAreBitIdentical) {
  Scenario sc;
  sc.root = limited();
  sc.impulse_ns = 300.0;
  sc.direction = Vec3(0.3, 1.0, 0.0);
  sc.getup_clips = have_getup_clips();
  sc.duration_s = 8.0;
  const Timeline a = run(sc), b = run(sc);
  ASSERT_EQ(a.states, b.states);
  ASSERT_EQ(a.changes.size(), b.changes.size());
  for (size_t k = 0; k < a.changes.size(); ++k) EXPECT_EQ(a.changes[k].reason, b.changes[k].reason);
  for (size_t i = 0; i < a.final_poses.size(); ++i) {
    EXPECT_EQ(std::memcmp(&a.final_poses[i], &b.final_poses[i], sizeof(BodyPose)), 0) << i;
  }
  EXPECT_GE(a.status.state_changes, 3);
}

TEST(Recovery, BadStrengthsAndThresholdsAreRefusedAndKeepTheOldSettings) {
  PhysicsWorld world;
  Tracker tracker(world, test::still_motion(0.5));
  auto refused = [&](auto change) {
    TrackerSettings s = tracker.settings();
    change(s);
    EXPECT_THROW(tracker.set_settings(s), std::invalid_argument);
  };
  refused([](TrackerSettings& s) { s.muscles.per_body.assign(18, 1.5); });
  refused([](TrackerSettings& s) { s.muscles.per_body.assign(3, 1.0); });
  refused([](TrackerSettings& s) { s.muscles.blend_weight = -0.1; });
  refused([](TrackerSettings& s) { s.root.max_force = -1.0; });
  refused([](TrackerSettings& s) { s.recovery.rest_hold_s = std::nan(""); });
  refused([](TrackerSettings& s) { s.recovery.hit_strength = 2.0; });
  EXPECT_EQ(tracker.settings().root.mode, RootMode::full);
  EXPECT_THROW(tracker.push(18, Vec3(1.0), Vec3(0.0)), std::invalid_argument);
  EXPECT_THROW(tracker.push(2, Vec3(std::nan("")), Vec3(0.0)), std::invalid_argument);
  RetargetedMotion slow = test::still_motion(0.5, 50.0);
  EXPECT_THROW(tracker.set_getup_clips(slow, slow), std::invalid_argument);
  EXPECT_FALSE(tracker.has_getup_clips());
}

// The display blend: 1 draws the simulation, 0 the desired pose, between: each body's pose in between.
TEST(Recovery, TheDisplayBlendWeightMixesTheSimulatedAndTheDesiredPoses) {
  PhysicsWorld world;
  Tracker tracker(world, test::synthetic_motion(1.0));
  for (int k = 0; k < 30; ++k) world.step();
  std::vector<BodyPose> simulated(18), shown(18), desired(18);
  tracker.read_poses(simulated);
  tracker.motion().desired_poses(tracker.last_tracked_frame(), desired);
  TrackerSettings s = tracker.settings();
  for (double w : {1.0, 0.0, 0.25}) {
    s.muscles.blend_weight = w;
    tracker.set_settings(s);
    tracker.read_display_poses(shown);
    for (size_t b = 0; b < 18; ++b) {
      const Vec3 expected = desired[b].origin_world_m + w * (simulated[b].origin_world_m - desired[b].origin_world_m);
      EXPECT_LT(glm::length(shown[b].origin_world_m - expected), 1e-12) << w << " " << b;
    }
  }
  EXPECT_GT(glm::length(simulated[left_hand].origin_world_m - desired[left_hand].origin_world_m), 1e-4);
}

}  // namespace
}  // namespace pdtrack
