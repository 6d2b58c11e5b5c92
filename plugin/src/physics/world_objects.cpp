// PhysicsWorld's ground, props and contact solver settings (physics_world.hpp).
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "physics/world_parts.hpp"

namespace pdtrack {
namespace {

btVector3 bt(const Vec3& v) { return btVector3(v.x, v.y, v.z); }
btQuaternion bt(const Quat& q) { return btQuaternion(q.x, q.y, q.z, q.w); }
Vec3 from_bt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
Quat from_bt(const btQuaternion& q) { return Quat(q.w(), q.x(), q.y(), q.z()); }

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The rotation taking +Z onto the unit vector n.
Quat z_onto(const Vec3& n) {
  const Vec3 z(0, 0, 1);
  const double c = glm::dot(z, n);
  if (c < -1.0 + 1e-12) return Quat(0, 1, 0, 0);  // half a turn about X
  const Vec3 axis = glm::cross(z, n);
  return glm::normalize(Quat(1.0 + c, axis.x, axis.y, axis.z));
}

void check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("physics world: " + what);
}

std::unique_ptr<btCollisionShape> prop_shape(const Prop& p) {
  switch (p.shape) {
    case Prop::Shape::box:
      check(p.half_extents_m.x > 0 && p.half_extents_m.y > 0 && p.half_extents_m.z > 0 && finite(p.half_extents_m),
            "a box prop needs positive, finite half extents");
      return std::make_unique<btBoxShape>(bt(p.half_extents_m));
    case Prop::Shape::sphere:
      check(p.radius_m > 0 && std::isfinite(p.radius_m), "a sphere prop needs a positive, finite radius");
      return std::make_unique<btSphereShape>(p.radius_m);
    case Prop::Shape::capsule:
      check(p.radius_m > 0 && std::isfinite(p.radius_m) && p.length_m >= 0 && std::isfinite(p.length_m),
            "a capsule prop needs a positive radius and a non-negative length");
      return std::make_unique<btCapsuleShapeZ>(p.radius_m, p.length_m);
  }
  throw std::invalid_argument("physics world: unknown prop shape");
}

}  // namespace

Ground ground_on(const FloorFit& floor) {
  Ground g;
  g.normal_world = floor.normal_world;
  g.offset_m = floor.offset_m;
  return g;
}

Prop projectile(const Vec3& from, const Vec3& velocity, double radius_m, double mass_kg) {
  Prop p;
  p.shape = Prop::Shape::sphere;
  p.radius_m = radius_m;
  p.mass_kg = mass_kg;
  p.pose.origin_world_m = from;
  p.velocity_world_m_s = velocity;
  p.material = Material{0.5, 0.5};
  p.continuous = true;
  return p;
}

PhysicsWorld::Parts::~Parts() {
  for (auto& slot : props)
    if (slot.object.body) world.removeRigidBody(slot.object.body.get());
  if (ground.body) world.removeRigidBody(ground.body.get());
}

void PhysicsWorld::set_ground(const Ground& g) {
  check(finite(g.normal_world) && std::abs(glm::length(g.normal_world) - 1.0) < 1e-9,
        "the ground's normal must be a finite unit vector");
  check(std::isfinite(g.offset_m), "the ground's offset must be finite");
  check(g.half_extent_m > 0 && std::isfinite(g.half_extent_m), "the ground's half extent must be positive");
  remove_ground();
  OwnedBody& ground = parts_->ground;
  btTransform pose;
  if (g.shape == Ground::Shape::plane) {
    ground.shape = std::make_unique<btStaticPlaneShape>(bt(g.normal_world), g.offset_m);
    pose.setIdentity();
  } else {
    constexpr double half_thickness_m = 0.5;
    ground.shape = std::make_unique<btBoxShape>(btVector3(g.half_extent_m, g.half_extent_m, half_thickness_m));
    // The box's top face on the plane, under the point of the plane nearest the origin.
    pose = btTransform(bt(z_onto(g.normal_world)), bt((g.offset_m - half_thickness_m) * g.normal_world));
  }
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, ground.shape.get());
  info.m_startWorldTransform = pose;
  info.m_friction = g.material.friction;
  info.m_restitution = g.material.restitution;
  ground.body = std::make_unique<btRigidBody>(info);
  world_->addRigidBody(ground.body.get());
}

void PhysicsWorld::remove_ground() {
  OwnedBody& ground = parts_->ground;
  if (ground.body) world_->removeRigidBody(ground.body.get());
  ground = OwnedBody{};
}

bool PhysicsWorld::has_ground() const { return parts_->ground.body != nullptr; }
const btCollisionObject* PhysicsWorld::ground_object() const { return parts_->ground.body.get(); }

