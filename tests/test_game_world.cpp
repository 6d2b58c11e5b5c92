// A game that owns its Bullet world: it installs a PreTickHub, adds our
// tracker, and steps with its own frame time and Bullet's sub-stepping.
// Each internal step must see exactly gravity plus the controller's forces,
// however many internal steps one stepSimulation() call takes.
#include <gtest/gtest.h>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "pdtrack/tracker.hpp"
#include "synthetic_motion.hpp"
#include "math/rotation.hpp"

namespace pdtrack {
namespace {

// The final state after `seconds` of tracking, stepping the world the way
// the game does: `frame_s` per stepSimulation call, internal steps of 0.01 s.
State track_in_game_world(double frame_s, int max_substeps, double seconds) {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher(&configuration);
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
  world.setGravity(btVector3(0, 0, -9.81));
  PreTickHub hub;
  hub.install_on(world);
  State final_state;
  {
    Tracker tracker(world, hub, 0.01, test::synthetic_motion(3.0), TrackerOptions{});
    for (double t = 0; t < seconds - 1e-9; t += frame_s) world.stepSimulation(frame_s, max_substeps, 0.01);
    tracker.character().read_state(final_state);
    EXPECT_EQ(tracker.status().divergence_events, 0);
  }
  return final_state;
}

TEST(GameWorld, SubSteppedWorldTracksLikeOneStepPerCall) {
  // 0.02 s frames: two internal steps per call; 0.01 s frames: one.
  const State two = track_in_game_world(0.02, 4, 2.0);
  const State one = track_in_game_world(0.01, 1, 2.0);
  double worst = 0;
  for (size_t i = 0; i < one.rotation.size(); ++i) worst = std::max(worst, angle_between_rad(one.rotation[i], two.rotation[i]));
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(glm::length(one.root_position_world_m - two.root_position_world_m), 1e-9);
}

// A game's force callback works whether it was added before or after the
// tracker: the tracker resets its character's forces in the hub's
// clear_forces phase, before any apply_forces callback.
TEST(GameWorld, AGameForceAddedBeforeTheTrackerIsNotWipedOut) {
  auto final_root = [](bool force_first, bool push) {
    PhysicsWorld world;
    std::unique_ptr<Tracker> tracker;
    auto push_callback = [&](double) {
      if (push && world.ticks() < 20) tracker->character().add_external_force(0, Vec3(300, 0, 0), Vec3(0.0));
    };
    if (force_first) world.pre_tick().add(push_callback);
    tracker = std::make_unique<Tracker>(world, test::still_motion(1.0));
    if (!force_first) world.pre_tick().add(push_callback);
    for (int k = 0; k < 20; ++k) world.step();  // to the end of the push
    State s;
    tracker->character().read_state(s);
    return s.root_position_world_m;
  };
  const Vec3 still = final_root(true, false);
  const Vec3 before = final_root(true, true), after = final_root(false, true);
  std::printf("root pushed 0.2 s by 300 N: %.4f m (force added before the tracker), %.4f m (after)\n",
              before.x - still.x, after.x - still.x);
  EXPECT_GT(before.x - still.x, 0.01);  // the push moved it
  EXPECT_NEAR(before.x, after.x, 1e-12);   // and the same either way
}

TEST(PreTickHub, ClearPhaseRunsFirstAndCallbacksMayRemoveThemselves) {
  PreTickHub hub;
  std::vector<std::string> order;
  int self = 0;
  hub.add([&](double) { order.push_back("apply 1"); });
  self = hub.add([&](double) {
    order.push_back("apply 2 (removes itself, adds one)");
    hub.remove(self);
    hub.add([&](double) { order.push_back("added"); });
  });
  hub.add([&](double) { order.push_back("clear"); }, TickPhase::clear_forces);
  hub.run(0.01);
  EXPECT_EQ(order, (std::vector<std::string>{"clear", "apply 1", "apply 2 (removes itself, adds one)"}));
  order.clear();
  hub.run(0.01);
  EXPECT_EQ(order, (std::vector<std::string>{"clear", "apply 1", "added"}));
}

TEST(PhysicsWorld, AdvanceCountsTheTicksItDrops) {
  PhysicsWorld world(0.01);
  EXPECT_EQ(world.advance(0.035), 3);
  EXPECT_NEAR(world.interpolation_alpha(), 0.5, 1e-9);
  EXPECT_EQ(world.dropped_ticks(), 0);
  EXPECT_EQ(world.advance(1.0, 10), 10);  // a one-second hitch: 10 ticks run, the other 90 dropped
  EXPECT_EQ(world.ticks(), 13);
  EXPECT_EQ(world.dropped_ticks(), 90);
  EXPECT_NEAR(world.interpolation_alpha(), 0.5, 1e-6);  // the phase survives
  EXPECT_THROW(world.advance(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(world.advance(-0.01), std::invalid_argument);
  EXPECT_EQ(world.ticks(), 13);
}

// The contact solver's settings reach Bullet's solver info (its defaults
// when none are set) and read back; the warm start is one bit of the
// solver mode, set and cleared without touching the others; bad values are
// refused and change nothing.
TEST(PhysicsWorld, ContactSolverSettingsReachBulletAndReadBack) {
  PhysicsWorld world;
  const btContactSolverInfo& info = world.bullet().getSolverInfo();
  const int mode = info.m_solverMode;
  ContactSolverSettings s = world.contact_solver();
  EXPECT_EQ(s.iterations, 10);  // Bullet's
  EXPECT_FALSE(s.warm_start);
  s.iterations = 100;
  s.warm_start = true;
  world.set_contact_solver(s);
  EXPECT_EQ(info.m_numIterations, 100);
  EXPECT_EQ(info.m_solverMode, mode | SOLVER_USE_ARTICULATED_WARMSTARTING);
  EXPECT_EQ(world.contact_solver().iterations, 100);
  EXPECT_TRUE(world.contact_solver().warm_start);
  s.warm_start = false;
  world.set_contact_solver(s);
  EXPECT_EQ(info.m_solverMode, mode);
  s.iterations = 0;
  EXPECT_THROW(world.set_contact_solver(s), std::invalid_argument);
  EXPECT_EQ(info.m_numIterations, 100);
}

}  // namespace
}  // namespace pdtrack
