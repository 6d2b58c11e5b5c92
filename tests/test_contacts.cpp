// Contact mode: the character's collision shapes, its self-collision filter,
// the floor fitted to its clip, and tracking on the ground with props and
// projectiles (docs/contacts.md).
#include <gtest/gtest.h>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <algorithm>
#include <cmath>

#include "control/trajectory.hpp"
#include "dynamics/kinematics.hpp"
#include "math/rotation.hpp"
#include "model/collision_geometry.hpp"
#include "physics/link_collider.hpp"
#include "pdtrack/human.hpp"
#include "pdtrack/tracker.hpp"
#include "synthetic_motion.hpp"
#include "test_support.hpp"
#include "tracker/contact_model.hpp"

namespace pdtrack {
namespace {

// The deepest penetration of the character into static objects, and the
// self contacts between bodies `a` and `b`, after the last step.
struct ContactSummary {
  double ground_depth_m = 0.0;
  int ground_points = 0, self_points = 0, dynamic_points = 0;
};
ContactSummary summarise(const Tracker& tracker) {
  std::vector<ContactPoint> points(512);
  const int n = std::min<int>(tracker.contact_points(points), 512);
  ContactSummary s;
  for (int k = 0; k < n; ++k) {
    const ContactPoint& p = points[static_cast<size_t>(k)];
    if (p.kind == ContactKind::static_world) {
      s.ground_depth_m = std::max(s.ground_depth_m, p.depth_m);
      ++s.ground_points;
    } else if (p.kind == ContactKind::self) {
      ++s.self_points;
    } else {
      ++s.dynamic_points;
    }
  }
  return s;
}

// The lowest point of the character's colliders above its clip's floor
// (negative: inside it), from the collision geometry's support function and
// the bodies' poses: it does not need Bullet to have made a manifold.
double lowest_point_above_ground_m(const Tracker& tracker, const TrackedMotion& prepared) {
  const std::vector<CollisionGeometry>& geometry = prepared.contact_model()->geometry;
  const FloorFit floor = prepared.floor();
  std::vector<BodyPose> poses(geometry.size());
  tracker.read_poses(poses);
  double lowest = 1e9;
  for (size_t b = 0; b < geometry.size(); ++b) {
    const Vec3 down_body = glm::inverse(poses[b].world_from_body) * -floor.normal_world;
    const Vec3 p = world_point(poses[b], geometry[b].support(down_body));
    lowest = std::min(lowest, glm::dot(floor.normal_world, p) - floor.offset_m);
  }
  return lowest;
}

// The largest joint-space distance of the simulated pose from the desired one.
double worst_joint_error_rad(Tracker& tracker) {
  State s;
  tracker.character().read_state(s);
  const State& d = tracker.trajectory().state(tracker.frame());
  double worst = 0;
  for (size_t i = 1; i < s.rotation.size(); ++i) worst = std::max(worst, angle_between_rad(s.rotation[i], d.rotation[i]));
  return worst;
}

TEST(CollisionGeometry, IsSlimmerThanTheSolidsAndFollowsTheScale) {
  const Model m1 = test::default_human(1.0), m11 = test::default_human(1.1);
  CollisionShapeSettings c;
  const auto g1 = collision_geometry(m1, c, {}), g11 = collision_geometry(m11, c, {});
  // The forearm's tapered capsule: radii k times the cone's, the segment
  // spanning the body's length (joint to joint), 10% longer at x1.1.
  const Solid& cone = m1.body(left_forearm).solid;
  const CollisionGeometry& f = g1[left_forearm];
  ASSERT_EQ(f.kind, CollisionShapeKind::tapered_capsule);
  EXPECT_NEAR(f.radius_m[0], c.girth_fraction * cone.a0_m, 1e-12);
  EXPECT_NEAR(f.radius_m[1], c.girth_fraction * cone.a1_m, 1e-12);
  EXPECT_NEAR(f.support(Vec3(0, 0, -1)).z, 0.0, 1e-12);
  EXPECT_NEAR(f.support(Vec3(0, 0, 1)).z, cone.length_m, 1e-12);
  EXPECT_NEAR(g11[left_forearm].support(Vec3(0, 0, 1)).z, 1.1 * cone.length_m, 1e-12);
  EXPECT_EQ(g11[left_forearm].radius_m[0], f.radius_m[0]);  // girths stay
  // The pelvis's hull: its cross-section k times the solid's semi-axes.
  const Solid& pelvis_solid = m1.body(pelvis).solid;
  const CollisionGeometry& p = g1[pelvis];
  ASSERT_EQ(p.kind, CollisionShapeKind::convex_hull);
  EXPECT_NEAR(p.support(Vec3(1, 0, 0)).x, c.girth_fraction * pelvis_solid.a0_m, 1e-9);
  EXPECT_NEAR(p.support(Vec3(0, 1, 0)).y, c.girth_fraction * pelvis_solid.b0_m, 1e-9);
  EXPECT_LT(p.support(Vec3(1, 0, 0)).x, pelvis_solid.a0_m);
}

// The contact culling skips Bullet's narrowphase for pairs whose bounding
// capsules are apart: every shape, margin included, must lie inside its
// collider's capsule and inside the sphere about the link's origin that the
// culling tests first, or a real contact would be dropped.
TEST(CollisionGeometry, EveryShapeLiesInsideItsCollidersBoundingCapsule) {
  for (const double scale : {1.0, 1.1}) {
    auto prepared = prepare_motion(test::synthetic_motion(1.0, 0.5), test::contact_options(scale));
    ASSERT_EQ(prepared->same_dimensions(), scale == 1.0) << scale;  // each scale really is tried
    PhysicsWorld world;
    Tracker tracker(world, prepared);
    const Model& model = tracker.character().model();
    const std::vector<CollisionGeometry>& geometry = prepared->contact_model()->geometry;
    int checked = 0;
    double thinnest_slack_m = 1e9;
    const btCollisionObjectArray& objects = world.bullet().getCollisionObjectArray();
    for (int k = 0; k < objects.size(); ++k) {
      const LinkCollider* c = LinkCollider::from(objects[k]);
      if (!c) continue;
      const int body = c->m_link + 1;
      const CollisionGeometry& g = geometry[static_cast<size_t>(body)];
      const Vec3 com = model.body(body).com_m;
      const BoundingCapsule& b = c->bound();
      // Support points in 2000 directions on a Fibonacci sphere.
      for (int i = 0; i < 2000; ++i) {
        const double z = 1.0 - (2.0 * i + 1.0) / 2000.0, r = std::sqrt(1.0 - z * z), t = 2.399963229728653 * i;
        const Vec3 p = g.support(Vec3(r * std::cos(t), r * std::sin(t), z)) - com;
        const double slack = b.radius_m - segment_distance(p, p, b.a_m, b.b_m);
        EXPECT_GE(slack, -1e-12) << "body " << body << " direction " << i;
        EXPECT_LE(glm::length(p), c->reach_m() + 1e-12) << "body " << body;
        thinnest_slack_m = std::min(thinnest_slack_m, slack);
      }
      ++checked;
    }
    EXPECT_EQ(checked, model.body_count());
    // Tight, not merely safe: some shape touches its capsule.
    EXPECT_LT(thinnest_slack_m, 1e-3);
  }
}

TEST(CollisionGeometry, TheFootHasAFlatSoleAlongItsNormal) {
  const Model m = test::default_human();
  SoleFrames soles;
  soles.left_down = glm::normalize(Vec3(0.3, 0.9, 0.3));  // a clip's tilted and rolled foot
  soles.left_extension_m = 0.004;
  const auto g = collision_geometry(m, {}, soles);
  const CollisionGeometry& foot = g[left_foot];
  ASSERT_TRUE(foot.has_sole);
  const Vec3 n = soles.left_down;
  const double depth = glm::dot(foot.sole_m[0], n);
  for (const Vec3& c : foot.sole_m) EXPECT_NEAR(glm::dot(c, n), depth, 1e-12);
  // The sole is the shape's face farthest along n (nothing pokes through it),
  // b1 below the toe joint plus the extension.
  EXPECT_NEAR(glm::dot(foot.support(n), n), depth, 1e-12);
  EXPECT_NEAR(depth, m.body(left_foot).length_m * n.z + m.body(left_foot).solid.b1_m + 0.004, 1e-12);
  // Heel behind the ankle, ball ahead of it.
  const Vec3 forward = glm::normalize(Vec3(0, 0, 1) - n.z * n);
  EXPECT_LT(glm::dot(foot.sole_m[0], forward), 0.0);
  EXPECT_GT(glm::dot(foot.sole_m[2], forward), 0.1);
}

// The still rest pose, standing in turn at `stances` places `step_m` apart
// (0.4 s each) on a floor through the origin tilted by `tilt`. The soles'
// direction is estimated from the planted feet under world down, so a
// slope shows only between stances at different places.
RetargetedMotion stances_on_a_slope(const Quat& tilt, const Vec3& step_m, int stances) {
  const RetargetedMotion still = test::still_motion(0.4);
  RetargetedMotion motion = still;
  motion.frames.clear();
  for (int k = 0; k < stances; ++k)
    for (State s : still.frames) {
      s.root_position_world_m = tilt * (s.root_position_world_m + static_cast<double>(k) * step_m);
      s.rotation[0] = tilt * s.rotation[0];
      motion.frames.push_back(s);
    }
  return motion;
}

TEST(FloorFit, FindsTheSlopeOfAFloorWalkedOver) {
  const double deg = 3.14159265358979 / 180.0;
  for (const Vec3 axis : {Vec3(1, 0, 0), Vec3(0, 1, 0)}) {
    const Quat tilt = quat_from_rotation_vector(0.6 * deg * axis);
    // Stepping along the slope: along Y for a tilt about X, along X for one about Y.
    const Vec3 step = axis.x > 0 ? Vec3(0, 0.5, 0) : Vec3(0.5, 0, 0);
    // Ten stances over 4.5 m: the level prior (1 cm a stance, 1 degree) keeps
    // 1% of the slope back, S / (S + (0.01 / tan 1 deg)^2) with S the stances' spread.
    const TrackedMotion prepared(stances_on_a_slope(tilt, step, 10), test::contact_options());
    const FloorFit f = prepared.floor();
    ASSERT_TRUE(f.fitted) << f.describe();
    EXPECT_NEAR(f.tilt_deg, 0.6, 0.012) << f.describe();
    EXPECT_GT(glm::dot(f.normal_world, tilt * Vec3(0, 0, 1)), std::cos(0.012 * deg)) << f.describe();
    // The level soles on the slope: their heels and balls 1.6 mm off it.
    EXPECT_LT(f.rms_m, 0.002) << f.describe();
    EXPECT_LT(std::abs(f.sole_extension_m[0]), 0.001) << f.describe();
    EXPECT_NEAR(f.lowest_sole_m, 0.0, 0.003) << f.describe();
  }
}

TEST(FloorFit, TakesASlopeAcrossTwoFixedStancesAsTheFeetsHeights) {
  RetargetedMotion motion = test::still_motion(2.0);
  const Quat tilt = quat_from_rotation_vector(Vec3(0.0, 0.6 * 3.14159265358979 / 180.0, 0.0));
  for (State& s : motion.frames) {
    s.root_position_world_m = tilt * s.root_position_world_m;
    s.rotation[0] = tilt * s.rotation[0];
  }
  const FloorFit f = TrackedMotion(motion, test::contact_options()).floor();
  ASSERT_TRUE(f.fitted) << f.describe();
  EXPECT_LT(f.tilt_deg, 0.3) << f.describe();
  // The left foot (-X) sits lower on that slope: its sole extended.
  EXPECT_GT(f.sole_extension_m[0], 0.0005) << f.describe();
  EXPECT_LT(f.rms_m, 0.001) << f.describe();
}

TEST(FloorFit, StandsBothFeetOfACaptureOnOnePlane) {
  PDTRACK_REQUIRE_SHARED();
  MotionOptions mo;
  mo.end_s = 8.0;
  const RetargetedMotion motion = load_motion(test::shared_dir() / "mocap/cmu/02_05.bvh", mo);
  const TrackedMotion prepared(motion, test::contact_options());
  const FloorFit f = prepared.floor();
  ASSERT_TRUE(f.fitted) << f.describe();
  // Measured: tilt 1.0 deg, rms 0.86 cm, extensions -0.36 / +0.36 cm, lowest sole 2.2 cm below.
  EXPECT_LT(f.tilt_deg, 2.0) << f.describe();
  EXPECT_LT(f.rms_m, 0.015) << f.describe();
  EXPECT_NEAR(f.sole_extension_m[0], -f.sole_extension_m[1], 1e-12);
  EXPECT_LT(std::abs(f.sole_extension_m[0]), 0.02);
  // The lowest sole point over a clip is not the floor: crouches and toe-downs go below.
  EXPECT_LT(f.lowest_sole_m, -0.005) << f.describe();
}

TEST(SelfCollision, ParentChildAndRestOverlapsAreOffAndTheScanFindsTheMotionsOwnPenetrations) {
  // A synthetic swing large enough to bring limbs through each other.
  const RetargetedMotion motion = test::synthetic_motion(3.0, 1.2);
  const TrackedMotion prepared(motion, test::contact_options());
  int desired = 0, enabled = 0;
  for (const PairVerdict& v : prepared.self_collision_pairs()) {
    const bool adjacent = human_body_parent(v.body_b) == v.body_a;
    EXPECT_EQ(adjacent, v.rule == PairRule::parent_child) << v.body_a << "-" << v.body_b;
    if (v.rule == PairRule::desired_motion) {
      ++desired;
      EXPECT_GT(v.frames_penetrating, 0);
      EXPECT_GT(v.max_depth_m, 0.005);
      EXPECT_GE(v.first_frame, 0);
    }
    if (v.rule == PairRule::enabled) {
      ++enabled;
      EXPECT_LE(v.max_depth_m, 0.005) << v.body_a << "-" << v.body_b;
    }
  }
  EXPECT_GT(desired, 0);
  EXPECT_GT(enabled, 80);
}

// Two bodies the scan switched off never touch, and the same pair enabled
// by the user does: the filter acts in Bullet, not only in the report.
TEST(SelfCollision, FilteredPairsNeverProduceContactsAndEnabledOnesDo) {
  const RetargetedMotion motion = test::synthetic_motion(3.0, 1.2);
  const TrackedMotion scanned(motion, test::contact_options());
  PairVerdict off{};
  for (const PairVerdict& v : scanned.self_collision_pairs())
    if (v.rule == PairRule::desired_motion && v.frames_penetrating > off.frames_penetrating) off = v;
  ASSERT_GE(off.body_a, 0) << "the swing penetrates no pair";

  auto self_contacts_of_pair = [&](const TrackedMotionOptions& options) {
    auto prepared = prepare_motion(motion, options);
    PhysicsWorld world;
    Tracker tracker(world, prepared);
    std::vector<ContactPoint> points(512);
    int contacts = 0;
    for (int k = 0; k < prepared->frame_count() - 1; ++k) {
      world.step();
      const int n = std::min<int>(tracker.contact_points(points), 512);
      for (int i = 0; i < n; ++i) {
        const ContactPoint& p = points[static_cast<size_t>(i)];
        const bool pair = (p.body == off.body_a && p.other_body == off.body_b) ||
                          (p.body == off.body_b && p.other_body == off.body_a);
        if (p.kind == ContactKind::self && pair) ++contacts;
      }
    }
    EXPECT_EQ(tracker.status().divergence_events, 0);
    return contacts;
  };
  EXPECT_EQ(self_contacts_of_pair(test::contact_options()), 0);
  TrackedMotionOptions enabled = test::contact_options();
  enabled.contact.enable_pairs = {{off.body_a, off.body_b}};
  EXPECT_GT(self_contacts_of_pair(enabled), 0);
}

// A parent and its child meet at their joint: enabling the pair is refused,
// by name, in either order and with self-collision off too; a pair of
// bodies that are not adjacent may still be enabled.
TEST(SelfCollision, EnablingAParentChildPairIsRefusedNamingThePair) {
  const RetargetedMotion motion = test::still_motion(0.5);
  for (const std::pair<int, int>& pair : {std::pair<int, int>{left_thigh, left_shank}, {left_shank, left_thigh}})
    for (bool self_collision : {true, false}) {
      TrackedMotionOptions o = test::contact_options();
      o.contact.self_collision = self_collision;
      o.contact.enable_pairs = {pair};
      try {
        const TrackedMotion refused(motion, o);
        ADD_FAILURE() << "a parent-child pair was enabled";
      } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("left_thigh"), std::string::npos) << what;
        EXPECT_NE(what.find("left_shank"), std::string::npos) << what;
        EXPECT_NE(what.find("parent and its child"), std::string::npos) << what;
      }
    }
  TrackedMotionOptions o = test::contact_options();
  o.contact.enable_pairs = {{left_thigh, right_thigh}};
  const TrackedMotion allowed(motion, o);
  const PairVerdict* thighs = nullptr;
  for (const PairVerdict& v : allowed.self_collision_pairs())
    if (v.body_a == left_thigh && v.body_b == right_thigh) thighs = &v;
  ASSERT_NE(thighs, nullptr);
  EXPECT_EQ(thighs->rule, PairRule::enabled_by_user);
}

