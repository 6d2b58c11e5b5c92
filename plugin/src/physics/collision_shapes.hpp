#pragma once
// Bullet shapes of the character's collision geometry (model/collision_geometry.hpp),
// in a link's frame: Bullet's link frame sits at the body's centre of mass
// with the body's axes (bullet_character.cpp), so every point moves by -com.
#include <memory>

#include "model/collision_geometry.hpp"

class btConvexShape;

namespace pdtrack {

// A tapered capsule becomes a btMultiSphereShape (two spheres: their convex
// hull, exactly), a hull a btConvexHullShape with the geometry's margin.
std::unique_ptr<btConvexShape> make_bullet_shape(const CollisionGeometry& geometry, const Vec3& com_body_m);

}  // namespace pdtrack
