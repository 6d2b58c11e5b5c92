#pragma once
// The character's contacts after a step, from Bullet's persistent manifolds
// (docs/contacts.md): every point where one of its colliders touches
// something, classified by what it touches. No allocation: the caller's
// buffer is filled up to its size.
#include <span>

#include "pdtrack/contact.hpp"

class btCollisionWorld;

namespace pdtrack {

class CharacterColliders;

// Where a point's position and distance are taken:
//   as_detected: as Bullet's collision detection found them at the start of
//     the last step (the manifold's own values: before that step moved the bodies);
//   current: the manifold's points carried to the bodies' poses now (their
//     local points on each body, the distance along the manifold's normal),
//     what Bullet's next step starts from (btPersistentManifold::refreshContactPoints
//     does the same at the start of the next collision detection).
enum class ContactPointPose { as_detected, current };

// Points of manifolds that touch: a distance below `touch_m` (0: a
// negative one), or a normal impulse. Returns how many were found
// (possibly more than out.size(); those past it are not written).
int read_contact_points(const btCollisionWorld& world, const CharacterColliders& colliders,
                        std::span<ContactPoint> out, double touch_m = 0.0,
                        ContactPointPose pose = ContactPointPose::as_detected);

}  // namespace pdtrack