TEST(ContactMode, AStandingCharacterStaysOnTheGroundWithoutSinking) {
  const RetargetedMotion motion = test::still_motion(3.0);
  auto prepared = prepare_motion(motion, test::contact_options());
  PhysicsWorld world;
  world.set_ground(ground_on(prepared->floor()));
  Tracker tracker(world, prepared);
  // The soles' corners, measured against the floor every tick: on it (the
  // fully actuated root holds the weight, so the feet only touch it).
  const ContactModel& contact = *prepared->contact_model();
  const FloorFit floor = prepared->floor();
  std::vector<BodyPose> poses(18);
  double deepest = 0, highest = -1;
  for (int k = 0; k < prepared->frame_count() - 1; ++k) {
    world.step();
    deepest = std::max(deepest, summarise(tracker).ground_depth_m);
    tracker.read_poses(poses);
    for (int foot : {left_foot, right_foot})
      for (const Vec3& c : contact.geometry[static_cast<size_t>(foot)].sole_m) {
        const double above = glm::dot(floor.normal_world, world_point(poses[static_cast<size_t>(foot)], c)) - floor.offset_m;
        highest = std::max(highest, above);
        deepest = std::max(deepest, -above);
      }
  }
  EXPECT_EQ(tracker.status().divergence_events, 0);
  EXPECT_LT(deepest, 0.01);
  EXPECT_LT(highest, 0.003);  // no corner lifts off
  EXPECT_LT(worst_joint_error_rad(tracker), 0.02);
}

