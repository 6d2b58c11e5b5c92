// Contact mode's clean-up of the desired motion's planted feet
// (ContactSettings::plant_feet, control/foot_plants.hpp): each stance of a
// real capture held still and flat on the floor fitted to it, no sole below
// that floor, the legs bent to it and the rest of the body untouched
// (docs/contact-control.md, "Planted feet").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>

#include "control/floor_fit.hpp"
#include "control/trajectory.hpp"
#include "math/rotation.hpp"
#include "pdtrack/human.hpp"
#include "test_support.hpp"
#include "tracker/contact_model.hpp"

namespace pdtrack {
namespace {

constexpr int feet[2] = {left_foot, right_foot};

RetargetedMotion low_passed(const std::string& clip) {
  MotionOptions mo;
  mo.lowpass = true;
  return load_motion(test::shared_dir() / clip, mo);
}

TrackedMotionOptions planted_options() {
  TrackedMotionOptions o = test::contact_options();
  o.contact.plant_feet = true;
  return o;
}

// How far a motion's feet are from standing: over the interior of every
// stance (the floor fit's planted stretches of the capture, 5 frames or
// more, less `margin` frames at either end), the largest distance of a sole
// corner from where it stood at the stance's middle frame and the largest
// height of a corner off the floor; over every frame, the deepest corner.
struct Standing {
  double drift_m = 0.0, off_floor_m = 0.0, deepest_m = 0.0;
  int stances = 0;
};

Standing standing(const TrackedMotion& motion, const Trajectory& capture, int margin) {
  const ContactModel& c = *motion.contact_model();
  const FloorFit floor = motion.floor();
  const Trajectory& t = motion.trajectory();
  Standing s;
  auto height = [&](const Vec3& p) { return glm::dot(floor.normal_world, p) - floor.offset_m; };
  for (const int foot : feet) {
    const CollisionGeometry& g = c.desired_geometry[static_cast<size_t>(foot)];
    for (int f = 0; f < t.frame_count(); ++f)
      for (const Vec3& p : g.sole_m)
        s.deepest_m = std::min(s.deepest_m, height(world_point(t.sample(f).poses[static_cast<size_t>(foot)], p)));
    const std::vector<char> planted = planted_frames(capture, foot, g.sole_m, FloorFitLimits{});
    for (int a = 0; a < t.frame_count();) {
      int b = a;
      while (b < t.frame_count() && planted[static_cast<size_t>(b)]) ++b;
      if (b - a >= 5) {
        ++s.stances;
        const BodyPose& middle = t.sample((a + b) / 2).poses[static_cast<size_t>(foot)];
        for (int f = a + margin; f < b - margin; ++f)
          for (const Vec3& p : g.sole_m) {
            const Vec3 w = world_point(t.sample(f).poses[static_cast<size_t>(foot)], p);
            s.drift_m = std::max(s.drift_m, glm::length(w - world_point(middle, p)));
            s.off_floor_m = std::max(s.off_floor_m, std::abs(height(w)));
          }
      }
      a = std::max(a + 1, b);
    }
  }
  return s;
}

// The largest desired joint acceleration of any joint of the motion (rad/s^2).
double peak_joint_acceleration(const Trajectory& t) {
  double peak = 0.0;
  for (int f = 0; f < t.frame_count(); ++f) {
    const std::span<const double> a = t.sample(f).acceleration;
    for (size_t j = 6; j < a.size(); ++j) peak = std::max(peak, std::abs(a[j]));
  }
  return peak;
}

TEST(FootPlants, EveryStanceOfAWalkStandsStillAndFlatOnTheFloorAndNoSoleGoesBelowIt) {
  PDTRACK_REQUIRE_SHARED();
  const RetargetedMotion motion = low_passed("mocap/cmu/02_01.bvh");
  const TrackedMotion capture(motion, test::contact_options()), planted(motion, planted_options());
  ASSERT_TRUE(planted.floor().fitted) << planted.floor().describe();
  // The fit is the capture's: the clean-up moves the feet onto its floor, not the floor.
  EXPECT_EQ(planted.floor().offset_m, capture.floor().offset_m);
  // 8 frames in from either end: the corrections are smoothed at 6 Hz, so a
  // stance's ends blend into the capture's roll onto and off the foot.
  const Standing before = standing(capture, capture.trajectory(), 8);
  const Standing after = standing(planted, capture.trajectory(), 8);
  const FootPlantReport& report = planted.contact_model()->plants;
  std::printf("capture: drift %.1f mm, off the floor %.1f mm, deepest %.1f mm; cleaned: %.1f, %.1f, %.1f mm\n",
              1e3 * before.drift_m, 1e3 * before.off_floor_m, 1e3 * before.deepest_m, 1e3 * after.drift_m,
              1e3 * after.off_floor_m, 1e3 * after.deepest_m);
  EXPECT_EQ(after.stances, report.stances[0] + report.stances[1]) << report.describe();
  EXPECT_EQ(after.stances, 3) << report.describe();
  // Measured: within its stances the capture's soles drift 7.3 mm and stand
  // up to 8.5 mm off the floor, and over the clip they go 33 mm below it;
  // cleaned, 1.6 mm, 1.9 mm and 0.8 mm.
  EXPECT_GT(before.drift_m, 0.005);
  EXPECT_GT(before.off_floor_m, 0.006);
  EXPECT_LT(before.deepest_m, -0.020);
  EXPECT_LT(after.drift_m, 0.002) << report.describe();
  EXPECT_LT(after.off_floor_m, 0.0025) << report.describe();
  EXPECT_GT(after.deepest_m, -0.001) << report.describe();
  // As smooth as a capture: measured 308 rad/s^2 (a knee near straight as a
  // stance ends) against the capture's 129; a hard clamp of the reach
  // there instead of the softened one snaps the knee (1640 in a first version).
  const double peak = peak_joint_acceleration(planted.trajectory());
  const double capture_peak = peak_joint_acceleration(capture.trajectory());
  std::printf("peak joint acceleration: capture %.0f, cleaned %.0f rad/s^2\n", capture_peak, peak);
  EXPECT_LT(peak, 3.0 * capture_peak);
}

TEST(FootPlants, OnlyTheLegsMoveAndTheFeetReachTheirGoals) {
  PDTRACK_REQUIRE_SHARED();
  const RetargetedMotion motion = low_passed("mocap/cmu/135_03.bvh");
  const TrackedMotion capture(motion, test::contact_options()), planted(motion, planted_options());
  const Trajectory &a = capture.trajectory(), &b = planted.trajectory();
  ASSERT_EQ(a.frame_count(), b.frame_count());
  const int legs[6] = {left_thigh, left_shank, left_foot, right_thigh, right_shank, right_foot};
  for (int f = 0; f < a.frame_count(); ++f) {
    ASSERT_EQ(a.state(f).root_position_world_m, b.state(f).root_position_world_m) << "frame " << f;
    for (int body = 0; body < human_body_count; ++body) {
      if (std::find(std::begin(legs), std::end(legs), body) != std::end(legs)) continue;
      // (The trajectory renormalises every quaternion it is given: a few ulps.)
      const auto k = static_cast<size_t>(body);
      ASSERT_LT(angle_between_rad(a.state(f).rotation[k], b.state(f).rotation[k]), 1e-12)
          << human_body_name(body) << ", frame " << f;
    }
  }
  const FootPlantReport& report = planted.contact_model()->plants;
  // Measured on 135_03 (19 + 17 stances): ankles moved up to 3.7 cm, each
  // reached to 3 mm (the softened reach near a straight knee), the leg
  // bodies turned 5.1 deg on average.
  EXPECT_GE(report.stances[0], 15) << report.describe();
  EXPECT_GE(report.stances[1], 15) << report.describe();
  EXPECT_GT(report.max_ankle_shift_m, 0.02) << report.describe();
  EXPECT_LT(report.max_miss_m, 0.005) << report.describe();
  EXPECT_LT(report.mean_leg_change_deg, 5.5) << report.describe();
}

TEST(FootPlants, IsDeterministicAndOffByDefault) {
  PDTRACK_REQUIRE_SHARED();
  const RetargetedMotion motion = low_passed("mocap/cmu/02_01.bvh");
  const TrackedMotion one(motion, planted_options()), two(motion, planted_options());
  const TrackedMotion plain(motion, test::contact_options());
  EXPECT_FALSE(test::contact_options().contact.plant_feet);
  bool differs = false;
  for (int f = 0; f < one.frame_count(); ++f) {
    for (int body = 0; body < human_body_count; ++body) {
      ASSERT_EQ(one.trajectory().state(f).rotation[static_cast<size_t>(body)],
                two.trajectory().state(f).rotation[static_cast<size_t>(body)]);
      differs = differs || one.trajectory().state(f).rotation[static_cast<size_t>(body)] !=
                               plain.trajectory().state(f).rotation[static_cast<size_t>(body)];
    }
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(plain.contact_model()->plants.stances[0], 0);
}

}  // namespace
}  // namespace pdtrack
