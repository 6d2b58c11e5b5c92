#include "pdtrack/bullet_character.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLink.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dynamics/energy.hpp"
#include "dynamics/kinematics.hpp"

namespace pdtrack {
namespace {

btVector3 bt(const Vec3& v) { return btVector3(v.x, v.y, v.z); }
Vec3 from_bt(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
btQuaternion bt(const Quat& q) { return btQuaternion(q.x, q.y, q.z, q.w); }
Quat from_bt(const btQuaternion& q) { return Quat(q.w(), q.x(), q.y(), q.z()); }

}  // namespace

struct BulletCharacter::Scratch {
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  btAlignedObjectArray<btScalar> r;
  btAlignedObjectArray<btVector3> v;
  btAlignedObjectArray<btMatrix3x3> m;
  // clamp_angular_speeds: the state before and after, and its kinematics.
  State before, after;
  std::vector<BodyPose> poses;
  std::vector<BodyVelocity> velocities;
  std::vector<double> speed_bound;  // rad/s, per body
};

BulletCharacter::BulletCharacter(const Model& model) : model_(model), scratch_(std::make_unique<Scratch>()) {
  scratch_->poses.resize(static_cast<size_t>(model.body_count()));
  scratch_->velocities.resize(static_cast<size_t>(model.body_count()));
  scratch_->speed_bound.resize(static_cast<size_t>(model.body_count()));
  const int links = model.body_count() - 1;
  const Body& root = model.body(0);
  body_ = std::make_unique<btMultiBody>(links, root.mass_kg, bt(root.inertia_com_kgm2), /*fixedBase=*/false,
                                        /*canSleep=*/false);
  for (int i = 1; i <= links; ++i) {
    const Body& b = model.body(i);
    const Body& p = model.body(b.parent);
    // Joint quaternion q = parent_from_body with zero-rotation identity:
    // Bullet caches rotParentToThis = conj(q) * zeroRot.
    body_->setupSpherical(i - 1, b.mass_kg, bt(b.inertia_com_kgm2), b.parent - 1, btQuaternion(0, 0, 0, 1),
                          bt(b.origin_in_parent_m - p.com_m), bt(b.com_m), /*disableParentCollision=*/true);
  }
  body_->finalizeMultiDof();
  body_->setLinearDamping(0);
  body_->setAngularDamping(0);
  body_->setMaxCoordinateVelocity(1e6);
  body_->setMaxAppliedImpulse(1e9);
  body_->setUseGyroTerm(true);
  body_->setHasSelfCollision(false);
  set_state(State::zero(model));
}

BulletCharacter::~BulletCharacter() = default;

void BulletCharacter::add_to(btMultiBodyDynamicsWorld& world) {
  world.addMultiBody(body_.get());
  world_ = &world;
}

void BulletCharacter::remove_from(btMultiBodyDynamicsWorld& world) {
  world.removeMultiBody(body_.get());
  if (world_ == &world) world_ = nullptr;
}

void BulletCharacter::set_state(const State& s) {
  const Quat& world_from_root = s.rotation[0];
  // Bullet's base quaternion rotates world to base.
  body_->setWorldToBaseRot(bt(glm::conjugate(world_from_root)));
  body_->setBasePos(bt(s.root_position_world_m + world_from_root * model_.body(0).com_m));
  for (int i = 1; i < model_.body_count(); ++i) {
    const Quat& q = s.rotation[static_cast<size_t>(i)];
    btScalar pos[4] = {q.x, q.y, q.z, q.w};
    body_->setJointPosMultiDof(i - 1, pos);
  }
  write_velocities(s);
  // Refresh the link caches (rotations, offsets, world transforms).
  body_->forwardKinematics(scratch_->world_to_local, scratch_->local_origin);
  body_->updateCollisionObjectWorldTransforms(scratch_->world_to_local, scratch_->local_origin);
}

void BulletCharacter::read_state(State& s) const {
  const Body& root = model_.body(0);
  s.rotation.resize(static_cast<size_t>(model_.body_count()));
  s.velocity.resize(static_cast<size_t>(model_.dof()));
  const Quat world_from_root = glm::normalize(glm::conjugate(from_bt(body_->getWorldToBaseRot())));
  const Vec3 com_offset_world = world_from_root * root.com_m;
  const Vec3 omega = from_bt(body_->getBaseOmega());
  s.rotation[0] = world_from_root;
  s.root_position_world_m = from_bt(body_->getBasePos()) - com_offset_world;
  const std::span<double> v(s.velocity);
  set_block3(v, 0, omega);
  set_block3(v, 3, from_bt(body_->getBaseVel()) - glm::cross(omega, com_offset_world));
  for (int i = 1; i < model_.body_count(); ++i) {
    const btScalar* q = body_->getJointPosMultiDof(i - 1);
    s.rotation[static_cast<size_t>(i)] = glm::normalize(Quat(q[3], q[0], q[1], q[2]));
    const btScalar* w = body_->getJointVelMultiDof(i - 1);
    set_block3(v, Model::dof_offset(i), Vec3(w[0], w[1], w[2]));
  }
}

void BulletCharacter::read_poses(std::span<BodyPose> poses) const {
  // One O(n) pass of Bullet's own kinematics over the current joint state
  // (localFrameToWorld would walk the chain once per body).
  body_->forwardKinematics(scratch_->world_to_local, scratch_->local_origin);
  for (int i = 0; i < model_.body_count(); ++i) {
    const Body& b = model_.body(i);
    const btTransform world_from_com =
        i == 0 ? body_->getBaseWorldTransform() : body_->getLink(i - 1).m_cachedWorldTransform;
    // The body origin sits at -com in the link (COM) frame.
    poses[static_cast<size_t>(i)].origin_world_m = from_bt(world_from_com * bt(-b.com_m));
    poses[static_cast<size_t>(i)].world_from_body = glm::normalize(from_bt(world_from_com.getRotation()));
  }
}

void BulletCharacter::add_generalized_forces(std::span<const double> tau) {
  const Body& root = model_.body(0);
  const Quat world_from_root = glm::conjugate(from_bt(body_->getWorldToBaseRot()));
  const Vec3 com_offset_world = world_from_root * root.com_m;
  const Vec3 force = block3(tau, 3);
  // Moment about the root origin -> moment about the COM: n_c = n_o - r x f.
  const Vec3 moment_com = block3(tau, 0) - glm::cross(com_offset_world, force);
  body_->addBaseForce(bt(force));
  body_->addBaseTorque(bt(moment_com));
  for (int i = 1; i < model_.body_count(); ++i) {
    const int o = Model::dof_offset(i);
    for (int d = 0; d < 3; ++d) body_->addJointTorqueMultiDof(i - 1, d, tau[static_cast<size_t>(o + d)]);
  }
}

void BulletCharacter::add_external_force(int body, const Vec3& force, const Vec3& point) {
  if (body == 0) {
    body_->addBaseForce(bt(force));
    body_->addBaseTorque(bt(glm::cross(point - from_bt(body_->getBasePos()), force)));
    return;
  }
  const btVector3 com = body_->localPosToWorld(body - 1, btVector3(0, 0, 0));
  body_->addLinkForce(body - 1, bt(force));
  body_->addLinkTorque(body - 1, bt(glm::cross(point - from_bt(com), force)));
}

void BulletCharacter::clear_forces_to_gravity(const Vec3& g) {
  body_->clearForcesAndTorques();
  body_->addBaseForce(bt(model_.body(0).mass_kg * g));
  for (int i = 1; i < model_.body_count(); ++i) body_->addLinkForce(i - 1, bt(model_.body(i).mass_kg * g));
}

void BulletCharacter::begin_tick() {
  clear_forces_to_gravity(world_ ? from_bt(world_->getGravity()) : model_.gravity_world());
}

void BulletCharacter::write_velocities(const State& s) {
  const std::span<const double> v(s.velocity);
  const Vec3 omega = block3(v, 0);
  body_->setBaseOmega(bt(omega));
  body_->setBaseVel(bt(block3(v, 3) + glm::cross(omega, s.rotation[0] * model_.body(0).com_m)));
  for (int i = 1; i < model_.body_count(); ++i) {
    const auto o = static_cast<size_t>(Model::dof_offset(i));
    btScalar w[3] = {v[o], v[o + 1], v[o + 2]};
    body_->setJointVelMultiDof(i - 1, w);
  }
}

int BulletCharacter::clamp_angular_speeds(double max_rad_s) {
  // The common case first, without kinematics: a body turns no faster than
  // its root's speed plus its joints' (the triangle inequality down the
  // chain; a parent is numbered before its children).
  Scratch& k = *scratch_;
  std::vector<double>& bound = k.speed_bound;
  bound[0] = body_->getBaseOmega().length();
  double fastest_bound = bound[0];
  for (int i = 1; i < model_.body_count(); ++i) {
    const btScalar* w = body_->getJointVelMultiDof(i - 1);
    bound[static_cast<size_t>(i)] = bound[static_cast<size_t>(model_.parent(i))] + std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    fastest_bound = std::max(fastest_bound, bound[static_cast<size_t>(i)]);
  }
  if (!(fastest_bound > max_rad_s)) return 0;  // NaN is the guard's
  read_state(k.before);
  forward_kinematics(model_, k.before, k.poses);
  body_velocities(model_, k.before, k.poses, k.velocities);
  double fastest = 0.0;
  for (const BodyVelocity& v : k.velocities) fastest = std::max(fastest, glm::length(v.omega_world));
  if (!(fastest > max_rad_s)) return 0;  // the bound was loose: no body past the limit
  const double energy_before_j = kinetic_energy_j(model_, k.poses, k.velocities);
  // Root to leaves (a parent is numbered before its children): a body's
  // world angular velocity is its parent's, as already held, plus its
  // joint's u; the joint's is scaled by the largest s in [0, 1] with
  // |w_parent + s u| <= max (a root of a quadratic: |w_parent| <= max).
  k.after = k.before;
  const std::span<double> v(k.after.velocity);
  int clamped = 0;
  for (int i = 0; i < model_.body_count(); ++i) {
    const auto o = static_cast<size_t>(Model::dof_offset(i));
    const Vec3 omega_parent = i == 0 ? Vec3(0.0) : k.velocities[static_cast<size_t>(model_.parent(i))].omega_world;
    // The root's block is its world omega; a joint's is in its child's frame (state.hpp).
    const Vec3 u = i == 0 ? block3(v, 0) : k.poses[static_cast<size_t>(i)].world_from_body * block3(v, o);
    double s = 1.0;
    if (glm::length(omega_parent + u) > max_rad_s) {
      const double uu = glm::dot(u, u), b = glm::dot(omega_parent, u);
      const double c = glm::dot(omega_parent, omega_parent) - max_rad_s * max_rad_s;
      s = std::clamp((-b + std::sqrt(std::max(0.0, b * b - uu * c))) / uu, 0.0, 1.0);
      for (size_t d = 0; d < 3; ++d) v[o + d] *= s;
      ++clamped;
    }
    k.velocities[static_cast<size_t>(i)].omega_world = omega_parent + s * u;
  }
  // Slowing a joint moves its descendants differently too (a hand turning
  // against its forearm then turns faster in the world), so the kinetic
  // energy is checked; when it would grow, every velocity is scaled by one factor
  // instead (energy times its square, below one: every body's angular
  // velocity scales by it too). One configuration: its poses once.
  body_velocities(model_, k.after, k.poses, k.velocities);
  if (kinetic_energy_j(model_, k.poses, k.velocities) > energy_before_j) {
    k.after = k.before;
    for (double& x : k.after.velocity) x *= max_rad_s / fastest;
  }
  // The velocities back (the positions as they were: read_state's are
  // normalised copies).
  write_velocities(k.after);
  return clamped;
}

void BulletCharacter::forward_dynamics(std::span<const double> tau, std::span<double> qddot,
                                       std::span<const PointForce> external) {
  clear_forces_to_gravity(model_.gravity_world());
  add_generalized_forces(tau);
  for (const PointForce& f : external) add_external_force(f.body, f.force_world_n, f.point_world_m);
  body_->computeAccelerationsArticulatedBodyAlgorithmMultiDof(0, scratch_->r, scratch_->v, scratch_->m, false, false,
                                                              false);
  const btScalar* out = &scratch_->r[body_->getNumDofs()];  // [base omega_dot, base COM accel, joints]
  body_->clearForcesAndTorques();

  const Quat world_from_root = glm::conjugate(from_bt(body_->getWorldToBaseRot()));
  const Vec3 r = world_from_root * model_.body(0).com_m;
  const Vec3 omega = from_bt(body_->getBaseOmega());
  const Vec3 omega_dot(out[0], out[1], out[2]);
  const Vec3 a_com(out[3], out[4], out[5]);
  // Acceleration of the root origin from that of the COM (a rigid offset r).
  set_block3(qddot, 0, omega_dot);
  set_block3(qddot, 3, a_com - glm::cross(omega_dot, r) - glm::cross(omega, glm::cross(omega, r)));
  for (int k = 6; k < model_.dof(); ++k) qddot[static_cast<size_t>(k)] = out[k];
}

}  // namespace pdtrack
