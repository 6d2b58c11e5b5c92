#pragma once
// A btMultiBodyDynamicsWorld set up for tracking: explicit gravity, one
// fixed step per tick (100 Hz by default), pre-tick callbacks through a
// PreTickHub, and a time accumulator for a game loop that renders at its
// own rate. For contact mode (docs/contacts.md) it holds an optional
// static ground and props (boxes, spheres, capsules with mass, added and
// removed at run time; projectiles are fast spheres with continuous
// collision detection).
#include <memory>
#include <vector>

#include "pdtrack/contact.hpp"
#include "pdtrack/model.hpp"
#include "pdtrack/pre_tick_hub.hpp"

class btCollisionObject;
class btMultiBodyDynamicsWorld;

namespace pdtrack {

// A static ground: the half-space under a plane {p : normal . p = offset}.
// As a plane (the default) it is infinite: every collider overlaps it in the
// broadphase, the contact culling (physics/contact_culling.hpp) passes only
// those whose bounding capsule comes within 2 cm of it, and Bullet's
// plane-convex algorithm takes one support point per collider. As a box it
// is a slab 1 m thick and 2 half_extent_m wide, centred under the world's
// origin, met by GJK (and EPA when a foot sinks in): dearer, 1.1x the
// plane's instructions per tick on a walk and more where feet sink in
// (docs/performance.md), for the same penetration, skating and root residual.
struct Ground {
  enum class Shape { box, plane };
  Vec3 normal_world = Vec3(0.0, 0.0, 1.0);
  double offset_m = 0.0;
  Shape shape = Shape::plane;
  double half_extent_m = 200.0;  // box only
  Material material{0.9, 0.0};
};
// The ground of a fitted floor (TrackedMotion::floor()).
Ground ground_on(const FloorFit& floor);

// A rigid prop (docs/contacts.md).
struct Prop {
  enum class Shape { box, sphere, capsule };
  Shape shape = Shape::box;
  Vec3 half_extents_m = Vec3(0.1);  // box
  double radius_m = 0.1;            // sphere, capsule
  double length_m = 0.2;            // capsule: between its two sphere centres, along its z
  double mass_kg = 1.0;             // > 0
  BodyPose pose;                    // world_from_body at its centre
  Vec3 velocity_world_m_s = Vec3(0.0);
  Vec3 omega_world_rad_s = Vec3(0.0);
  Material material{0.5, 0.1};
  // Continuous collision detection (a swept sphere): on for projectiles, so
  // that a fast ball cannot pass through a limb between two ticks.
  bool continuous = false;
};
// A ball thrown from `from_world_m` with `velocity`: a projectile
// (continuous), by default 0.11 m and 0.45 kg (a football).
Prop projectile(const Vec3& from_world_m, const Vec3& velocity_world_m_s, double radius_m = 0.11,
                double mass_kg = 0.45);

// A prop's handle: stays valid until it is removed (Box2D-style id with a
// generation, so that a stale handle is refused rather than reused).
struct PropId {
  int index = -1;
  int generation = 0;
};

struct PropState {
  BodyPose pose;
  Vec3 velocity_world_m_s = Vec3(0.0);
  Vec3 omega_world_rad_s = Vec3(0.0);
};

// Bullet's contact solver settings that matter for tracking (docs/contacts.md).
// The defaults are Bullet's (btContactSolverInfo).
struct ContactSolverSettings {
  int iterations = 10;        // sequential-impulse iterations per step
  double contact_erp = 0.2;   // fraction of a penetration corrected per step (Baumgarte, m_erp2)
  double cfm = 0.0;           // constraint force mixing: softness
  bool split_impulse = true;  // rigid props only: position correction kept apart from the velocities;
                              // btMultiBodyConstraintSolver always folds it into the velocity (Baumgarte)
  // Multibody contacts start from the last step's normal impulse (Bullet's
  // SOLVER_USE_ARTICULATED_WARMSTARTING, scaled by its articulated warm-starting
  // factor, and only where the contact's right-hand side changed by less than 2x).
  bool warm_start = false;
};

class PhysicsWorld {
 public:
  explicit PhysicsWorld(double tick_s = 0.01, Vec3 gravity_world_m_s2 = standard_gravity_world());
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  btMultiBodyDynamicsWorld& bullet() { return *world_; }
  PreTickHub& pre_tick() { return hub_; }
  double tick_s() const { return tick_s_; }
  double time_s() const { return static_cast<double>(ticks_) * tick_s_; }
  long long ticks() const { return ticks_; }

  // Exactly one fixed step: the pre-tick callbacks, then Bullet's step.
  void step();
  // Runs as many fixed steps as `elapsed_s` (plus the carried remainder)
  // holds, at most `max_ticks`; returns how many ran. A game that falls
  // further behind than that (a hitch, a breakpoint) loses the rest of the
  // backlog rather than spiralling: dropped_ticks() counts those ticks.
  int advance(double elapsed_s, int max_ticks = 10);
  long long dropped_ticks() const { return dropped_ticks_; }
  // The fraction of a tick carried over, in [0, 1): for interpolated rendering.
  double interpolation_alpha() const { return remainder_s_ / tick_s_; }

  // The ground (replaces any earlier one). Throws std::invalid_argument for
  // a non-unit or non-finite normal.
  void set_ground(const Ground& ground);
  void remove_ground();
  bool has_ground() const;
  const btCollisionObject* ground_object() const;

  // Props: added and removed at run time (between ticks). Throws
  // std::invalid_argument for a non-positive mass or size, or a non-finite value.
  PropId add_prop(const Prop& prop);
  void remove_prop(PropId id);  // a stale or removed id is refused (std::invalid_argument)
  bool valid(PropId id) const;
  PropState prop_state(PropId id) const;
  int prop_count() const;

  void set_contact_solver(const ContactSolverSettings& settings);
  ContactSolverSettings contact_solver() const;

 private:
  struct Parts;
  std::unique_ptr<Parts> parts_;
  btMultiBodyDynamicsWorld* world_ = nullptr;
  PreTickHub hub_;
  double tick_s_;
  double remainder_s_ = 0.0;
  long long ticks_ = 0;
  long long dropped_ticks_ = 0;
};

// For a game that owns its Bullet world (docs/contacts.md): installs the
// contact culling PhysicsWorld installs on its own, a near callback by which
// a pair of two characters' colliders whose bounding capsules are apart
// skips Bullet's narrowphase for the tick (no contact is lost). It replaces
// the dispatcher's near callback (Bullet's defaultNearCallback, or the
// game's own). Throws std::invalid_argument if the world's dispatcher is
// not a btCollisionDispatcher.
void install_contact_culling(btMultiBodyDynamicsWorld& world);

}  // namespace pdtrack