// At x1.1 the legs are longer than the clip's: the feet meet the floor
// early and fight the fully actuated root (docs/results.md measures it);
// it never starts inside it, and it must not diverge.
TEST(ContactMode, ACaptureTracksOnItsFloorWithPenetrationUnderOneCentimetre) {
  PDTRACK_REQUIRE_SHARED();
  MotionOptions mo;
  mo.end_s = 6.0;
  const RetargetedMotion motion = load_motion(test::shared_dir() / "mocap/cmu/02_05.bvh", mo);
  for (double scale : {1.0, 1.1}) {
    auto prepared = prepare_motion(motion, test::contact_options(scale));
    ASSERT_EQ(prepared->same_dimensions(), scale == 1.0) << scale;  // each scale really is tried
    PhysicsWorld world;
    world.set_ground(ground_on(prepared->floor()));
    Tracker tracker(world, prepared);
    // Never starts inside the ground, even with the longer legs of x1.1:
    // from the shapes themselves, since Bullet has no manifold before the
    // first step (Tracker::place lifts by 1 mm over the deepest point).
    const double lowest = lowest_point_above_ground_m(tracker, *prepared);
    EXPECT_GT(lowest, 0.0) << scale;
    EXPECT_LT(lowest, 0.002) << scale;  // measured 1.000 mm at both scales: the lift's millimetre
    double deepest = 0, sum = 0;
    int n = 0;
    for (int k = 0; k < prepared->frame_count() - 1; ++k) {
      world.step();
      const ContactSummary s = summarise(tracker);
      deepest = std::max(deepest, s.ground_depth_m);
      sum += s.ground_depth_m;
      n += s.ground_points > 0;
    }
    EXPECT_EQ(tracker.status().divergence_events, 0) << scale;
    if (scale == 1.0) EXPECT_LT(deepest, 0.01);
    else EXPECT_LT(deepest, 0.05);  // measured 2.0 cm
    EXPECT_GT(n, prepared->frame_count() / 2) << scale;
  }
}

