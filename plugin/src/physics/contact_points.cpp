#include "physics/contact_points.hpp"

#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include "physics/character_colliders.hpp"

namespace pdtrack {
namespace {

Vec3 from_bt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }

ContactKind kind_of(const btCollisionObject& other, bool same_character) {
  if (same_character) return ContactKind::self;
  return other.isStaticOrKinematicObject() ? ContactKind::static_world : ContactKind::dynamic;
}

}  // namespace

int read_contact_points(const btCollisionWorld& world, const CharacterColliders& colliders,
                        std::span<ContactPoint> out, double touch_m, ContactPointPose pose) {
  const btDispatcher* dispatcher = world.getDispatcher();
  int found = 0;
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = const_cast<btDispatcher*>(dispatcher)->getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const int body_a = colliders.body_of(a), body_b = colliders.body_of(b);
    if (body_a < 0 && body_b < 0) continue;
    // Bullet's normal on B points from B towards A: it pushes A out of B.
    const bool ours_is_a = body_a >= 0;
    const int body = ours_is_a ? body_a : body_b;
    const int other_body = ours_is_a ? body_b : body_a;
    const ContactKind kind = kind_of(ours_is_a ? *b : *a, body_a >= 0 && body_b >= 0);
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      const btManifoldPoint& p = manifold->getContactPoint(k);
      btVector3 on_a = p.getPositionWorldOnA(), on_b = p.getPositionWorldOnB();
      double distance = p.getDistance();
      if (pose == ContactPointPose::current) {
        on_a = a->getWorldTransform() * p.m_localPointA;
        on_b = b->getWorldTransform() * p.m_localPointB;
        distance = (on_a - on_b).dot(p.m_normalWorldOnB);
        // What the coming step's refreshContactPoints keeps: it drops a point
        // farther off than the breaking threshold, or whose two ends have
        // slid apart along the surface by more than it (a loaded toe whose
        // anchor on the ground stayed where it was made while the foot crept).
        const btScalar limit = manifold->getContactBreakingThreshold();
        const btVector3 slid = on_b - (on_a - p.m_normalWorldOnB * distance);
        if (distance > limit || slid.length2() > limit * limit) continue;
      }
      if (!(distance < touch_m || p.getAppliedImpulse() > 0.0)) continue;
      if (found < static_cast<int>(out.size())) {
        ContactPoint& c = out[static_cast<size_t>(found)];
        c.body = body;
        c.other_body = kind == ContactKind::self ? other_body : -1;
        c.kind = kind;
        c.point_world_m = from_bt(ours_is_a ? on_a : on_b);
        c.normal_world = (ours_is_a ? 1.0 : -1.0) * from_bt(p.m_normalWorldOnB);
        c.depth_m = distance < 0.0 ? -distance : 0.0;
        c.normal_impulse_ns = p.getAppliedImpulse();
        c.distance_m = distance;
        c.friction = p.m_combinedFriction;
      }
      ++found;
    }
  }
  return found;
}

}  // namespace pdtrack
