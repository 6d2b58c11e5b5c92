// Joint limits (model/joint_limits.hpp, physics/character_joint_limits.hpp,
// docs/recovery.md "Joint limits"): the ranges where anatomy puts them, a
// limp character on the ground held inside them by Bullet's solver, off
// while tracking, and nothing left in the world.
#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <vector>

#include "dynamics/mass_matrix.hpp"
#include "math/rotation.hpp"
#include "model/joint_limits.hpp"
#include "pdtrack/bullet_character.hpp"
#include "pdtrack/human.hpp"
#include "pdtrack/physics_world.hpp"
#include "pdtrack/tracker.hpp"
#include "synthetic_motion.hpp"
#include "test_support.hpp"

namespace pdtrack {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

// ---- The ranges, against the geometry of the standing pose ----

// The joint rotation that turns `body` (its parent at rest) by `angle_deg`
// about the world axis `axis`, in whichever sense takes the body vector
// `on_body` (a world direction at rest) towards `towards`: the anatomical
// motion named in words, found from the geometry alone (not from the
// table's sign conventions).
Quat anatomical(int body, const Vec3& axis, double angle_deg, const Vec3& on_body, const Vec3& towards) {
  const Skeleton k = default_skeleton(default_subject());
  const Quat parent = k.rest_world_from_body[static_cast<size_t>(human_body_parent(body))];
  const Quat child = k.rest_world_from_body[static_cast<size_t>(body)];
  Quat best;
  double best_dot = -1e9;
  for (double sign : {1.0, -1.0}) {
    const Quat turn = glm::angleAxis(sign * angle_deg * deg, glm::normalize(axis));
    const double d = glm::dot(turn * on_body, towards);
    if (d > best_dot) {
      best_dot = d;
      best = glm::conjugate(parent) * turn * child;
    }
  }
  return best;
}

struct Motion {
  const char* name;
  int body;
  Vec3 axis, on_body, towards;
  double inside_deg, outside_deg;  // a motion this far is inside the limit; that far, outside
};

const Vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);