TEST(ContactMode, ABallThrownAtTheHeadDeflectsItAndTheCharacterReturnsToTheClip) {
  const RetargetedMotion motion = test::still_motion(4.0);
  auto prepared = prepare_motion(motion, test::contact_options());
  PhysicsWorld world;
  world.set_ground(ground_on(prepared->floor()));
  Tracker tracker(world, prepared);
  std::vector<BodyPose> poses(18);
  for (int k = 0; k < 20; ++k) world.step();
  tracker.read_poses(poses);
  const Vec3 head_point = world_point(poses[head], Vec3(0, 0, 0.15));
  const Vec3 from = head_point + Vec3(-1.0, 0.0, 0.0);
  const PropId ball = world.add_prop(projectile(from, Vec3(12.0, 0.0, 0.0)));
  double worst = 0;
  int contacts = 0;
  for (int k = 0; k < 40; ++k) {
    world.step();
    contacts += summarise(tracker).dynamic_points;
    worst = std::max(worst, worst_joint_error_rad(tracker));
  }
  EXPECT_GT(contacts, 0);
  EXPECT_GT(worst, 0.05);                                   // the hit moved it
  EXPECT_LT(world.prop_state(ball).velocity_world_m_s.x, 6.0);  // and the ball lost its speed
  for (int k = 0; k < 250; ++k) world.step();
  EXPECT_LT(worst_joint_error_rad(tracker), 0.05);  // back on the clip
  EXPECT_EQ(tracker.status().divergence_events, 0);
}

