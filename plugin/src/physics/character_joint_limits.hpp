#pragma once
// A BulletCharacter's joint limits as rows of Bullet's multibody constraint
// solver (docs/recovery.md, "Joint limits"): one constraint per spherical
// joint, holding it inside its swing cone and twist range of
// model/joint_limits.hpp. The solver sees them together with the contacts,
// so a limit can carry what the ground pushes into a joint (a torque the
// controller's inverse dynamics never knew of: limits applied as
// accelerations through it did not hold, 2.96 rad of violation under ground
// loads). Made by a Tracker in contact mode; enabled only while the
// character is not tracking (Tracker, RecoverySettings::joint_limits).
//
// Why not Bullet's btMultiBodySphericalJointLimit: it measures the joint's
// rotation from its zero rotation, with a span symmetric about it for each
// of its two swing Euler angles and its twist. Our joints' zero rotation is
// not the anatomical neutral (the hip's is the thigh pointing up: the rest
// pose turns it 180 degrees about x), and no human range is symmetric (the
// knee: 0 to 140 degrees of flexion); and its rows lie along the link's own
// axes, while the rate of an elliptical cone's excess has a part along the
// swing's direction too (a narrow cone is left sideways). This class keeps
// its solver semantics (a unilateral angular row per violated limit, built
// each step with fillMultiBodyConstraint: no impulse that pulls into the
// limit, the approach velocity removed, the error corrected at the solver's
// ERP per step, the impulse capped) with an elliptical cone about any
// centre, an asymmetric twist range, rows along the exact gradients, and
// speculative rows (made when the joint would cross within the step).
#include <memory>
#include <vector>

#include "model/joint_limits.hpp"

class btMultiBodyDynamicsWorld;

namespace pdtrack {

class BulletCharacter;
class JointLimitConstraint;

class CharacterJointLimits {
 public:
  // One constraint per joint of the character's multibody (an 18-body
  // human's: std::invalid_argument otherwise), made disabled (not in the
  // world). `max_impulse_nms`: the largest angular impulse one row may
  // apply in one step (N m s), > 0.
  CharacterJointLimits(BulletCharacter& character, btMultiBodyDynamicsWorld& world, const HumanJointLimits& limits,
                       double max_impulse_nms);
  ~CharacterJointLimits();  // out of the world: no constraint outlives this in a game's world
  CharacterJointLimits(const CharacterJointLimits&) = delete;
  CharacterJointLimits& operator=(const CharacterJointLimits&) = delete;

  // In the world (solved at the next step) or out of it (the world exactly
  // as without them). Cheap when nothing changes.
  void set_enabled(bool enabled);
  bool enabled() const { return enabled_; }
  // Before each step, after the character's torques: last step's limit
  // impulses applied again as joint torques (the rows' warm start,
  // character_joint_limits.cpp); `placed`: the character was teleported
  // this tick, start the rows from zero.
  void apply_warm_start(double step_s, bool placed);
  // The largest impulse magnitude any row applied in the last step (N m s).
  double last_max_impulse_nms() const;

 private:
  btMultiBodyDynamicsWorld& world_;
  std::vector<std::unique_ptr<JointLimitConstraint>> constraints_;
  bool enabled_ = false;
};

}  // namespace pdtrack
