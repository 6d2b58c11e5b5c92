// The contact plan's rules (tracker/contact_plan.hpp), each on its own: which
// feet stand (touching now, flat, the desired sole planted, still) and how a
// foot's planned load is held near what the ground delivered. The whole
// controller's tests (tests/test_contact_control.cpp) cannot see the
// desired-sole rule (a simulated foot that follows a lifted desired one
// leaves the ground by itself) nor the load ramp (a still pose's load is
// delivered whatever the plan asks), so they are checked here directly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "control/measurement.hpp"
#include "control/trajectory.hpp"
#include "dynamics/kinematics.hpp"
#include "math/rotation.hpp"
#include "pdtrack/human.hpp"
#include "pdtrack/tracked_motion.hpp"
#include "synthetic_motion.hpp"
#include "test_support.hpp"
#include "tracker/contact_model.hpp"
#include "dynamics/contact_inertia.hpp"
#include "tracker/contact_plan.hpp"
#include "pdtrack/bullet_character.hpp"
#include "pdtrack/physics_world.hpp"
#include "physics/character_colliders.hpp"
#include "physics/contact_points.hpp"

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

namespace pdtrack {
namespace {

std::shared_ptr<const TrackedMotion> standing_in_contact_mode() {
  return prepare_motion(test::still_motion(1.0), test::contact_options());
}

// The still pose's first frame as measured and as desired, and Bullet's
// points under the left sole's four corners (touching, on the fitted
// floor's normal); the right foot has none.
struct LeftSoleOnTheFloor {
  std::shared_ptr<const TrackedMotion> motion = standing_in_contact_mode();
  const Model& model = motion->simulated_model();
  const ContactModel& contacts = *motion->contact_model();
  Vec3 up = motion->floor().normal_world;
  State state = motion->trajectory().state(0);
  Measurement measured{model};
  std::vector<BodyPose> desired = std::vector<BodyPose>(static_cast<size_t>(model.body_count()));
  ContactPlan plan{model};
  ContactControl control;