TEST(JointLimits, EachRangeLiesWhereAnatomyPutsIt) {
  const Motion motions[] = {
      // Legs: a knee bends the foot backwards, never forwards (the backwards fold).
      {"right knee flexion", right_shank, X, -Z, -Y, 130, 150},
      {"left knee flexion", left_shank, X, -Z, -Y, 130, 150},
      {"right knee hyperextension", right_shank, X, -Z, Y, 3, 15},
      {"left knee hyperextension", left_shank, X, -Z, Y, 3, 15},
      {"right hip flexion", right_thigh, X, -Z, Y, 115, 135},
      {"right hip extension", right_thigh, X, -Z, -Y, 25, 40},
      {"right hip abduction", right_thigh, Y, -Z, X, 40, 55},
      {"right hip adduction", right_thigh, Y, -Z, -X, 20, 35},
      {"left hip abduction", left_thigh, Y, -Z, -X, 40, 55},
      {"left hip adduction", left_thigh, Y, -Z, X, 20, 35},
      {"right hip external rotation", right_thigh, Z, Y, X, 55, 70},
      {"right hip internal rotation", right_thigh, Z, Y, -X, 35, 50},
      {"left hip external rotation", left_thigh, Z, Y, -X, 55, 70},
      {"left hip internal rotation", left_thigh, Z, Y, X, 35, 50},
      {"right ankle dorsiflexion", right_foot, X, Y, Z, 15, 30},
      {"right ankle plantarflexion", right_foot, X, Y, -Z, 40, 55},
      {"right ankle inversion", right_foot, Y, -Z, -X, 30, 45},
      {"right ankle eversion", right_foot, Y, -Z, X, 20, 35},
      {"left ankle inversion", left_foot, Y, -Z, X, 30, 45},
      {"left ankle eversion", left_foot, Y, -Z, -X, 20, 35},
      // Arms.
      {"right elbow flexion", right_forearm, X, -Z, Y, 135, 155},
      {"right elbow hyperextension", right_forearm, X, -Z, -Y, 3, 15},
      {"left elbow hyperextension", left_forearm, X, -Z, -Y, 3, 15},
      {"right forearm supination", right_forearm, Z, Y, X, 80, 95},
      {"right forearm pronation", right_forearm, Z, Y, -X, 75, 90},
      {"left forearm supination", left_forearm, Z, Y, -X, 80, 95},
      {"left forearm pronation", left_forearm, Z, Y, X, 75, 90},
      {"right wrist palmar flexion", right_hand, Y, -Z, -X, 75, 90},
      {"right wrist dorsiflexion", right_hand, Y, -Z, X, 65, 80},
      {"left wrist palmar flexion", left_hand, Y, -Z, X, 75, 90},
      {"left wrist dorsiflexion", left_hand, Y, -Z, -X, 65, 80},
      {"right wrist radial deviation", right_hand, X, -Z, Y, 15, 30},
      {"right wrist ulnar deviation", right_hand, X, -Z, -Y, 40, 55},
      {"right shoulder flexion", right_upper_arm, X, -Z, Y, 120, 185},
      {"right shoulder extension", right_upper_arm, X, -Z, -Y, 45, 70},  // the cone's edge at 65 (published 50)
      {"right shoulder adduction", right_upper_arm, Y, -Z, -X, 35, 50},
      {"left shoulder adduction", left_upper_arm, Y, -Z, X, 35, 50},
      // Trunk, neck, clavicles.
      {"lumbar flexion", abdomen, X, Z, Y, 40, 50},
      {"lumbar extension", abdomen, X, Z, -Y, 12, 20},
      {"lumbar side bend right", abdomen, Y, Z, X, 12, 20},
      {"neck rotation", head, Z, Y, X, 75, 90},
      {"neck extension", head, X, Z, -Y, 40, 50},
      {"right clavicle elevation", right_clavicle, Y, X, Z, 35, 50},
      {"right clavicle depression", right_clavicle, Y, X, -Z, 5, 15},
      {"left clavicle elevation", left_clavicle, Y, -X, Z, 35, 50},
      {"left clavicle depression", left_clavicle, Y, -X, -Z, 5, 15},
  };
  const HumanJointLimits& limits = human_joint_limits();
  for (const Motion& m : motions) {
    const JointLimit& limit = limits[static_cast<size_t>(m.body)];
    if (std::getenv("PDTRACK_RECOVERY_VERBOSE")) {  // where the limit is along this motion (docs/recovery.md)
      double a = 0.0;
      while (a < 200.0 && limit_excess_rad(limit, anatomical(m.body, m.axis, a + 0.5, m.on_body, m.towards)) == 0.0) a += 0.5;
      std::printf("%-30s limit at %.1f degrees\n", m.name, a);
    }
    EXPECT_EQ(limit_excess_rad(limit, anatomical(m.body, m.axis, m.inside_deg, m.on_body, m.towards)), 0.0)
        << m.name << " " << m.inside_deg << " degrees is outside";
    EXPECT_GT(limit_excess_rad(limit, anatomical(m.body, m.axis, m.outside_deg, m.on_body, m.towards)), 0.0)
        << m.name << " " << m.outside_deg << " degrees is inside";
  }
  // What the shoulder's cone cannot express: its centre is 95 degrees from
  // the arm hanging down (flexed 65, abducted 70), and the ellipse through
  // the four extremes reaches past the arm straight up: abduction is not
  // limited below 200 degrees (docs/recovery.md says so).
  for (auto [body, towards] : {std::pair{right_upper_arm, X}, std::pair{left_upper_arm, -X}})
    EXPECT_EQ(limit_excess_rad(limits[static_cast<size_t>(body)], anatomical(body, Y, 199, -Z, towards)), 0.0);
  // The standing pose itself is inside every limit.
  const Skeleton k = default_skeleton(default_subject());
  for (int b = 1; b < human_body_count; ++b) {
    const Quat rest = glm::conjugate(k.rest_world_from_body[static_cast<size_t>(human_body_parent(b))]) *
                      k.rest_world_from_body[static_cast<size_t>(b)];
    EXPECT_EQ(limit_excess_rad(limits[static_cast<size_t>(b)], rest), 0.0) << human_body_name(b);
  }
}

