#include "physics/contact_culling.hpp"

#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#include <algorithm>

#include "physics/link_collider.hpp"

namespace pdtrack {
namespace {

// Farther than this, Bullet adds no contact point (its contact breaking
// threshold, gContactBreakingThreshold, is 2 cm; a shape's own is smaller).
constexpr double cull_distance_m = 0.02;

Vec3 world_of(const btCollisionObject& o, const Vec3& p) {
  const btVector3 w = o.getWorldTransform() * btVector3(p.x, p.y, p.z);
  return Vec3(w.x(), w.y(), w.z());
}

bool apart(const LinkCollider& a, const LinkCollider& b) {
  const BoundingCapsule &ca = a.bound(), &cb = b.bound();
  const double d = segment_distance(world_of(a, ca.a_m), world_of(a, ca.b_m), world_of(b, cb.a_m), world_of(b, cb.b_m));
  return d > ca.radius_m + cb.radius_m + cull_distance_m;
}

void culling_near_callback(btBroadphasePair& pair, btCollisionDispatcher& dispatcher, const btDispatcherInfo& info) {
  const auto* a = LinkCollider::from(static_cast<const btCollisionObject*>(pair.m_pProxy0->m_clientObject));
  const auto* b = LinkCollider::from(static_cast<const btCollisionObject*>(pair.m_pProxy1->m_clientObject));
  if (a && b && apart(*a, *b)) {
    // What the narrowphase's refresh would have done: no points left.
    if (pair.m_algorithm) {
      btManifoldArray manifolds;
      pair.m_algorithm->getAllContactManifolds(manifolds);
      for (int k = 0; k < manifolds.size(); ++k) manifolds[k]->clearManifold();
    }
    return;
  }
  btCollisionDispatcher::defaultNearCallback(pair, dispatcher, info);
}

}  // namespace

void install_contact_culling(btCollisionDispatcher& dispatcher) { dispatcher.setNearCallback(culling_near_callback); }

double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9).
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
  constexpr double eps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps) return glm::length(r);
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = glm::dot(d1, r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = glm::dot(d1, d2), denom = a * e - b * b;
      s = denom > eps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return glm::length((p0 + s * d1) - (q0 + t * d2));
}

}  // namespace pdtrack