  LeftSoleOnTheFloor() {
    std::fill(state.velocity.begin(), state.velocity.end(), 0.0);
    desire(0.0);
    measure_now();
  }
  // The desired pose: the measured one with its root raised by `lift_m`.
  void desire(double lift_m) {
    State s = state;
    s.root_position_world_m += lift_m * up;
    forward_kinematics(motion->trajectory_model(), s, desired);
  }
  // Measures `state` and puts the left sole's corners in the plan's points
  // (their normal tilted by `tilt_rad` about the world's x axis).
  void measure_now(double tilt_rad = 0.0, double distance_m = 0.0) {
    measure(model, state, VelocitySource::simulator, nullptr, 0.01, measured);
    plan.found = 0;
    for (const Vec3& corner : contacts.geometry[left_foot].sole_m) {
      ContactPoint& p = plan.points[static_cast<size_t>(plan.found++)];
      p.body = left_foot;
      p.kind = ContactKind::static_world;
      p.point_world_m = world_point(measured.poses[left_foot], corner);
      p.normal_world = quat_from_rotation_vector(Vec3(tilt_rad, 0.0, 0.0)) * up;
      p.distance_m = distance_m;
      p.friction = 0.8;
    }
  }
  int planned() {
    select_standing_soles(measured, desired, contacts.geometry, contacts.desired_geometry, control, plan);
    for (const PlannedContact& c : plan.active()) EXPECT_EQ(c.body, left_foot);
    return plan.planned_count;
  }
};

TEST(ContactPlan, AStandingSoleIsPlannedAtTheFourPointsWhereItTouches) {
  LeftSoleOnTheFloor f;
  ASSERT_EQ(f.planned(), 4);
  for (int k = 0; k < 4; ++k) {
    const PlannedContact& c = f.plan.planned[static_cast<size_t>(k)];
    EXPECT_EQ(c.point_world_m, f.plan.points[static_cast<size_t>(k)].point_world_m);
    EXPECT_NEAR(glm::dot(c.normal_world, f.up), 1.0, 1e-12);
    EXPECT_EQ(c.friction, 0.8);
    EXPECT_EQ(c.force_world_n, Vec3(0.0));
  }
}

// The desired sole must be planted too: its lowest corner within
// desired_contact_m (1 cm) of the surface. A foot that touches while the
// capture's is lifted (a step starting) is left to the root.
TEST(ContactPlan, ASoleWhoseDesiredSoleIsLiftedIsNotPlanned) {
  LeftSoleOnTheFloor f;
  f.desire(0.02);
  EXPECT_EQ(f.planned(), 0);
  f.desire(0.005);  // within the centimetre
  EXPECT_EQ(f.planned(), 4);
  f.desire(-0.02);  // the capture's sole below the floor is planted
  EXPECT_EQ(f.planned(), 4);
}

// Touching now means within touching_m (0.25 mm) of the surface, on a
// static object.
TEST(ContactPlan, OnlyPointsTouchingAStaticSurfaceNowArePlanned) {
  LeftSoleOnTheFloor f;
  f.measure_now(0.0, 2e-4);
  EXPECT_EQ(f.planned(), 4);
  f.measure_now(0.0, 3e-4);
  EXPECT_EQ(f.planned(), 0);
  f.measure_now();
  for (int k = 0; k < f.plan.found; ++k) f.plan.points[static_cast<size_t>(k)].kind = ContactKind::dynamic;
  EXPECT_EQ(f.planned(), 0);
}

// Flat: the sole within max_sole_tilt_deg (5) of the surface's normal.
TEST(ContactPlan, ASoleTiltedOnItsSurfaceIsNotPlanned) {
  LeftSoleOnTheFloor f;
  f.measure_now(glm::radians(4.0));
  EXPECT_EQ(f.planned(), 4);
  f.measure_now(glm::radians(8.0));
  EXPECT_EQ(f.planned(), 0);
  f.control.max_sole_tilt_deg = 10.0;
  EXPECT_EQ(f.planned(), 4);
}

// Still: the sole's centre slower than still_m_s (0.3 m/s), whether it
// slides or spins.
TEST(ContactPlan, ASlidingOrSpinningSoleIsNotPlanned) {
  LeftSoleOnTheFloor f;
  const int slide = 3;  // the root's linear velocity, world frame
  f.state.velocity[slide] = 0.25;
  f.measure_now();
  EXPECT_EQ(f.planned(), 4);
  f.state.velocity[slide] = 0.35;
  f.measure_now();
  EXPECT_EQ(f.planned(), 0);
  f.state.velocity[slide] = 0.0;
  f.state.velocity[Model::dof_offset(left_foot)] = 10.0;  // the ankle turning the sole, rad/s
  f.measure_now();
  EXPECT_EQ(f.planned(), 0);
}

// Each foot's planned normal load is at most what its contacts delivered in
// the last step plus load_ramp body weights; the forces keep their
// directions, and the foot under its limit is left alone.
TEST(ContactPlan, AFootsLoadRisesFromWhatTheGroundDeliveredByTheRampAtMost) {
  const std::shared_ptr<const TrackedMotion> motion = standing_in_contact_mode();
  ContactPlan plan(motion->simulated_model());
  ContactControl control;
  control.load_ramp = 0.5;
  const double weight_n = 700.0, step_s = 0.01;
  const Vec3 up(0.0, 1.0, 0.0);
  // Left: four points asking 250 N each, slightly sideways; delivered 100 N.
  // Right: two asking 150 N each; delivered nothing.
  plan.planned_count = 0;
  for (int k = 0; k < 4; ++k)
    plan.planned[static_cast<size_t>(plan.planned_count++)] = PlannedContact{left_foot, Vec3(0.0), up, 0.8, Vec3(10.0, 250.0, 0.0)};
  for (int k = 0; k < 2; ++k)
    plan.planned[static_cast<size_t>(plan.planned_count++)] = PlannedContact{right_foot, Vec3(0.0), up, 0.8, Vec3(0.0, 150.0, 0.0)};
  plan.found = 3;
  plan.points[0] = ContactPoint{left_foot, -1, ContactKind::static_world, Vec3(0.0), up, 0.0, 0.6, 0.0, 0.8};
  plan.points[1] = ContactPoint{left_foot, -1, ContactKind::static_world, Vec3(0.0), up, 0.0, 0.4, 0.0, 0.8};
  plan.points[2] = ContactPoint{left_foot, 3, ContactKind::self, Vec3(0.0), up, 0.0, 5.0, 0.0, 0.8};  // not the ground
  limit_to_delivered_load(control, weight_n, step_s, plan);
  const double allowed_left_n = 100.0 + 0.5 * weight_n;  // 450 of the 1000 asked
  for (int k = 0; k < 4; ++k) {
    const Vec3& f = plan.planned[static_cast<size_t>(k)].force_world_n;
    EXPECT_NEAR(f.y, allowed_left_n / 4, 1e-9);
    EXPECT_NEAR(f.x, 10.0 * allowed_left_n / 1000.0, 1e-9);
  }
  for (int k = 4; k < 6; ++k) EXPECT_EQ(plan.planned[static_cast<size_t>(k)].force_world_n, Vec3(0.0, 150.0, 0.0));
  EXPECT_NEAR(plan.last.total_force_n.y, allowed_left_n + 300.0, 1e-9);
  EXPECT_NEAR(plan.last.total_force_n.x, 4 * 10.0 * allowed_left_n / 1000.0, 1e-9);
}

// The cones hold only forces the ground cannot refuse. A foot pitched 1
// rad at the ankle, the knee bent 0.4 rad, planned at a toe corner: there
// a friction force along one of the pyramid's edges past 0.62 of the normal
// force would let the corner lift if the ground delivered nothing
// (n . A f < 0, A the point's inverse inertia), so that edge is cut back
// to where it no longer does (min_sink_fraction 0) and the root keeps the
// rest; friction the other way presses the corner down and is planned in
// full. (On the flat standing sole no corner lifts below 1.7.)
TEST(ContactPlan, ItsConesHoldOnlyForcesTheGroundCannotRefuse) {
  LeftSoleOnTheFloor f;
  f.state.rotation[left_foot] = f.state.rotation[left_foot] * quat_from_rotation_vector(Vec3(1.0, 0.0, 0.0));
  f.state.rotation[left_shank] = f.state.rotation[left_shank] * quat_from_rotation_vector(Vec3(0.4, 0.0, 0.0));
  measure(f.model, f.state, VelocitySource::simulator, nullptr, 0.01, f.plan.physical);
  const auto& corners = f.contacts.geometry[left_foot].sole_m;  // the toe's outer corner: farthest forward, then +x
  const auto toe = std::max_element(corners.begin(), corners.end(),
                                    [](const Vec3& a, const Vec3& b) { return a.z < b.z || (a.z == b.z && a.x < b.x); });
  const Vec3 n = f.up, point = world_point(f.plan.physical.poses[left_foot], *toe);
  f.plan.planned[0] = PlannedContact{left_foot, point, n, 0.8, Vec3(0.0)};
  f.plan.planned_count = 1;
  const ConeCut cut = unrefusable_cones(f.model, f.control, f.plan);
  ASSERT_EQ(cut.response_to_normal.size(), 1u);
  EXPECT_EQ(cut.min_sink_fraction, f.control.min_sink_fraction);
  ContactInertiaWorkspace inertia(f.model);
  ASSERT_TRUE(factor_contact_inertia(f.model, f.plan.physical.state, inertia));
  const Vec3 s = point_inverse_inertia(f.model, f.plan.physical.poses, inertia, left_foot, point) * n;
  EXPECT_LT(glm::length(cut.response_to_normal[0] - s), 1e-9 * glm::length(s));
  // The pyramid's edge axes (n = +z: the world's x and y); friction along `lifting` lifts the corner soonest.
  Vec3 lifting(0.0);
  for (const Vec3 u : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)})
    if (glm::dot(s, u) < glm::dot(s, lifting)) lifting = u;
  ASSERT_NEAR(glm::dot(n, Vec3(0, 0, 1)), 1.0, 1e-12);
  const double refusable_above = glm::dot(s, n) / -glm::dot(s, lifting);
  std::printf("A n = (%.2f %.2f %.2f) m/s^2 per N: friction past %.2f of the normal force lifts the corner\n", s.x, s.y,
              s.z, refusable_above);
  ASSERT_LT(refusable_above, 0.7);  // a real case: inside the 0.8 cone, below the 0.75 asked next
  const Vec3 root = f.plan.physical.poses[0].origin_world_m;
  auto plan_for = [&](const Vec3& wanted_n, const ConeCut& with) {
    const Vec3 moment = glm::cross(point - root, wanted_n);  // what the corner alone supplies exactly
    const DistributionResult r = distribute_root_wrench(f.plan.active(), root, moment, wanted_n, 1e-3, with, f.plan.distribution);
    return std::pair{f.plan.planned[0].force_world_n, r};
  };
  const Vec3 wanted = 600.0 * n + 0.75 * 600.0 * lifting;
  const auto [full, full_r] = plan_for(wanted, ConeCut{});
  EXPECT_LT(glm::length(full_r.residual_force_n), 2.0);
  EXPECT_LT(glm::dot(s, full), 0.0);  // the full pyramid plans a force the ground can refuse
  const auto [kept, kept_r] = plan_for(wanted, cut);
  std::printf("asked (%.0f %.0f %.0f) N; the full pyramid plans (%.0f %.0f %.0f), the cut one (%.0f %.0f %.0f), the root keeping %.0f N\n",
              wanted.x, wanted.y, wanted.z, full.x, full.y, full.z, kept.x, kept.y, kept.z, glm::length(kept_r.residual_force_n));
  EXPECT_GE(glm::dot(s, kept), -1e-9 * glm::length(s) * glm::length(kept));
  // Measured: (0, 396, 642) N, the root keeping 68 N of the friction refused.
  EXPECT_NEAR(glm::dot(kept, n), 642.0, 10.0);
  EXPECT_NEAR(glm::length(kept_r.residual_force_n), 68.0, 10.0);
  const Vec3 pressing = 600.0 * n - 0.75 * 600.0 * lifting;
  const auto [other, other_r] = plan_for(pressing, cut);
  EXPECT_LT(glm::length(other_r.residual_force_n), 2.0);  // planned in full
  EXPECT_LT(glm::length(other - pressing), 2.0);
  // A margin: pushed along any planned force the corner sinks at half its rate under a normal push, or more.
  f.control.min_sink_fraction = 0.5;
  const auto [margin, margin_r] = plan_for(wanted, unrefusable_cones(f.model, f.control, f.plan));
  EXPECT_GE(glm::dot(s, margin), 0.5 * glm::dot(s, n) * glm::dot(margin, n) * (1.0 - 1e-9));
  EXPECT_LT(glm::dot(s, margin), 0.6 * glm::dot(s, n) * glm::dot(margin, n));  // and no more cut than that
  f.control.min_sink_fraction = -1.0;  // off: the full pyramids
  EXPECT_TRUE(unrefusable_cones(f.model, f.control, f.plan).response_to_normal.empty());
}