// ---- A limp character on the ground ----

// The knee's hyperextension (rad, > 0 when the shank is turned forwards of
// the thigh's line, the backwards fold) from the world poses alone.
double knee_hyperextension_rad(const BodyPose& thigh, const BodyPose& shank) {
  const Vec3 thigh_axis = rotated_unit_z(thigh.world_from_body), shank_axis = rotated_unit_z(shank.world_from_body);
  const Vec3 right = thigh.world_from_body * Vec3(1, 0, 0);  // the knee's hinge axis at rest
  // Flexion takes the shank's axis about -right (foot backwards): the signed angle about +right is hyperextension.
  return std::atan2(glm::dot(glm::cross(thigh_axis, shank_axis), right), glm::dot(thigh_axis, shank_axis));
}

struct LimpRun {
  double worst_rad = 0.0;  // the largest limit excess of any joint at any tick
  int worst_body = -1;
  double worst_knee_hyperextension_rad = -10.0;
  double max_impulse_nms = 0.0;
  double worst_lying_rad = 0.0;      // from 2 s on: lying still
  int ticks_over_0_1_rad = 0;        // ticks with some joint more than 0.1 rad outside
  double max_joint_speed_rad_s = 0.0;
  int ticks_with_limits_on = 0;
  int max_constraints_in_world = 0;
  TrackerStatus status;
  std::vector<BodyPose> final_poses;
};

struct Limp {
  bool limits = true;
  double impulse_ns = 150.0;
  Vec3 direction = Vec3(0.0, -1.0, 0.0);
  double duration_s = 5.0;
};

// Killed and pushed at the thorax at 0.3 s on the still clip's floor: it
// falls limp and lies there.
LimpRun run_limp(const Limp& sc) {
  TrackedMotionOptions options = test::contact_options();
  auto prepared = prepare_motion(test::still_motion(sc.duration_s + 1.0), options);
  PhysicsWorld world;
  world.set_ground(ground_on(prepared->floor()));
  TrackerSettings settings;
  settings.recovery.joint_limits = sc.limits;
  LimpRun out;
  {
    Tracker tracker(world, prepared, settings);
    std::vector<BodyPose> poses(18);
    const HumanJointLimits& limits = human_joint_limits();
    State s;
    const int ticks = static_cast<int>(std::lround(sc.duration_s * 100.0));
    for (int k = 0; k < ticks; ++k) {
      if (k == 30) {
        tracker.kill();
        tracker.read_poses(poses);
        tracker.push(thorax, sc.impulse_ns * sc.direction, world_point(poses[thorax], Vec3(0.0, 0.0, 0.1)));
      }
      world.step();
      out.max_constraints_in_world = std::max(out.max_constraints_in_world, world.bullet().getNumMultiBodyConstraints());
      if (tracker.status().joint_limits_on) ++out.ticks_with_limits_on;
      out.max_impulse_nms = std::max(out.max_impulse_nms, tracker.status().joint_limit_impulse_nms);
      tracker.character().read_state(s);
      double tick_worst = 0.0;
      for (int b = 1; b < 18; ++b) {
        const double e = limit_excess_rad(limits[static_cast<size_t>(b)], s.rotation[static_cast<size_t>(b)]);
        tick_worst = std::max(tick_worst, e);
        if (e > out.worst_rad) {
          out.worst_rad = e;
          out.worst_body = b;
        }
        const size_t o = static_cast<size_t>(Model::dof_offset(b));
        out.max_joint_speed_rad_s =
            std::max(out.max_joint_speed_rad_s, glm::length(Vec3(s.velocity[o], s.velocity[o + 1], s.velocity[o + 2])));
      }
      if (k >= 200) out.worst_lying_rad = std::max(out.worst_lying_rad, tick_worst);
      if (tick_worst > 0.1) ++out.ticks_over_0_1_rad;
      tracker.read_poses(poses);
      for (auto [thigh, shank] : {std::pair{left_thigh, left_shank}, std::pair{right_thigh, right_shank}})
        out.worst_knee_hyperextension_rad =
            std::max(out.worst_knee_hyperextension_rad, knee_hyperextension_rad(poses[thigh], poses[shank]));
    }
    out.status = tracker.status();
    out.final_poses.resize(18);
    tracker.read_poses(out.final_poses);
  }
  // The tracker gone: no constraint of its character is left in the world.
  EXPECT_EQ(world.bullet().getNumMultiBodyConstraints(), 0);
  if (std::getenv("PDTRACK_RECOVERY_VERBOSE"))
    std::printf("limits %d: worst %.4f rad at %s, lying %.4f, ticks > 0.1 rad %d, knee hyperextension %.4f rad, max impulse %.3f N m s, "
                "max joint speed %.1f rad/s, pelvis z %.3f\n",
                sc.limits, out.worst_rad, out.worst_body >= 0 ? std::string(human_body_name(out.worst_body)).c_str() : "-",
                out.worst_lying_rad, out.ticks_over_0_1_rad, out.worst_knee_hyperextension_rad, out.max_impulse_nms,
                out.max_joint_speed_rad_s, out.final_poses[0].origin_world_m.z);
  return out;
}