// At 50 m/s a ball moves 0.5 m in a tick, past a 5 cm forearm: continuous
// collision detection must still stop it there.
TEST(ContactMode, AFastProjectileDoesNotTunnelThroughALimb) {
  const RetargetedMotion motion = test::still_motion(1.0);
  auto prepared = prepare_motion(motion, test::contact_options());
  PhysicsWorld world;
  Tracker tracker(world, prepared);
  std::vector<BodyPose> poses(18);
  tracker.read_poses(poses);
  const Vec3 thigh = world_point(poses[left_thigh], Vec3(0, 0, 0.2));
  for (bool continuous : {true, false}) {
    Prop ball = projectile(thigh + Vec3(0.0, -2.0, 0.0), Vec3(0.0, 50.0, 0.0), 0.03, 0.1);
    ball.continuous = continuous;
    tracker.restart(0);
    const PropId id = world.add_prop(ball);
    for (int k = 0; k < 8; ++k) world.step();
    const PropState s = world.prop_state(id);
    const bool passed = s.pose.origin_world_m.y > thigh.y + 0.1;
    if (continuous) EXPECT_FALSE(passed) << "ball at y = " << s.pose.origin_world_m.y;
    else EXPECT_TRUE(passed) << "without continuous collision the test would show nothing";
    world.remove_prop(id);
  }
}

