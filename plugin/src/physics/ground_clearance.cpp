#include "physics/ground_clearance.hpp"

#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>

#include "physics/character_colliders.hpp"

namespace pdtrack {
namespace {

struct DeepestStatic : btCollisionWorld::ContactResultCallback {
  const btCollisionObject* self;
  btVector3 up;
  double lift = 0.0;
  DeepestStatic(const btCollisionObject* object, const btVector3& up_world) : self(object), up(up_world) {}

  btScalar addSingleResult(btManifoldPoint& p, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override {
    const bool self_is_a = a->getCollisionObject() == self;
    const btCollisionObject* other = self_is_a ? b->getCollisionObject() : a->getCollisionObject();
    if (!other->isStaticOrKinematicObject() || !(p.getDistance() < 0)) return 0;
    // The normal on B points from B to A: the way out for A.
    const btVector3 out = self_is_a ? p.m_normalWorldOnB : -p.m_normalWorldOnB;
    const double along_up = std::max(static_cast<double>(out.dot(up)), 0.2);  // a steep wall: rise anyway, bounded
    lift = std::max(lift, -static_cast<double>(p.getDistance()) / along_up);
    return 0;
  }
};

}  // namespace

double clearance_lift_m(btCollisionWorld& world, const CharacterColliders& colliders, const Vec3& up) {
  double lift = 0.0;
  const btVector3 up_bt(up.x, up.y, up.z);
  for (int body = 0;; ++body) {
    const btMultiBodyLinkCollider* c = colliders.collider_or_null(body);
    if (!c) break;
    DeepestStatic deepest(c, up_bt);
    world.contactTest(const_cast<btMultiBodyLinkCollider*>(c), deepest);
    lift = std::max(lift, deepest.lift);
  }
  return lift;
}

}  // namespace pdtrack