// Measured (docs/recovery.md, "Joint limits"), pushed from the front, from
// behind and from the side (PDTRACK_RECOVERY_VERBOSE=1): lying (from 2 s
// on) the worst joint is 0.011, 0.038 and 0.046 rad outside its limit;
// during the fall's impacts distal joints (hands, feet) are driven out for
// a few ticks (10, 69 and 29 ticks with some joint more than 0.1 rad out,
// of 500; the worst 0.19, 0.38, 0.31 rad); the knees at most 0.027 rad
// past their 5 degrees of hyperextension. Without the limits: lying 1.50
// rad out, 461 ticks beyond 0.1 rad, knees folded back 1.24 rad.
TEST(JointLimits, HoldWhileLimpOnTheGround) {
  for (const Vec3 direction : {Vec3(0.0, -1.0, 0.0), Vec3(0.0, 1.0, 0.0), Vec3(1.0, 0.3, 0.0)}) {
    Limp sc;
    sc.direction = glm::normalize(direction);
    const LimpRun with = run_limp(sc);
    EXPECT_EQ(with.status.state, RecoveryState::dead);
    EXPECT_EQ(with.status.divergence_events, 0) << with.status.last_event;
    EXPECT_GT(with.ticks_with_limits_on, 460);
    EXPECT_EQ(with.max_constraints_in_world, 17);
    // Without the rows' warm start (character_joint_limits.cpp): 0.40 (an elbow) and 1.02 rad (an ankle).
    EXPECT_LT(with.worst_lying_rad, 0.06) << human_body_name(with.worst_body);
    EXPECT_LT(with.ticks_over_0_1_rad, 90);
    EXPECT_LT(with.worst_knee_hyperextension_rad, 5 * deg + 0.045);  // never folds backwards (without: 1.24 rad)
    EXPECT_GT(with.max_impulse_nms, 0.0);
    EXPECT_LT(with.max_impulse_nms, 50.0);  // the cap (tracker.cpp) is never what holds it
  }
}

TEST(JointLimits, WithoutThemTheLimpCharacterLeavesTheRanges) {
  Limp sc;
  sc.limits = false;
  sc.direction = Vec3(0.0, 1.0, 0.0);  // from behind: it falls forwards, the knees fold back
  const LimpRun without = run_limp(sc);
  EXPECT_EQ(without.ticks_with_limits_on, 0);
  EXPECT_EQ(without.max_constraints_in_world, 0);
  EXPECT_GT(without.worst_lying_rad, 1.0);
  EXPECT_GT(without.ticks_over_0_1_rad, 400);
  EXPECT_GT(without.worst_knee_hyperextension_rad, 0.5);
}

TEST(JointLimits, LimpRerunsAreBitIdentical) {
  Limp sc;
  sc.duration_s = 3.0;
  const LimpRun a = run_limp(sc), b = run_limp(sc);
  for (size_t i = 0; i < a.final_poses.size(); ++i)
    EXPECT_EQ(std::memcmp(&a.final_poses[i], &b.final_poses[i], sizeof(BodyPose)), 0) << i;
  EXPECT_EQ(a.worst_rad, b.worst_rad);
}