TEST(ContactMode, ABoxDroppedOnTheShouldersComesToRestOrFallsOffWithoutDivergence) {
  const RetargetedMotion motion = test::still_motion(4.0);
  auto prepared = prepare_motion(motion, test::contact_options());
  PhysicsWorld world;
  world.set_ground(ground_on(prepared->floor()));
  Tracker tracker(world, prepared);
  std::vector<BodyPose> poses(18);
  tracker.read_poses(poses);
  Prop box;
  box.half_extents_m = Vec3(0.25, 0.2, 0.1);
  box.mass_kg = 5.0;
  box.pose.origin_world_m = poses[head].origin_world_m + Vec3(0, 0, 0.6);
  const PropId id = world.add_prop(box);
  for (int k = 0; k < 399; ++k) world.step();
  const PropState s = world.prop_state(id);
  EXPECT_LT(glm::length(s.velocity_world_m_s), 0.05);  // at rest: on the character or on the ground
  EXPECT_EQ(tracker.status().divergence_events, 0);
  EXPECT_LT(worst_joint_error_rad(tracker), 0.3);
}

// Props started deep inside each other and the ground: Bullet pushes them
// apart; the kinetic energy that gives them must stay small, never a launch.
TEST(ContactMode, APileUpOfPropsInjectsLittleEnergy) {
  PhysicsWorld world;
  Ground g;
  world.set_ground(g);
  std::vector<PropId> boxes;
  for (int k = 0; k < 8; ++k) {
    Prop p;
    p.half_extents_m = Vec3(0.2);
    p.mass_kg = 10.0;
    p.pose.origin_world_m = Vec3(0.05 * k, 0.03 * k, 0.1 + 0.25 * k);  // each 15 cm into the next, the first into the ground
    boxes.push_back(world.add_prop(p));
  }
  double worst_kinetic = 0;
  for (int t = 0; t < 300; ++t) {
    world.step();
    double kinetic = 0;
    for (const PropId id : boxes) {
      const PropState s = world.prop_state(id);
      kinetic += 0.5 * 10.0 * glm::dot(s.velocity_world_m_s, s.velocity_world_m_s);
    }
    worst_kinetic = std::max(worst_kinetic, kinetic);
  }
  // The pile could at most convert its own potential energy above the ground (~ 8 x 10 kg x g x 1 m).
  EXPECT_LT(worst_kinetic, 80.0 * 9.81 * 1.0);
}

