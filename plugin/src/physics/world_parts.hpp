#pragma once
// PhysicsWorld's Bullet parts and the objects it owns (private to physics/).
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btCollisionShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <memory>
#include <vector>

#include "pdtrack/physics_world.hpp"
#include "physics/contact_culling.hpp"

namespace pdtrack {

struct OwnedBody {
  std::unique_ptr<btCollisionShape> shape;
  std::unique_ptr<btRigidBody> body;
};

// Bullet's default configuration, except that a convex shape on a static
// plane gets its contact patch at once: by default Bullet adds one manifold
// point per step, so a sole that lands flat is held at one point for its
// first ticks and the ground cannot put its centre of pressure anywhere else
// (the contact-aware controller plans at the touching points:
// docs/contact-control.md). setPlaneConvexMultipointIterations' defaults:
// 3 perturbations while the manifold has fewer than 3 points.
struct CollisionConfiguration : btDefaultCollisionConfiguration {
  CollisionConfiguration() { setPlaneConvexMultipointIterations(); }
};

struct PhysicsWorld::Parts {
  SelfCollisionPairFilter pair_filter;  // before the world that uses it, so that it outlives it
  CollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  OwnedBody ground;
  struct PropSlot {
    OwnedBody object;  // empty when free
    int generation = 0;
  };
  std::vector<PropSlot> props;
  std::vector<int> free_slots;  // reused lowest-first, for determinism
  int prop_count = 0;

  ~Parts();
};

}  // namespace pdtrack