// Tracking: the limits are never in the solver, and a run is bit-identical
// with the feature on or off (a push under the full root: it stays tracking).
TEST(JointLimits, AreOffWhileTracking) {
  std::vector<BodyPose> final_poses[2];
  for (int on = 0; on < 2; ++on) {
    auto prepared = prepare_motion(test::still_motion(3.0), test::contact_options());
    PhysicsWorld world;
    world.set_ground(ground_on(prepared->floor()));
    TrackerSettings settings;
    settings.recovery.joint_limits = on == 1;
    Tracker tracker(world, prepared, settings);
    std::vector<BodyPose> poses(18);
    for (int k = 0; k < 200; ++k) {
      if (k == 50) {
        tracker.read_poses(poses);
        tracker.push(thorax, Vec3(0.0, -100.0, 0.0), world_point(poses[thorax], Vec3(0.0, 0.0, 0.1)));
      }
      world.step();
      ASSERT_EQ(tracker.state(), RecoveryState::tracking);
      ASSERT_FALSE(tracker.status().joint_limits_on);
      ASSERT_EQ(world.bullet().getNumMultiBodyConstraints(), 0);
    }
    final_poses[on].resize(18);
    tracker.read_poses(final_poses[on]);
  }
  for (size_t i = 0; i < 18; ++i)
    EXPECT_EQ(std::memcmp(&final_poses[0][i], &final_poses[1][i], sizeof(BodyPose)), 0) << i;
}

// The default motion's first frame (a fighting stance) held still, in
// contact mode, killed at once: it falls limp and lies there for `seconds`
// (bench/bench_recovery.cpp's dead case, where the guard once caught a
// forearm at 2.6e4 rad/s at tick 71).
TrackerStatus lie_dead(bool limits, double seconds, Ground::Shape shape = Ground::Shape::plane,
                       double max_angular_speed_rad_s = TrackerSettings{}.max_angular_speed_rad_s,
                       double ragdoll_angular_speed_rad_s = RecoverySettings{}.max_angular_speed_rad_s) {
  RetargetedMotion motion = load_motion(default_motion_file());
  motion.frames.resize(static_cast<size_t>(std::lround((seconds + 1.0) * 100.0)), motion.frames.front());
  for (State& f : motion.frames) f = motion.frames.front();
  TrackedMotionOptions o = test::contact_options();
  auto prepared = prepare_motion(motion, o);
  PhysicsWorld world;
  Ground ground = ground_on(prepared->floor());
  ground.shape = shape;
  world.set_ground(ground);
  TrackerSettings s;
  s.loop = true;
  s.recovery.joint_limits = limits;
  s.max_angular_speed_rad_s = max_angular_speed_rad_s;
  s.recovery.max_angular_speed_rad_s = ragdoll_angular_speed_rad_s;
  Tracker tracker(world, prepared, s);
  tracker.force_state(RecoveryState::dead);
  const int ticks = static_cast<int>(std::lround(seconds * 100.0));
  for (int k = 0; k < ticks; ++k) {
    world.step();
    if (std::getenv("PDTRACK_RECOVERY_VERBOSE") && tracker.status().divergence_events > 0 &&
        tracker.status().last_event_tick == tracker.status().ticks)
      std::printf("tick %lld: %s\n", tracker.status().ticks, tracker.status().last_event.c_str());
  }
  EXPECT_EQ(tracker.state(), RecoveryState::dead);
  return tracker.status();
}

