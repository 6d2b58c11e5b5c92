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

#include "pdtrack/tracker.hpp"
#include "synthetic_motion.hpp"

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

}  // namespace
}  // namespace pdtrack
