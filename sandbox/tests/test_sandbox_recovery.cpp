// The sandbox's root and muscle strength and the recovery states without a
// window (issue 15, docs/recovery.md): what the keys and the panel set
// reaches the tracker and survives a rebuild, a push under a limited root
// knocks the character down and one under the full root does not, and kill
// then revive returns it to tracking. The window tests (CMakeLists.txt:
// sandbox_recovery_*) drive the same through scripted keys and read the
// colours.
#include <gtest/gtest.h>

#include <string>

#include "clip_loader.hpp"
#include "pdtrack/human.hpp"
#include "simulation.hpp"

namespace {

using pdtrack::RecoveryState;
using pdtrack::RootMode;

const pdtrack::RetargetedMotion& default_motion() {
  static const pdtrack::RetargetedMotion m = [] {
    sandbox::RigCache rigs;
    return sandbox::load_clip({sandbox::default_motion_file(PDTRACK_SANDBOX_DATA_DIR), "", ""}, rigs).motion;
  }();
  return m;
}

// Ticks until the state is `state` (at most `max_ticks`); -1 if never.
int ticks_until(sandbox::Simulation& sim, RecoveryState state, int max_ticks) {
  for (int k = 1; k <= max_ticks; ++k) {
    sim.single_tick();
    if (sim.state() == state) return k;
  }
  return -1;
}

// A push as a click makes it: along +y (the sandbox camera's view ray is
// close to it) at the pelvis' origin, the panel's default 40 N s.
void push_pelvis(sandbox::Simulation& sim, double impulse_ns = 40.0) {
  std::vector<pdtrack::BodyPose> poses(size_t(sim.tracker().simulated_model().body_count()));
  sim.simulated_poses(1.0, poses);
  sim.push(pdtrack::pelvis, poses[pdtrack::pelvis].origin_world_m, pdtrack::Vec3(0, 1, 0), impulse_ns);
}

TEST(SandboxRecovery, StrengthSettingsReachTheTrackerAndSurviveARebuild) {
  sandbox::Simulation sim(default_motion(), {});
  EXPECT_EQ(sim.tracker().settings().root.mode, RootMode::full);  // the paper's, by default
  pdtrack::RootStrength root = sim.settings().tracker.root;
  root.mode = RootMode::limited;
  root.max_moment = 0.25;
  sim.set_root(root);
  EXPECT_EQ(sim.tracker().settings().root.mode, RootMode::limited);
  EXPECT_EQ(sim.tracker().settings().root.max_moment, 0.25);
  EXPECT_EQ(sim.tracker().settings().root.max_force, 1.2);  // docs/recovery.md's budget for the paper's controller

  sim.set_muscle_strength(-1, 0.5);
  sim.set_muscle_strength(pdtrack::left_forearm, 0.2);
  const std::vector<double>& per_body = sim.tracker().settings().muscles.per_body;
  ASSERT_EQ(per_body.size(), size_t(pdtrack::human_body_count));
  EXPECT_EQ(per_body[0], 1.0);  // the root's strength is RootStrength's
  for (int b = 1; b < pdtrack::human_body_count; ++b)
    EXPECT_EQ(per_body[size_t(b)], b == pdtrack::left_forearm ? 0.2 : 0.5) << b;
  EXPECT_NEAR(sim.mean_muscle_strength(), (16 * 0.5 + 0.2) / 17.0, 1e-12);
  sim.set_muscle_strength(-1, 7.0);  // clamped
  EXPECT_EQ(sim.muscle_strength(pdtrack::head), 1.0);
  sim.set_muscle_strength(-1, 0.5);

  sim.set_scale(1.1);  // a new tracker: the settings carry over
  EXPECT_EQ(sim.tracker().settings().root.mode, RootMode::limited);
  EXPECT_EQ(sim.tracker().settings().root.max_moment, 0.25);
  EXPECT_EQ(sim.tracker().settings().muscles.per_body[pdtrack::head], 0.5);
}

TEST(SandboxRecovery, APushKnocksALimitedRootDownAndNotTheFullOne) {
  for (const RootMode mode : {RootMode::full, RootMode::limited}) {
    SCOPED_TRACE(sandbox::root_mode_name(mode));
    sandbox::Simulation sim(default_motion(), {});
    pdtrack::RootStrength root = sim.settings().tracker.root;
    root.mode = mode;
    sim.set_root(root);
    for (int k = 0; k < 20; ++k) sim.single_tick();
    ASSERT_EQ(sim.state(), RecoveryState::tracking);
    push_pelvis(sim);
    const int unpinned = ticks_until(sim, RecoveryState::unpinned, 100);
    const auto changes = sim.take_state_changes();
    if (mode == RootMode::full) {
      EXPECT_EQ(unpinned, -1);  // the invisible hand cannot be knocked over
      EXPECT_TRUE(changes.empty());
    } else {
      EXPECT_EQ(unpinned, 1);  // the push is a hit at its first tick
      ASSERT_FALSE(changes.empty());
      EXPECT_EQ(changes.front().to, RecoveryState::unpinned);
      EXPECT_NE(changes.front().reason.find("hit"), std::string::npos) << changes.front().reason;
      EXPECT_NEAR(changes.front().impulse_ns, 40.0, 1e-9);
    }
  }
}

TEST(SandboxRecovery, KillThenReviveReturnsToTracking) {
  sandbox::Simulation sim(default_motion(), {});
  for (int k = 0; k < 10; ++k) sim.single_tick();
  sim.kill();
  EXPECT_EQ(ticks_until(sim, RecoveryState::dead, 1), 1);  // taken at the next tick
  // Dead for 3 s: it lies (with the joint limits it may fold down to its
  // knees first, trunk upright: down all the same, recovery.cpp).
  EXPECT_EQ(ticks_until(sim, RecoveryState::tracking, 300), -1);  // never recovers by itself
  EXPECT_EQ(sim.state(), RecoveryState::dead);
  sim.revive();
  EXPECT_EQ(ticks_until(sim, RecoveryState::recovering, 1), 1);
  // Lifted back (no get-up clips): the 1.5 s lift, then tracking.
  const int back = ticks_until(sim, RecoveryState::tracking, 400);
  EXPECT_GT(back, 100);
  EXPECT_LT(back, 400);
  std::vector<RecoveryState> seen;
  for (const pdtrack::StateChange& c : sim.take_state_changes()) seen.push_back(c.to);
  EXPECT_EQ(seen, (std::vector<RecoveryState>{RecoveryState::dead, RecoveryState::recovering, RecoveryState::tracking}));
}

}  // namespace