PropId PhysicsWorld::add_prop(const Prop& p) {
  check(p.mass_kg > 0 && std::isfinite(p.mass_kg), "a prop needs a positive, finite mass");
  check(finite(p.pose.origin_world_m) && finite(p.velocity_world_m_s) && finite(p.omega_world_rad_s),
        "a prop's pose and velocities must be finite");
  const double qn = glm::length(glm::dvec4(p.pose.world_from_body.x, p.pose.world_from_body.y,
                                           p.pose.world_from_body.z, p.pose.world_from_body.w));
  check(std::isfinite(qn) && qn > 0.5, "a prop's rotation must be a finite, non-zero quaternion");
  OwnedBody object;
  object.shape = prop_shape(p);
  btVector3 inertia(0, 0, 0);
  object.shape->calculateLocalInertia(p.mass_kg, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(p.mass_kg, nullptr, object.shape.get(), inertia);
  info.m_startWorldTransform = btTransform(bt(glm::normalize(p.pose.world_from_body)), bt(p.pose.origin_world_m));
  info.m_friction = p.material.friction;
  info.m_restitution = p.material.restitution;
  object.body = std::make_unique<btRigidBody>(info);
  object.body->setLinearVelocity(bt(p.velocity_world_m_s));
  object.body->setAngularVelocity(bt(p.omega_world_rad_s));
  if (p.continuous) {
    // Bullet sweeps a sphere of this radius whenever the body moves farther
    // than the threshold in a step (btDiscreteDynamicsWorld::integrateTransforms).
    const double r = p.shape == Prop::Shape::box ? glm::min(glm::min(p.half_extents_m.x, p.half_extents_m.y),
                                                            p.half_extents_m.z)
                                                 : p.radius_m;
    object.body->setCcdMotionThreshold(0.5 * r);
    object.body->setCcdSweptSphereRadius(0.8 * r);
  }
  world_->addRigidBody(object.body.get());

  Parts& parts = *parts_;
  int index;
  if (!parts.free_slots.empty()) {
    const auto lowest = std::min_element(parts.free_slots.begin(), parts.free_slots.end());
    index = *lowest;
    parts.free_slots.erase(lowest);
  } else {
    index = static_cast<int>(parts.props.size());
    parts.props.emplace_back();
  }
  Parts::PropSlot& slot = parts.props[static_cast<size_t>(index)];
  slot.object = std::move(object);
  ++parts.prop_count;
  return PropId{index, slot.generation};
}

bool PhysicsWorld::valid(PropId id) const {
  const Parts& parts = *parts_;
  return id.index >= 0 && id.index < static_cast<int>(parts.props.size()) &&
         parts.props[static_cast<size_t>(id.index)].generation == id.generation &&
         parts.props[static_cast<size_t>(id.index)].object.body != nullptr;
}

void PhysicsWorld::remove_prop(PropId id) {
  check(valid(id), "remove_prop: no such prop (removed already, or a stale id)");
  Parts::PropSlot& slot = parts_->props[static_cast<size_t>(id.index)];
  world_->removeRigidBody(slot.object.body.get());
  slot.object = OwnedBody{};
  ++slot.generation;
  parts_->free_slots.push_back(id.index);
  --parts_->prop_count;
}

PropState PhysicsWorld::prop_state(PropId id) const {
  check(valid(id), "prop_state: no such prop (removed already, or a stale id)");
  const btRigidBody& b = *parts_->props[static_cast<size_t>(id.index)].object.body;
  PropState s;
  s.pose.world_from_body = from_bt(b.getWorldTransform().getRotation());
  s.pose.origin_world_m = from_bt(b.getWorldTransform().getOrigin());
  s.velocity_world_m_s = from_bt(b.getLinearVelocity());
  s.omega_world_rad_s = from_bt(b.getAngularVelocity());
  return s;
}

int PhysicsWorld::prop_count() const { return parts_->prop_count; }

void PhysicsWorld::set_contact_solver(const ContactSolverSettings& s) {
  check(s.iterations >= 1 && s.iterations <= 1000, "the contact solver needs 1 to 1000 iterations");
  check(s.contact_erp >= 0 && s.contact_erp <= 1, "contact_erp must be in [0, 1]");
  check(s.cfm >= 0 && std::isfinite(s.cfm), "cfm must be finite and >= 0");
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_numIterations = s.iterations;
  info.m_erp2 = s.contact_erp;
  info.m_globalCfm = s.cfm;
  info.m_splitImpulse = s.split_impulse ? 1 : 0;
  if (s.warm_start) info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
  else info.m_solverMode &= ~SOLVER_USE_ARTICULATED_WARMSTARTING;
}

ContactSolverSettings PhysicsWorld::contact_solver() const {
  const btContactSolverInfo& info = world_->getSolverInfo();
  return ContactSolverSettings{info.m_numIterations, info.m_erp2, info.m_globalCfm, info.m_splitImpulse != 0,
                               (info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING) != 0};
}

}  // namespace pdtrack