// The contact points at the bodies' current poses are the ones Bullet's
// coming collision detection keeps: its refresh (refreshContactPoints)
// drops a point whose two ends have slid apart along the surface by more
// than the contact breaking threshold (4.4 mm for a foot), as a loaded toe
// creeping under its old anchor on the ground does, and a plan there asks
// a force from a point that is not in the step's contact set. A standing
// character moved sideways by 0, 3 and 6 mm between steps, and by 4 mm
// while sunk 2 mm (the slide is measured along the surface): read at the
// current poses, the points are exactly those Bullet's refresh then keeps.
TEST(ContactPlan, TheContactPointsNowAreThoseBulletsComingRefreshKeeps) {
  const std::shared_ptr<const TrackedMotion> motion = standing_in_contact_mode();
  const ContactModel& contact = *motion->contact_model();
  for (const auto [slide_m, sink_m] : {std::pair{0.0, 0.0}, {0.003, 0.0}, {0.004, 0.002}, {0.006, 0.0}}) {
    PhysicsWorld world(0.01, motion->options().gravity_world_m_s2);
    world.set_ground(ground_on(motion->floor()));
    BulletCharacter character(motion->simulated_model());
    character.add_to(world.bullet());
    CharacterColliders colliders(character, world.bullet(), contact.geometry, contact.self_collision,
                                 motion->options().contact);
    State s = motion->trajectory().state(0);
    std::fill(s.velocity.begin(), s.velocity.end(), 0.0);
    s.root_position_world_m -= 0.0005 * motion->floor().normal_world;  // the soles half a millimetre in
    character.set_state(s);
    world.step();
    State moved;
    character.read_state(moved);
    moved.root_position_world_m.x += slide_m;
    moved.root_position_world_m -= sink_m * motion->floor().normal_world;
    character.set_state(moved);
    std::vector<ContactPoint> now(64), kept(64);
    const int n_now = read_contact_points(world.bullet(), colliders, now, 0.01, ContactPointPose::current);
    btDispatcher* dispatcher = world.bullet().getDispatcher();
    for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
      btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
      manifold->refreshContactPoints(manifold->getBody0()->getWorldTransform(), manifold->getBody1()->getWorldTransform());
    }
    const int n_kept = read_contact_points(world.bullet(), colliders, kept, 0.01, ContactPointPose::as_detected);
    int on_feet = 0;
    for (int k = 0; k < n_kept; ++k) on_feet += kept[static_cast<size_t>(k)].body == left_foot || kept[static_cast<size_t>(k)].body == right_foot;
    std::printf("moved %.0f mm: %d points now, %d kept by Bullet's refresh (%d on the feet)\n", 1000 * slide_m, n_now,
                n_kept, on_feet);
    ASSERT_EQ(n_now, n_kept) << slide_m;
    for (int k = 0; k < n_now; ++k) {
      EXPECT_EQ(now[static_cast<size_t>(k)].body, kept[static_cast<size_t>(k)].body);
      EXPECT_LT(glm::length(now[static_cast<size_t>(k)].point_world_m - kept[static_cast<size_t>(k)].point_world_m), 1e-12);
      EXPECT_NEAR(now[static_cast<size_t>(k)].distance_m, kept[static_cast<size_t>(k)].distance_m, 1e-12);
    }
    if (slide_m < 0.005) EXPECT_GE(on_feet, 4);
    if (slide_m > 0.005) EXPECT_EQ(on_feet, 0);
  }
}

}  // namespace
}  // namespace pdtrack
