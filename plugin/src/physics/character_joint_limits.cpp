#include "physics/character_joint_limits.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "pdtrack/bullet_character.hpp"

namespace pdtrack {

// The fastest a violated limit is corrected (rad/s); see add_row.
constexpr double max_correction_rad_s = 1.0;

// One joint's limit: at most two unilateral angular rows per step, the
// swing's and the twist's, each made while that part is violated or would
// be by the end of the step at its current rate (a speculative row, as for
// contacts: the joint meets the limit instead of passing it first). Each
// row lies along the exact gradient of its excess (model/joint_limits.hpp).
class JointLimitConstraint : public btMultiBodyConstraint {
 public:
  JointLimitConstraint(btMultiBody* body, int link, const JointLimit& limit, double max_impulse_nms)
      : btMultiBodyConstraint(body, body, link, body->getLink(link).m_parent, /*numRows=*/2, /*isUnilateral=*/true,
                              MULTIBODY_CONSTRAINT_SPHERICAL_LIMIT),
        limit_(limit) {
    m_maxAppliedImpulse = max_impulse_nms;
  }

  void finalizeMultiDof() override {
    // The rows' Jacobians are made each step by fillMultiBodyConstraint
    // (they follow the joint); m_data only keeps the applied impulses.
    allocateJacobiansMultiDof();
    m_numDofsFinalized = m_jacSizeBoth;
  }

  int getIslandIdA() const override { return island_of(m_linkA); }
  int getIslandIdB() const override { return island_of(m_linkB); }

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
    rows_made_ = 0;
    for (int r = 0; r < m_numRows; ++r) internalSetAppliedImpulse(r, 0.0);
    const btScalar* p = m_bodyA->getJointPosMultiDof(m_linkA);  // parent_from_body, x y z w (bullet_character.cpp)
    const btScalar* w = m_bodyA->getJointVelMultiDof(m_linkA);  // omega relative, body frame (after this step's forces)
    const Quat q = glm::normalize(Quat(p[3], p[0], p[1], p[2]));
    const Vec3 omega_body(w[0], w[1], w[2]);
    const LimitViolation v = limit_violation(limit_, q);
    const double step_s = info.m_timeStep;
    // Swing: df/dt = g . omega_rel (model/joint_limits.hpp); the row along g / |g| keeps f / |g|.
    const double g = glm::length(v.swing_gradient_centre);
    if (g > 0.0) {
      const Vec3 g_body = glm::conjugate(glm::conjugate(limit_.parent_from_centre) * q) * v.swing_gradient_centre;
      const double f = v.swing_rad / g, rate = glm::dot(g_body, omega_body) / g;
      if (f > 0.0 || f + step_s * rate > 0.0)  // violated, or would be by the end of this step
        add_row(rows, data, info, 0, to_world(m_linkA, g_body / g), f);
    }
    // Twist: dtau/dt = g_t . omega_body; the row along +-g_t / |g_t| (the way the twist leaves its range).
    const double gt = glm::length(v.twist_gradient_body);
    if (gt > 0.0) {
      const Vec3 n_body = v.twist_side * v.twist_gradient_body / gt;
      const double f = v.twist_excess_rad / gt, rate = glm::dot(n_body, omega_body);
      if (f > 0.0 || f + step_s * rate > 0.0) add_row(rows, data, info, 1, to_world(m_linkA, n_body), f);
    }
  }

  void debugDraw(btIDebugDraw*) override {}
  int rows_made() const { return rows_made_; }

 private:
  btVector3 to_world(int link, const Vec3& v) const { return m_bodyA->localDirToWorld(link, btVector3(v.x, v.y, v.z)); }

  int island_of(int link) const {
    const btMultiBodyLinkCollider* c = link < 0 ? m_bodyA->getBaseCollider() : m_bodyA->getLink(link).m_collider;
    return c ? c->getIslandTag() : -1;
  }

  // A row that keeps the relative angular velocity along `normal_world`
  // (the direction the violation grows in, unit) at most -excess / step
  // scaled: outside (excess > 0) it removes the velocity into the violation
  // (damping 1) and corrects the excess at the solver's ERP per step, at
  // most at max_correction_rad_s; inside (a speculative row, excess < 0:
  // the joint would cross within this step) it lets the joint close the
  // remaining gap and no more, so that it meets the limit instead of
  // passing it first. The impulse only pushes out (in [-max, 0]).
  void add_row(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data, const btContactSolverInfo& info,
               int index, const btVector3& normal_world, double excess_rad) {
    // Bullet's row keeps rel_vel <= -erp x pos_error / step.
    double pos_error = excess_rad;
    if (excess_rad < 0.0) pos_error = info.m_erp > 0.0 ? excess_rad / info.m_erp : 0.0;
    else if (info.m_erp > 0.0) pos_error = std::min(excess_rad, max_correction_rad_s * info.m_timeStep / info.m_erp);
    const btVector3 zero(0, 0, 0);
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    fillMultiBodyConstraint(row, data, nullptr, nullptr, normal_world, zero, zero, zero, pos_error, info,
                            -m_maxAppliedImpulse, 0.0, /*angConstraint=*/true, /*relaxation=*/1.0,
                            /*isFriction=*/false, /*desiredVelocity=*/0.0, /*cfmSlip=*/0.0, /*damping=*/1.0);
    row.m_orgConstraint = this;
    row.m_orgDofIndex = index;
    ++rows_made_;
  }

  JointLimit limit_;
  int rows_made_ = 0;
};

CharacterJointLimits::CharacterJointLimits(BulletCharacter& character, btMultiBodyDynamicsWorld& world,
                                           const HumanJointLimits& limits, double max_impulse_nms)
    : world_(world) {
  btMultiBody& body = character.multibody();
  if (body.getNumLinks() + 1 != human_body_count)
    throw std::invalid_argument("joint limits: the character has " + std::to_string(body.getNumLinks() + 1) +
                                " bodies, the human's limits are for " + std::to_string(human_body_count));
  if (!(max_impulse_nms > 0.0) || !std::isfinite(max_impulse_nms))
    throw std::invalid_argument("joint limits: max_impulse_nms must be positive and finite, got " +
                                std::to_string(max_impulse_nms));
  for (int b = 1; b < human_body_count; ++b) {
    constraints_.push_back(
        std::make_unique<JointLimitConstraint>(&body, b - 1, limits[static_cast<size_t>(b)], max_impulse_nms));
    constraints_.back()->finalizeMultiDof();
  }
}

CharacterJointLimits::~CharacterJointLimits() { set_enabled(false); }

void CharacterJointLimits::set_enabled(bool enabled) {
  if (enabled == enabled_) return;
  for (auto& c : constraints_) {
    if (enabled) world_.addMultiBodyConstraint(c.get());
    else world_.removeMultiBodyConstraint(c.get());
  }
  enabled_ = enabled;
}

double CharacterJointLimits::last_max_impulse_nms() const {
  double m = 0.0;
  if (!enabled_) return m;
  for (const auto& c : constraints_)
    for (int r = 0; r < c->getNumRows(); ++r) m = std::max(m, std::abs(c->getAppliedImpulse(r)));
  return m;
}

int CharacterJointLimits::last_row_count() const {
  int n = 0;
  if (enabled_)
    for (const auto& c : constraints_) n += c->rows_made();
  return n;
}

}  // namespace pdtrack