// The divergence the bench found (docs/recovery.md): on the box ground, a
// limp arm's hand hits the ground (a 2 cm deep GJK/EPA contact, 17 N s in
// one step: the forearm at 28 rad/s), and the arm, free to whirl at its
// unlimited joints, gains energy under Bullet's explicit step until the
// guard catches the forearm at 4.7e4 rad/s (tick 70; again every 70 ticks
// after each reset). The same with no limp damping at all (the torques are
// not the cause). With the joint limits it does not happen, on either ground.
TEST(DeadState, LiesForSecondsWithoutDivergence) {
  for (const Ground::Shape shape : {Ground::Shape::plane, Ground::Shape::box}) {
    const TrackerStatus s = lie_dead(true, 5.0, shape);
    EXPECT_EQ(s.divergence_events, 0) << "box " << (shape == Ground::Shape::box) << ": " << s.last_event;
  }
  // The bench's divergence, reproduced without the joint limits and without
  // either angular speed limit (the tracking one and the ragdoll one); each
  // of the three holds it now: with the speed limits alone, 0; with the
  // tracking limit alone (157 rad/s), 0 too.
  const TrackerStatus without = lie_dead(false, 1.0, Ground::Shape::box, 0.0, 0.0);
  EXPECT_GT(without.divergence_events, 0);
  EXPECT_EQ(lie_dead(false, 1.0, Ground::Shape::box).divergence_events, 0);
  EXPECT_EQ(lie_dead(false, 1.0, Ground::Shape::box, TrackerSettings{}.max_angular_speed_rad_s, 0.0).divergence_events, 0);
  EXPECT_EQ(lie_dead(false, 1.0, Ground::Shape::box, 0.0).divergence_events, 0);
}

}  // namespace
}  // namespace pdtrack


