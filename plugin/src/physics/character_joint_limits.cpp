#include "physics/character_joint_limits.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <array>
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
    for (int r = 0; r < m_numRows; ++r) {
      made_[static_cast<size_t>(r)] = false;
      internalSetAppliedImpulse(r, 0.0);
    }
    const btScalar* w = m_bodyA->getJointVelMultiDof(m_linkA);  // omega relative, body frame (after this step's forces)
    const Vec3 omega_body(w[0], w[1], w[2]);
    const std::array<RowAxis, 2> axes = row_axes();
    for (size_t r = 0; r < 2; ++r) {
      if (!axes[r].valid) continue;
      const double rate = glm::dot(axes[r].normal_body, omega_body);  // d excess / dt
      // Violated, or would be by the end of this step, or warm-started (its torque is taken back here if unneeded).
      if (axes[r].excess > 0.0 || axes[r].excess + info.m_timeStep * rate > 0.0 || warm_[r] != 0.0)
        add_row(rows, data, info, static_cast<int>(r), axes[r].normal_body, axes[r].excess);
    }
  }

  void debugDraw(btIDebugDraw*) override {}

  // Warm start, before the step: last step's impulse of each row (scaled
  // by Bullet's articulated warm-starting factor) applied as a joint torque
  // along that row's axis. A limp limb pressed into its limit by the body
  // lying on it is a resting load, and Bullet starts every non-contact row
  // from zero (without SOLVER_USE_ARTICULATED_WARMSTARTING, which would
  // change every contact in the world too): from zero, the 10 iterations,
  // which visit these rows before the contacts, left the elbow creeping
  // 0.4 rad and the ankle 1 rad out of range while lying (measured). A
  // torque before the step changes the velocities the rows see exactly as
  // a warm-start impulse would (M^-1 J^T lambda); the row's bounds are
  // shifted by it (add_row), so the sum stays in [-max, 0] and the solver
  // can take it all back.
  // The torque lies along the axis that this step's row will have (the
  // joint's position does not change before the solve), and that row is
  // made whatever the joint's rate, so the solver can always take it back.
  void apply_warm_start(double step_s, double factor) {
    const std::array<RowAxis, 2> axes = row_axes();
    for (size_t r = 0; r < 2; ++r) {
      const double total = made_[r] ? getAppliedImpulse(static_cast<int>(r)) + warm_[r] : 0.0;
      // Only a row whose joint is outside its limit now (a resting load): a
      // joint that is inside and only approaching gets its row from zero.
      const bool violated = axes[r].valid && axes[r].excess > 0.0;
      warm_[r] = violated ? std::clamp(factor * total, -m_maxAppliedImpulse, 0.0) : 0.0;
      if (warm_[r] == 0.0) continue;
      for (int d = 0; d < 3; ++d)
        m_bodyA->addJointTorqueMultiDof(m_linkA, d, warm_[r] / step_s * axes[r].normal_body[d]);
    }
  }
  void forget_warm_start() { warm_ = {}, made_ = {}; }
  // The row's whole impulse in the last step (N m s, <= 0): the warm start's and the solver's.
  double last_impulse(int r) {  // not const: Bullet's getAppliedImpulse is not
    return made_[static_cast<size_t>(r)] ? getAppliedImpulse(r) + warm_[static_cast<size_t>(r)] : 0.0;
  }

 private:
  // A row's axis (body frame, unit: the direction its excess grows in) and
  // its excess along it (rad), from the joint's position alone.
  struct RowAxis {
    bool valid = false;
    Vec3 normal_body{0.0};
    double excess = 0.0;
  };

  std::array<RowAxis, 2> row_axes() const {
    const btScalar* p = m_bodyA->getJointPosMultiDof(m_linkA);  // parent_from_body, x y z w (bullet_character.cpp)
    const Quat q = glm::normalize(Quat(p[3], p[0], p[1], p[2]));
    const LimitViolation v = limit_violation(limit_, q);
    std::array<RowAxis, 2> axes;
    // Swing: df/dt = g . omega_rel (model/joint_limits.hpp); the row along g / |g| keeps f / |g|.
    if (const double g = glm::length(v.swing_gradient_centre); g > 0.0) {
      const Vec3 g_body = glm::conjugate(glm::conjugate(limit_.parent_from_centre) * q) * v.swing_gradient_centre;
      axes[0] = {true, g_body / g, v.swing_rad / g};
    }
    // Twist: dtau/dt = g_t . omega_body; the row along +-g_t / |g_t| (the way the twist leaves its range).
    if (const double gt = glm::length(v.twist_gradient_body); gt > 0.0)
      axes[1] = {true, v.twist_side * v.twist_gradient_body / gt, v.twist_excess_rad / gt};
    return axes;
  }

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
               int index, const Vec3& normal_body, double excess_rad) {
    const size_t r = static_cast<size_t>(index);
    const double warm = warm_[r];  // already applied as a torque (apply_warm_start)
    // Bullet's row keeps rel_vel <= -erp x pos_error / step.
    double pos_error = excess_rad;
    if (excess_rad < 0.0) pos_error = info.m_erp > 0.0 ? excess_rad / info.m_erp : 0.0;
    else if (info.m_erp > 0.0) pos_error = std::min(excess_rad, max_correction_rad_s * info.m_timeStep / info.m_erp);
    const btVector3 zero(0, 0, 0);
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    fillMultiBodyConstraint(row, data, nullptr, nullptr, to_world(m_linkA, normal_body), zero, zero, zero, pos_error,
                            info, -m_maxAppliedImpulse - warm, -warm, /*angConstraint=*/true, /*relaxation=*/1.0,
                            /*isFriction=*/false, /*desiredVelocity=*/0.0, /*cfmSlip=*/0.0, /*damping=*/1.0);
    row.m_orgConstraint = this;
    row.m_orgDofIndex = index;
    made_[r] = true;
  }

  JointLimit limit_;
  // Per row (swing, twist): made in the last step, the warm start applied now.
  std::array<bool, 2> made_{};
  std::array<double, 2> warm_{};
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
    c->forget_warm_start();
    if (enabled) world_.addMultiBodyConstraint(c.get());
    else world_.removeMultiBodyConstraint(c.get());
  }
  enabled_ = enabled;
}

double CharacterJointLimits::last_max_impulse_nms() const {
  double m = 0.0;
  if (!enabled_) return m;
  for (const auto& c : constraints_)
    for (int r = 0; r < c->getNumRows(); ++r) m = std::max(m, std::abs(c->last_impulse(r)));
  return m;
}

void CharacterJointLimits::apply_warm_start(double step_s, bool placed) {
  if (!enabled_) return;
  const double factor = world_.getSolverInfo().m_articulatedWarmstartingFactor;
  for (auto& c : constraints_) {
    if (placed) c->forget_warm_start();  // teleported: last step's loads say nothing
    else c->apply_warm_start(step_s, factor);
  }
}

}  // namespace pdtrack
