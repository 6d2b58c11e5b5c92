#pragma once
// Contact mode (docs/contacts.md): the character gets collision shapes, may
// collide with itself and with the world (the ground, props, projectiles,
// other characters). The paper's isolated setup (no shapes) stays the
// default; ContactSettings::enabled switches a tracked motion to contact
// mode. Everything here is fixed when the motion is prepared
// (TrackedMotionOptions::contact), because the shapes, the self-collision
// filter and the floor are computed from the clip once, then shared.
#include <string>
#include <utility>
#include <vector>

#include "pdtrack/math.hpp"

namespace pdtrack {

// Surface properties of one collider. Bullet combines two colliders'
// friction by their product and their restitution by their product.
struct Material {
  double friction = 0.8;
  double restitution = 0.0;
};

// The character's collision shapes: their own geometry (docs/contacts.md),
// slimmer than the mass solids, because the animation itself brings arms to
// the trunk and hands to the thighs.
struct CollisionShapeSettings {
  // Cross-sections (radii and semi-axes) as a fraction of the mass solids';
  // lengths along the segments are kept (and follow the model's scale).
  double girth_fraction = 0.8;
  // Bullet's collision margin on the convex hulls (trunk, thighs, feet),
  // inside the shape's outer surface (the surface stays where it is drawn).
  double hull_margin_m = 0.004;
};

struct ContactSettings {
  bool enabled = false;  // false: the paper's isolated character, no shapes
  CollisionShapeSettings shapes;
  // Self-collision between the character's bodies. Parent-child pairs never
  // collide; neither do pairs that overlap in the rest pose, nor pairs that
  // the clip's desired motion itself brings into penetration deeper than
  // `scan_tolerance_m` (scanned when the motion is prepared: the tracker
  // would fight the motion it is asked to follow).
  bool self_collision = true;
  double scan_tolerance_m = 0.005;
  // Per-pair overrides, by body index, after the rules above. A
  // parent-child pair cannot be enabled (std::invalid_argument).
  std::vector<std::pair<int, int>> enable_pairs, disable_pairs;
  // Bullet's broadphase filter for the character's colliders: the game
  // decides what may touch the character (btBroadphaseProxy groups).
  int collision_group = 1;   // btBroadphaseProxy::DefaultFilter
  int collision_mask = -1;   // btBroadphaseProxy::AllFilter
  // Bullet solves the character's contact points closer than this (the
  // contact-aware controller plans forces at the same ones: a point Bullet
  // does not solve delivers no force).
  double solve_within_m = 0.001;
  // The desired motion's planted feet held still and flat on the fitted
  // floor, the legs bent to them, and no sole below the floor (footskate
  // clean-up, docs/contact-control.md "Planted feet"): what the ground
  // carries must stand where the capture says it stands. The errors are
  // then measured against the cleaned motion (TrackedMotion::trajectory()).
  bool plant_feet = false;
  // Materials: the soles of the feet, and the rest of the body.
  Material sole{1.0, 0.0};
  Material skin{0.6, 0.0};
};

// The floor of a clip: a plane fitted to the soles of the desired motion's
// feet while they are planted (still and low), in the world frame.
struct FloorFit {
  Vec3 normal_world = Vec3(0.0, 0.0, 1.0);  // unit, up
  double offset_m = 0.0;                     // the plane is {p : normal . p = offset}
  double height_at_origin_m = 0.0;           // where the plane crosses the world's z axis
  double tilt_deg = 0.0;                     // the angle between the normal and +Z
  double rms_m = 0.0;                        // residual of the sole points used
  int samples = 0;                           // sole points in the fit
  int planted_frames[2] = {0, 0};            // left foot, right foot
  // Each foot's sole moved out along its normal by this much so that both
  // stand on the plane: a capture's two ankles are rarely the same height
  // above its floor (markers, retargeting). Estimated from the frames where
  // both feet are planted (0 without any); the collision shapes include it.
  double sole_extension_m[2] = {0.0, 0.0};
  double lowest_sole_m = 0.0;                // the lowest sole point over the clip, below the plane when < 0
  bool fitted = false;                       // false: too few planted samples; the plane is z = lowest sole point
  std::string describe() const;
};

// Why a pair of bodies may or may not collide with each other.
enum class PairRule { enabled, parent_child, rest_overlap, desired_motion, disabled_by_user, enabled_by_user, off };

struct PairVerdict {
  int body_a = -1, body_b = -1;
  PairRule rule = PairRule::enabled;
  // For desired_motion (and any pair the scan saw touch): frames of the
  // desired motion where the pair penetrates deeper than the tolerance, the
  // first of them, and the deepest penetration over the clip.
  int frames_penetrating = 0;
  int first_frame = -1;
  double max_depth_m = 0.0;
  bool collides() const { return rule == PairRule::enabled || rule == PairRule::enabled_by_user; }
};

const char* to_string(PairRule rule);

// A contact of the character after a step (Tracker::contact_points).
enum class ContactKind {
  static_world,  // the ground or any other fixed object (zero mass)
  self,          // another body of the same character
  dynamic,       // a prop, a projectile, another character
};

struct ContactPoint {
  int body = -1;        // the character's body
  int other_body = -1;  // for self contacts: the other body (each self contact is reported once)
  ContactKind kind = ContactKind::static_world;
  Vec3 point_world_m = Vec3(0.0);   // on the character's body
  Vec3 normal_world = Vec3(0.0);    // unit, pushing the character's body out of the other object
  double depth_m = 0.0;             // penetration, >= 0 (0 for points in the contact margin)
  double normal_impulse_ns = 0.0;   // the last step's impulse along the normal, N s
  double distance_m = 0.0;          // Bullet's signed distance (< 0: penetrating)
  double friction = 0.0;            // the two colliders' combined Coulomb coefficient
  bool touching() const { return depth_m > 0.0 || normal_impulse_ns > 0.0; }
};


// The contact-aware controller (docs/contacts.md): where it plans the
// ground to push, and how hard. The force lies inside the friction cone
// (a four-edge pyramid inscribed in it) and never pulls.
struct PlannedContact {
  int body = -1;
  Vec3 point_world_m = Vec3(0.0);
  Vec3 normal_world = Vec3(0.0);  // unit, out of the surface, into the character
  double friction = 0.0;
  Vec3 force_world_n = Vec3(0.0);  // what the surface is planned to apply to the character
};

}  // namespace pdtrack
