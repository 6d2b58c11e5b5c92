#include "pdtrack/physics_world.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <stdexcept>

namespace pdtrack {

struct PhysicsWorld::Parts {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
};

PhysicsWorld::PhysicsWorld(double tick_s, Vec3 g) : parts_(std::make_unique<Parts>()), tick_s_(tick_s) {
  if (!(tick_s > 0.0)) throw std::invalid_argument("PhysicsWorld: tick must be positive");
  world_ = &parts_->world;
  world_->setGravity(btVector3(g.x, g.y, g.z));
  hub_.install_on(*world_);
}

PhysicsWorld::~PhysicsWorld() = default;

void PhysicsWorld::step() {
  // maxSubSteps = 0: one internal step of exactly tick_s (Bullet's
  // accumulator would otherwise drop or double steps; bullet-notes.md).
  world_->stepSimulation(tick_s_, 0);
  ++ticks_;
}

int PhysicsWorld::advance(double elapsed_s, int max_ticks) {
  remainder_s_ += elapsed_s;
  int n = 0;
  while (remainder_s_ >= tick_s_ && n < max_ticks) {
    step();
    remainder_s_ -= tick_s_;
    ++n;
  }
  if (n == max_ticks && remainder_s_ >= tick_s_) remainder_s_ = 0.0;  // fell behind: drop the backlog
  return n;
}

}  // namespace pdtrack
