#pragma once
// The character's collision shapes as geometry, in each body's frame (origin
// at its joint, docs/conventions.md), with no Bullet in sight: physics/
// turns them into Bullet shapes, the self-collision scan and the floor fit
// use the same numbers (docs/contacts.md).
//
// Derived from each body's Hanavan-Kwon solid, slimmer (girth_fraction):
//  - the limbs' truncated cones and the ellipsoids (head, hands): a tapered
//    capsule inscribed in the solid (the convex hull of two spheres on its
//    axis, each touching its end of the segment);
//  - the trunk's elliptical solids, the clavicles' caps and the thighs'
//    elliptical frusta: the convex hull of their two end cross-sections;
//  - the feet: a hull with a flat sole (heel and ball of the foot on one
//    plane), so that the ground carries a planted foot flat, whatever the
//    clip's ankle-to-toe axis does (a capsule foot stands on its toe).
#include <array>
#include <span>
#include <vector>

#include "pdtrack/contact.hpp"
#include "pdtrack/model.hpp"

namespace pdtrack {

enum class CollisionShapeKind { tapered_capsule, convex_hull };

struct CollisionGeometry {
  CollisionShapeKind kind = CollisionShapeKind::tapered_capsule;
  // tapered_capsule: the convex hull of two spheres (centres on the body's axis).
  std::array<Vec3, 2> centre_m{Vec3(0.0), Vec3(0.0)};
  std::array<double, 2> radius_m{0.0, 0.0};
  // convex_hull: its points, inset by margin_m: the outer surface is their
  // hull grown by margin_m (Bullet's margin), so it stays where it is drawn.
  // (A capsule's surface is its spheres' whatever the margin.)
  std::vector<Vec3> hull_m;
  double margin_m = 0.0;
  // Feet: the sole's four corners (heel outside, heel inside, ball outside,
  // ball inside), on the sole plane; `sole_down` its unit normal, pointing
  // out of the foot (down when the foot is planted).
  bool has_sole = false;
  std::array<Vec3, 4> sole_m{};
  Vec3 sole_down = Vec3(0.0);

  // The point of the shape farthest along `direction` (unit), body frame:
  // the support function, for the ground clearance and tests.
  Vec3 support(const Vec3& direction) const;
};

// Where a foot's sole lies, in the foot's frame: its outward normal (unit;
// from the clip: the mean world down while the foot is planted). Empty: the
// foot's rest-pose down direction (body +y, docs/conventions.md).
// `extension_m`: the sole moved out along its normal by that much (FloorFit::sole_extension_m).
struct SoleFrames {
  Vec3 left_down = Vec3(0.0, 1.0, 0.0), right_down = Vec3(0.0, 1.0, 0.0);
  double left_extension_m = 0.0, right_extension_m = 0.0;
};

// One geometry per body of `model` (the human: human_body_count bodies).
std::vector<CollisionGeometry> collision_geometry(const Model& model, const CollisionShapeSettings& settings,
                                                  const SoleFrames& soles);

}  // namespace pdtrack
