#pragma once
// The character never starts inside the world (docs/contacts.md): after it
// is placed on a pose, how far it must rise to clear every static object
// (the ground, a step) it penetrates.
#include "pdtrack/math.hpp"

class btCollisionWorld;

namespace pdtrack {

class CharacterColliders;

// The distance along `up` (unit) that the whole character must move so that
// none of its colliders penetrates a static object, by Bullet's contact test
// in the current pose (0 when clear). One test: call again after moving to
// confirm (contacts on a slope can need a second step).
double clearance_lift_m(btCollisionWorld& world, const CharacterColliders& colliders, const Vec3& up);

}  // namespace pdtrack
