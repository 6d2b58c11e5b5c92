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
// docs/contact-control.md). And on every step: by default (3 perturbations
// while the manifold has fewer than 3 points) a manifold holding a stale
// point a few millimetres off keeps the perturbations off, and a loaded
// point that is not the deepest vertex is never re-found: its anchor on the
// ground stays where it was made while the foot creeps, and once the drift
// passes the contact breaking threshold (4.4 mm for a foot) Bullet drops
// it, loaded, at the start of a step (measured: docs/contact-control.md,
// "Forces the ground cannot refuse"). A manifold holds at most 4 points,
// so a threshold of 5 perturbs always, and each step's touching vertices
// replace the cached ones, re-anchored.
struct CollisionConfiguration : btDefaultCollisionConfiguration {
  static constexpr int perturbations = 3, perturb_below_points = 5;
  CollisionConfiguration() { setPlaneConvexMultipointIterations(perturbations, perturb_below_points); }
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
