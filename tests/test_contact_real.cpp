// The contact-aware controller on a real capture, tick by tick: what the
// plan asks of a foot, the ground delivers, and no foot is turned over by
// a plan the ground refused (docs/contact-control.md, "Forces the ground
// cannot refuse").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "pdtrack/human.hpp"
#include "pdtrack/motion.hpp"
#include "pdtrack/physics_world.hpp"
#include "pdtrack/tracked_motion.hpp"
#include "pdtrack/tracker.hpp"
#include "test_support.hpp"
#include "control/trajectory.hpp"
#include "tracker/contact_model.hpp"

namespace pdtrack {
namespace {

struct FootEvents {
  int turned_over = 0;  // ticks in which a foot's sole turned by more than 30 degrees
  int refused = 0;      // ticks in which a foot planned 100 N or more got less than a tenth of it
  int planned = 0;      // foot-ticks with 100 N or more planned
};

FootEvents run_clip(const std::shared_ptr<const TrackedMotion>& motion, ErrorMethod method) {
  PhysicsWorld world(1.0 / motion->rate_hz(), motion->options().gravity_world_m_s2);
  world.set_ground(ground_on(motion->floor()));
  TrackerSettings settings;
  settings.error.method = method;
  settings.contact.aware = true;
  Tracker tracker(world, motion, settings);
  const auto& shapes = motion->contact_model()->geometry;
  const double step_s = 1.0 / motion->rate_hz();
  std::vector<BodyPose> poses(18);
  std::vector<ContactPoint> points(256);
  Vec3 last_sole[2];
  FootEvents out;
  for (int k = 0; k < motion->trajectory().frame_count() - 1; ++k) {
    world.step();
    tracker.read_poses(poses);
    const int found = std::min<int>(tracker.contact_points(points), static_cast<int>(points.size()));
    for (int f = 0; f < 2; ++f) {
      const int foot = f == 0 ? left_foot : right_foot;
      const Vec3 sole = poses[static_cast<size_t>(foot)].world_from_body * shapes[static_cast<size_t>(foot)].sole_down;
      if (k > 0 && glm::degrees(std::acos(std::clamp(glm::dot(sole, last_sole[f]), -1.0, 1.0))) > 30.0) ++out.turned_over;
      last_sole[f] = sole;
      double planned_n = 0.0, delivered_n = 0.0;
      for (const PlannedContact& c : tracker.planned_contacts())
        if (c.body == foot) planned_n += glm::dot(c.force_world_n, c.normal_world);
      for (int i = 0; i < found; ++i)
        if (points[static_cast<size_t>(i)].body == foot && points[static_cast<size_t>(i)].kind == ContactKind::static_world)
          delivered_n += points[static_cast<size_t>(i)].normal_impulse_ns / step_s;
      if (planned_n >= 100.0) {
        ++out.planned;
        if (delivered_n < 0.1 * planned_n) ++out.refused;
      }
    }
  }
  EXPECT_EQ(tracker.status().divergence_events, 0);
  return out;
}

// CMU 02_05 (15 s, low-passed, Bullet's 10 solver iterations, x1.0), each
// method. Before the plan kept to the points Bullet's refresh keeps and to
// forces the ground cannot refuse, a foot planned 470-490 N at a toe and a
// heel got nothing and turned over, 4-6 times a clip (each method), once
// lying on its edge for 6 s; measured now: none refused, none turned over.
TEST(ContactReal, OnAStandingCaptureTheGroundDeliversThePlanAndNoFootTurnsOver) {
  PDTRACK_REQUIRE_SHARED();
  MotionOptions options;
  options.lowpass = true;
  options.start_s = 0.1;  // as the eval trims a BVH
  const auto motion = prepare_motion(load_motion(test::shared_dir() / "mocap/cmu/02_05.bvh", options), test::contact_options());
  for (const ErrorMethod method : {ErrorMethod::local, ErrorMethod::world, ErrorMethod::linear_compensation}) {
    const FootEvents e = run_clip(motion, method);
    const std::string name(to_string(method));
    std::printf("%s: %d foot-ticks planned 100 N or more, %d of them refused, %d ticks a foot turned over\n",
                name.c_str(), e.planned, e.refused, e.turned_over);
    EXPECT_GT(e.planned, 1500) << name;  // measured 2146, 2112, 1745
    EXPECT_EQ(e.refused, 0) << name;
    EXPECT_EQ(e.turned_over, 0) << name;
  }
}

}  // namespace
}  // namespace pdtrack
