// The capture's own residual (tracker/capture_residual.hpp): what a desired
// motion asks of the root with forces at its own soles' corners near the floor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "math/rotation.hpp"
#include "pdtrack/human.hpp"
#include "pdtrack/motion.hpp"
#include "pdtrack/tracked_motion.hpp"
#include "synthetic_motion.hpp"
#include "test_support.hpp"
#include "tracker/capture_residual.hpp"

namespace pdtrack {
namespace {

std::shared_ptr<const TrackedMotion> in_contact_mode(const RetargetedMotion& motion) {
  return prepare_motion(motion, test::contact_options());
}

// Standing still on both feet, the feet carry all of the weight (all but
// what the distribution's regularisation leaves).
TEST(CaptureResidual, AStillPoseOnBothFeetAsksNothingOfTheRoot) {
  const CaptureResidual r = capture_residual(*in_contact_mode(test::still_motion(1.0)), 0.01);
  std::printf("still pose: residual %.4f%% of body weight (max %.4f%%), moment %.4f N m\n", 100 * r.force_mean(),
              100 * r.force_max(), r.moment_mean_nm());
  EXPECT_EQ(r.frames(), 101);
  EXPECT_EQ(r.frames_without_contact, 0);
  EXPECT_LT(r.force_max(), 2e-4);        // measured 1.3e-4
  EXPECT_LT(r.moment_mean_nm(), 0.15);   // measured 0.115
}

// The left foot lifted (the hip flexed 25 degrees, its sole centimetres
// up): only the right sole's corners are near the floor, and the weight,
// whose line passes between the feet, is more than they can hold: the root
// keeps a moment and some force.
TEST(CaptureResidual, OnOneFootTheWeightOutsideItsSoleIsLeftToTheRoot) {
  RetargetedMotion motion = test::still_motion(1.0);
  for (State& s : motion.frames)
    s.rotation[left_thigh] = s.rotation[left_thigh] * quat_from_rotation_vector(Vec3(0.44, 0.0, 0.0));
  const CaptureResidual r = capture_residual(*in_contact_mode(motion), 0.01);
  std::printf("one foot: residual %.2f%% of body weight, moment %.2f N m\n", 100 * r.force_mean(), r.moment_mean_nm());
  EXPECT_EQ(r.frames_without_contact, 0);
  EXPECT_NEAR(r.moment_mean_nm(), 23.7, 2.0);  // measured 23.7 N m
  EXPECT_NEAR(r.force_mean(), 0.0227, 0.004);   // measured 2.27%
}

// Held 10 cm above its floor for the second half (the floor is fitted to
// the planted first half): those frames have no corner near the floor and
// leave all of the weight to the root.
TEST(CaptureResidual, AMotionInTheAirLeavesItsWeightToTheRoot) {
  RetargetedMotion motion = test::still_motion(2.0);
  const std::shared_ptr<const TrackedMotion> planted = in_contact_mode(motion);
  const Vec3 up = planted->floor().normal_world;
  for (size_t k = motion.frames.size() / 2; k < motion.frames.size(); ++k) motion.frames[k].root_position_world_m += 0.1 * up;
  const std::shared_ptr<const TrackedMotion> prepared = in_contact_mode(motion);
  const CaptureResidual r = capture_residual(*prepared, 0.01);
  std::printf("half in the air: %d of %d frames without contact, residual %.1f%% of body weight\n",
              r.frames_without_contact, r.frames(), 100 * r.force_mean());
  EXPECT_NEAR(prepared->floor().offset_m, planted->floor().offset_m, 1e-3);
  EXPECT_NEAR(r.frames_without_contact, r.frames() / 2, 2);
  // A still pose in the air leaves its weight, one on its feet nothing (the
  // mean holds the jump's two frames of finite-difference acceleration).
  EXPECT_NEAR(r.force_percentile(0.75), 1.0, 1e-3);
  EXPECT_LT(r.force_percentile(0.25), 2e-4);
}

TEST(CaptureResidual, RefusesBadInput) {
  EXPECT_THROW(capture_residual(*prepare_motion(test::still_motion(0.5)), 0.01), std::invalid_argument);  // isolated
  const std::shared_ptr<const TrackedMotion> m = in_contact_mode(test::still_motion(0.5));
  EXPECT_THROW(capture_residual(*m, -0.01), std::invalid_argument);
  EXPECT_THROW(capture_residual(*m, std::nan("")), std::invalid_argument);
}


// The walk (CMU 02_01, low-passed as the contact-aware tables are): the
// capture's own dynamics are nearly consistent with its feet on the floor.
TEST(CaptureResidual, TheWalkAsksLittleOfTheRootAtItsOwnSoles) {
  PDTRACK_REQUIRE_SHARED();
  const std::filesystem::path clip = test::shared_dir() / "mocap/cmu/02_01.bvh";
  MotionOptions mo;
  mo.lowpass = true;
  const CaptureResidual r = capture_residual(*in_contact_mode(load_motion(clip, mo)), 0.01);
  std::printf("walk: residual %.2f%% of body weight (p95 %.1f%%), moment %.2f N m, %d frames without contact\n",
              100 * r.force_mean(), 100 * r.force_percentile(0.95), r.moment_mean_nm(), r.frames_without_contact);
  EXPECT_EQ(r.frames_without_contact, 0);
  EXPECT_NEAR(r.force_mean(), 0.0099, 0.002);  // measured 0.99%
  EXPECT_NEAR(r.moment_mean_nm(), 6.7, 1.0);    // measured 6.74 N m
}

}  // namespace
}  // namespace pdtrack
