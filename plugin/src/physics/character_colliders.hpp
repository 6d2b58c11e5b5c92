#pragma once
// A BulletCharacter's collision shapes in a world (docs/contacts.md): one
// btMultiBodyLinkCollider per body, in double precision, with the
// geometry's shapes, its materials, the game's collision group and mask,
// and the self-collision table. Made by a Tracker in contact mode.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "model/collision_geometry.hpp"
#include "pdtrack/contact.hpp"

class btConvexShape;
class btMultiBody;
class btMultiBodyDynamicsWorld;
class btMultiBodyLinkCollider;

namespace pdtrack {

class BulletCharacter;
class SelfCollisionTable;

class CharacterColliders {
 public:
  // Attaches a collider per body to the character's multibody and adds them
  // to `world` (which the character must already be in).
  CharacterColliders(BulletCharacter& character, btMultiBodyDynamicsWorld& world,
                     std::span<const CollisionGeometry> geometry, const SelfCollisionTable& self_collision,
                     const ContactSettings& settings);
  ~CharacterColliders();  // takes them out of the world and off the multibody
  CharacterColliders(const CharacterColliders&) = delete;
  CharacterColliders& operator=(const CharacterColliders&) = delete;

  // The body a collider belongs to, or -1 when it is none of this character's.
  int body_of(const void* collision_object) const;
  // The collider of `body`, or null past the last body.
  const btMultiBodyLinkCollider* collider_or_null(int body) const {
    return body >= 0 && body < static_cast<int>(colliders_.size()) ? colliders_[static_cast<size_t>(body)].get()
                                                                  : nullptr;
  }

 private:
  btMultiBody& multibody_;
  btMultiBodyDynamicsWorld& world_;
  std::vector<std::unique_ptr<btConvexShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
};

}  // namespace pdtrack