TEST(ContactMode, RerunsAreBitIdentical) {
  const RetargetedMotion motion = test::synthetic_motion(2.0, 0.8);
  auto run = [&] {
    auto prepared = prepare_motion(motion, test::contact_options(1.1));
    PhysicsWorld world;
    world.set_ground(ground_on(prepared->floor()));
    Tracker tracker(world, prepared);
    world.add_prop(projectile(Vec3(-1.0, 0.0, 1.3), Vec3(8.0, 0.0, 0.0)));
    for (int k = 0; k < 150; ++k) world.step();
    State s;
    tracker.character().read_state(s);
    std::vector<double> out(s.velocity);
    for (const Quat& q : s.rotation) out.insert(out.end(), {q.w, q.x, q.y, q.z});
    return out;
  };
  EXPECT_EQ(run(), run());
}

// A game-owned world gets the contact culling by the public installer: the
// character's apart self pairs overlap in the broadphase but skip the
// narrowphase (Bullet never makes them a collision algorithm), and the
// motion is the same as with Bullet's default near callback.
TEST(GameWorld, TheContactCullingInstalledOnAGameWorldSkipsApartPairsAndLosesNoContact) {
  // The swing's own deepest pair enabled, so that the character touches itself.
  const RetargetedMotion motion = test::synthetic_motion(2.0, 1.2);
  TrackedMotionOptions options = test::contact_options();
  PairVerdict deepest{};
  const TrackedMotion scanned(motion, options);  // named: a temporary would die before the loop
  for (const PairVerdict& v : scanned.self_collision_pairs())
    if (v.rule == PairRule::desired_motion && v.frames_penetrating > deepest.frames_penetrating) deepest = v;
  ASSERT_GE(deepest.body_a, 0) << "the swing penetrates no pair";
  options.contact.enable_pairs = {{deepest.body_a, deepest.body_b}};
  auto prepared = prepare_motion(motion, options);
  struct Run {
    int pairs = 0, narrowphase_pairs = 0, self_points = 0;
    std::vector<double> state;
  };
  auto run = [&](bool culling) {
    btDefaultCollisionConfiguration configuration;
    btCollisionDispatcher dispatcher(&configuration);
    btDbvtBroadphase broadphase;
    btMultiBodyConstraintSolver solver;
    btMultiBodyDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
    world.setGravity(btVector3(0, 0, -9.81));
    if (culling) install_contact_culling(world);
    PreTickHub hub;
    hub.install_on(world);
    Run r;
    {
      Tracker tracker(world, hub, 0.01, prepared);
      for (int k = 0; k < 150; ++k) {
        world.stepSimulation(0.01, 0);
        r.self_points += summarise(tracker).self_points;
      }
      btBroadphasePairArray& pairs = world.getPairCache()->getOverlappingPairArray();
      r.pairs = pairs.size();
      for (int k = 0; k < pairs.size(); ++k) r.narrowphase_pairs += pairs[k].m_algorithm != nullptr;
      State s;
      tracker.character().read_state(s);
      r.state = s.velocity;
      for (const Quat& q : s.rotation) r.state.insert(r.state.end(), {q.w, q.x, q.y, q.z});
      EXPECT_EQ(tracker.status().divergence_events, 0);
    }
    return r;
  };
  const Run plain = run(false), culled = run(true);
  // Measured: 74 pairs in the broadphase, 35 past the self-collision filter
  // into the narrowphase, 9 with the culling; 130 self contact points.
  EXPECT_EQ(culled.pairs, plain.pairs);
  EXPECT_GT(plain.narrowphase_pairs, 0);
  EXPECT_LT(culled.narrowphase_pairs, plain.narrowphase_pairs);
  EXPECT_GT(plain.self_points, 0);
  EXPECT_EQ(culled.self_points, plain.self_points);
  EXPECT_EQ(culled.state, plain.state);
}

TEST(PhysicsWorld, PropsAreCheckedAddedAndRemovedByHandle) {
  PhysicsWorld world;
  Prop bad;
  bad.mass_kg = 0.0;
  EXPECT_THROW(world.add_prop(bad), std::invalid_argument);
  bad.mass_kg = 1.0;
  bad.half_extents_m = Vec3(0.1, -0.1, 0.1);
  EXPECT_THROW(world.add_prop(bad), std::invalid_argument);
  Ground g;
  g.normal_world = Vec3(0, 0, 2);
  EXPECT_THROW(world.set_ground(g), std::invalid_argument);
  const PropId a = world.add_prop(Prop{});
  const PropId b = world.add_prop(Prop{});
  EXPECT_EQ(world.prop_count(), 2);
  world.remove_prop(a);
  EXPECT_FALSE(world.valid(a));
  EXPECT_THROW(world.remove_prop(a), std::invalid_argument);
  const PropId c = world.add_prop(Prop{});  // reuses a's slot, with a new generation
  EXPECT_EQ(c.index, a.index);
  EXPECT_FALSE(world.valid(a));
  EXPECT_TRUE(world.valid(b) && world.valid(c));
}

}  // namespace
}  // namespace pdtrack
