// The paper's headline results as regression tests on the shared CMU clips,
// through what `pdtrack eval` runs (runner/evaluation.cpp's simulate(): a
// Tracker per clip, method and scale from the clip's first frame, errors of
// every body at every step against theta, means over the clips together):
//  - at original dimensions World Space's mean angular error is below Local Space's;
//  - at x1.1 Linear Compensation's mean linear error is below World Space's.
// The measured values are written below with the command that measures
// them; each must stay within twice its claim's measured margin, and each
// claim must keep at least half its margin.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "control/tracking_metrics.hpp"
#include "control/trajectory.hpp"
#include "pdtrack/tracker.hpp"
#include "test_support.hpp"

namespace pdtrack {
namespace {

// All eight shared CMU clips (both skeleton conventions, 10392 steps a run),
// as docs/results.md's tables: 1.0 s of CPU in a Release build, 3.1 s under
// the sanitizers (Bullet, a system library, runs uninstrumented). Their means,
// from the tables' command
//   build/bin/pdtrack eval ../shared/mocap/cmu --json out.json
// (this test reproduces them to the last digit):
const char* const clip_files[] = {"02_01.bvh",  "02_05.bvh",  "135_03.bvh", "135_04.bvh",
                                  "135_05.bvh", "135_07.bvh", "135_09.bvh", "88_06.bvh"};
constexpr int steps_per_run = 10392;
constexpr double local_angular_deg_x10 = 0.7792313689109567;
constexpr double world_angular_deg_x10 = 0.7218062051379136;
constexpr double world_linear_cm_x11 = 3.770983573035078;
constexpr double lincomp_linear_cm_x11 = 3.01578005531341;

struct Means {
  double angular_deg = 0, linear_cm = 0;
  long long samples = 0;
};

// pdtrack eval's run of each clip, aggregated over the clips in order.
Means evaluate(const std::vector<RetargetedMotion>& clips, ErrorMethod method, double scale) {
  TrackingStats total;
  for (const RetargetedMotion& clip : clips) {
    TrackedMotionOptions options;
    options.scale = scale;
    const auto motion = prepare_motion(clip, options);
    PhysicsWorld world(1.0 / motion->rate_hz(), options.gravity_world_m_s2);
    TrackerSettings settings;  // the defaults: the paper's configuration
    settings.error.method = method;
    Tracker tracker(world, motion, settings);
    const auto bodies = static_cast<size_t>(tracker.simulated_model().body_count());
    std::vector<BodyPose> actual(bodies);
    std::vector<double> angular(bodies), linear(bodies);
    TrackingStats stats;
    for (int step = 0; step < motion->frame_count() - 1; ++step) {
      world.step();
      tracker.read_poses(actual);
      body_errors(tracker.trajectory().sample(tracker.frame()).poses, actual, angular, linear);
      accumulate(tracker.simulated_model(), angular, linear, stats);
    }
    EXPECT_EQ(tracker.status().divergence_events, 0);
    total.merge(stats);
  }
  return {total.all.mean_angular_deg(), total.all.mean_linear_cm(), total.all.n};
}

TEST(HeadlineResults, WorldBeatsLocalAtOriginalSizeAndLinearCompensationBeatsWorldAtX11) {
  PDTRACK_REQUIRE_SHARED();
  std::vector<RetargetedMotion> clips;
  MotionOptions options;
  options.start_s = 0.1;  // pdtrack eval's default trim for BVH clips (docs/results.md)
  for (const char* f : clip_files) clips.push_back(load_motion(test::shared_dir() / "mocap/cmu" / f, options));

  const Means local = evaluate(clips, ErrorMethod::local, 1.0);
  const Means world = evaluate(clips, ErrorMethod::world, 1.0);
  const Means world_x11 = evaluate(clips, ErrorMethod::world, 1.1);
  const Means lincomp_x11 = evaluate(clips, ErrorMethod::linear_compensation, 1.1);
  std::printf("x1.0 mean angular: Local %.17g, World %.17g deg\n", local.angular_deg, world.angular_deg);
  std::printf("x1.1 mean linear: World %.17g, Linear Comp %.17g cm (%lld samples a run)\n", world_x11.linear_cm,
              lincomp_x11.linear_cm, local.samples);
  EXPECT_EQ(local.samples, steps_per_run * 18LL);

  // World's mean angular error below Local's at x1.0.
  const double margin_angular = local_angular_deg_x10 - world_angular_deg_x10;  // 0.0574 deg measured
  EXPECT_LT(world.angular_deg, local.angular_deg - 0.5 * margin_angular);
  EXPECT_NEAR(local.angular_deg, local_angular_deg_x10, 2 * margin_angular);
  EXPECT_NEAR(world.angular_deg, world_angular_deg_x10, 2 * margin_angular);

  // Linear Compensation's mean linear error below World's at x1.1.
  const double margin_linear = world_linear_cm_x11 - lincomp_linear_cm_x11;  // 0.755 cm measured
  EXPECT_LT(lincomp_x11.linear_cm, world_x11.linear_cm - 0.5 * margin_linear);
  EXPECT_NEAR(world_x11.linear_cm, world_linear_cm_x11, 2 * margin_linear);
  EXPECT_NEAR(lincomp_x11.linear_cm, lincomp_linear_cm_x11, 2 * margin_linear);
}

}  // namespace
}  // namespace pdtrack
