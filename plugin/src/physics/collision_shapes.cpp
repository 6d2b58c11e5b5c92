#include "physics/collision_shapes.hpp"

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btMultiSphereShape.h>

namespace pdtrack {
namespace {

btVector3 bt(const Vec3& v) { return btVector3(v.x, v.y, v.z); }

}  // namespace

std::unique_ptr<btConvexShape> make_bullet_shape(const CollisionGeometry& g, const Vec3& com) {
  if (g.kind == CollisionShapeKind::tapered_capsule) {
    const btVector3 centres[2] = {bt(g.centre_m[0] - com), bt(g.centre_m[1] - com)};
    const btScalar radii[2] = {g.radius_m[0], g.radius_m[1]};
    auto capsule = std::make_unique<btMultiSphereShape>(centres, radii, 2);
    // The spheres' surface does not depend on the margin (Bullet subtracts
    // it from the support point and GJK adds it back); a small one keeps the
    // AABB and the contact thresholds tight (Bullet's default is 4 cm).
    capsule->setMargin(g.margin_m);
    return capsule;
  }
  auto hull = std::make_unique<btConvexHullShape>();
  for (const Vec3& p : g.hull_m) hull->addPoint(bt(p - com), false);
  hull->recalcLocalAabb();
  hull->setMargin(g.margin_m);
  return hull;
}

}  // namespace pdtrack