namespace pdtrack {
namespace {
// The swing's gradient is the rate of its excess: df/dt = g . omega_rel
// (in the centre frame), checked by finite differences at random rotations.
TEST(JointLimits, TheSwingGradientIsTheRateOfTheExcess) {
  const HumanJointLimits& limits = human_joint_limits();
  unsigned seed = 12345;
  auto uniform = [&] { seed = seed * 1103515245u + 12345u; return ((seed >> 8) & 0xffff) / 65535.0 * 2.0 - 1.0; };
  int checked = 0;
  for (int b = 1; b < human_body_count; ++b) {
    const JointLimit& limit = limits[static_cast<size_t>(b)];
    for (int trial = 0; trial < 50; ++trial) {
      const Quat q = limit.parent_from_centre * quat_from_rotation_vector(2.0 * Vec3(uniform(), uniform(), uniform()));
      const Vec3 omega_body(uniform(), uniform(), uniform());
      const LimitViolation v = limit_violation(limit, q);
      if (glm::length(v.swing_gradient_centre) == 0.0) continue;
      const double h = 1e-6;
      const double f1 = limit_violation(limit, q * quat_from_rotation_vector(h * omega_body)).swing_rad;
      const double f0 = limit_violation(limit, q * quat_from_rotation_vector(-h * omega_body)).swing_rad;
      const Quat centre_from_body = glm::conjugate(limit.parent_from_centre) * q;
      const double predicted = glm::dot(v.swing_gradient_centre, centre_from_body * omega_body);
      EXPECT_NEAR((f1 - f0) / (2 * h), predicted, 1e-5 * (1.0 + std::abs(predicted))) << human_body_name(b) << " " << trial;
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
  // The twist's gradient (body frame): beyond either end of the range, swung.
  int twists = 0;
  for (int b = 1; b < human_body_count; ++b) {
    const JointLimit& limit = limits[static_cast<size_t>(b)];
    for (int trial = 0; trial < 20; ++trial) {
      const double tau = trial % 2 ? limit.twist_max_rad + 0.2 : limit.twist_min_rad - 0.2;
      const Quat q = limit.parent_from_centre * quat_from_rotation_vector(0.5 * Vec3(uniform(), uniform(), 0.0)) *
                     glm::angleAxis(tau, Vec3(0, 0, 1));
      const LimitViolation v = limit_violation(limit, q);
      ASSERT_NE(v.twist_over_rad, 0.0) << human_body_name(b);
      const Vec3 omega_body(uniform(), uniform(), uniform());
      const double h = 1e-4;
      const double rate = (limit_violation(limit, q * quat_from_rotation_vector(h * omega_body)).twist_rad -
                           limit_violation(limit, q * quat_from_rotation_vector(-h * omega_body)).twist_rad) / (2 * h);
      EXPECT_NEAR(rate, glm::dot(v.twist_gradient_body, omega_body), 1e-5) << human_body_name(b);
      // and it is not +z alone: the swing couples in
      twists += std::abs(rate - omega_body.z) > 1e-3;
    }
  }
  EXPECT_GT(twists, 100);
}
}  // namespace
}  // namespace pdtrack

namespace pdtrack {
namespace {
// In the air (no ground: only gravity, the limits and the limp damping set
// to 0 act), the limbs thrown into their limits: the mechanical energy never
// grows. The limits' rows only push out of a violation; their position
// correction (the solver's ERP, at most 1 rad/s) is the one part that can
// add energy, and it is measured here.
TEST(JointLimits, InjectNoEnergy) {
  auto prepared = prepare_motion(test::still_motion(3.0), test::contact_options());
  PhysicsWorld world;
  TrackerSettings settings;
  settings.recovery.dead_damping_per_s = 0.0;
  // Hands thrown at about 5 m/s. Three times harder (a hand at 16 m/s)
  // the limp body's energy grows without any limit or torque: Bullet's
  // explicit step gains energy at joint speeds of 50 rad/s and more
  // (docs/recovery.md, the dead state's divergence).
  const double push_scale = 0.3;
  Tracker tracker(world, prepared, settings);
  tracker.kill();
  const Model& model = tracker.simulated_model();
  MassMatrixWorkspace mw(model);
  std::vector<double> H(static_cast<size_t>(model.dof() * model.dof()));
  std::vector<BodyPose> poses(18);
  State s;
  auto energy = [&] {
    tracker.character().read_state(s);
    tracker.read_poses(poses);
    mass_matrix(model, s, mw, H);
    double kinetic = 0.0;
    const size_t n = static_cast<size_t>(model.dof());
    for (size_t r = 0; r < n; ++r)
      for (size_t c = 0; c < n; ++c) kinetic += 0.5 * s.velocity[r] * H[r * n + c] * s.velocity[c];
    double potential = 0.0;
    for (int b = 0; b < 18; ++b) {
      const Vec3 com = world_point(poses[static_cast<size_t>(b)], model.body(b).com_m);
      potential -= model.body(b).mass_kg * glm::dot(model.gravity_world(), com);
    }
    return kinetic + potential;
  };
  double e0 = 0.0, most_above = -1e9, kinetic_scale = 0.0;
  int rows = 0;
  for (int k = 0; k < 150; ++k) {
    if (k == 2) {  // the limbs thrown: hands and feet, sideways and back, over 0.05 s
      tracker.read_poses(poses);
      tracker.push(right_hand, push_scale * Vec3(8.0, -4.0, 3.0), poses[right_hand].origin_world_m, 0.05);
      tracker.push(left_hand, push_scale * Vec3(-6.0, 5.0, 2.0), poses[left_hand].origin_world_m, 0.05);
      tracker.push(right_foot, push_scale * Vec3(3.0, 9.0, 0.0), poses[right_foot].origin_world_m, 0.05);
      tracker.push(head, push_scale * Vec3(0.0, -6.0, 0.0), poses[head].origin_world_m, 0.05);
    }
    world.step();
    if (k == 8) e0 = energy();  // the pushes are over
    if (k > 8) {
      const double e = energy();
      most_above = std::max(most_above, e - e0);
      rows += tracker.status().joint_limit_impulse_nms > 0.0;
    }
    if (k == 8) {
      double ke = 0.0;
      const size_t n = static_cast<size_t>(model.dof());
      for (size_t r = 6; r < n; ++r) ke += s.velocity[r] * s.velocity[r];
      kinetic_scale = ke;
    }
  }
  if (std::getenv("PDTRACK_RECOVERY_VERBOSE"))
    std::printf("energy: most above the start %.4f J, ticks with limit impulses %d, joint speed^2 sum at start %.1f\n",
                most_above, rows, kinetic_scale);
  EXPECT_GT(rows, 70);  // the limits worked (measured: 141 ticks of 141)
  EXPECT_LT(most_above, 0.0);  // measured: the energy at most 0.87 J below its start (0.50 J without limits)
}
}  // namespace
}  // namespace pdtrack
