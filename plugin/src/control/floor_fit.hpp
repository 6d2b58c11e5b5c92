#pragma once
// Where a clip's floor is, from its own feet (docs/contacts.md).
//
// The lowest point over a clip is the wrong estimate: crouches and toe-downs
// take a foot 1.5-5 cm below the stance feet, and some captures' floors tilt
// by a fraction of a degree. So:
//  1. a foot is planted in a frame when it is still (its ankle and toe joint
//     slower than `planted_speed`) and low (within `planted_band` of that
//     foot's low height over the clip);
//  2. each foot's sole direction is the mean world down in the foot's frame
//     over its planted frames (the clip's ankle-to-toe axis tilts and rolls
//     by 10-25 degrees against the floor; the sole must not);
//  3. the floor is the least-squares plane through the soles of the
//     planted feet, one observation per stance, with the two feet's height
//     difference (the capture's ankle markers) and a level-floor prior,
//     refitted twice without the corners farther than `outlier` from it
//     (a heel that rises while the toe stays down).
#include <span>
#include <vector>

#include "control/trajectory.hpp"
#include "model/collision_geometry.hpp"
#include "pdtrack/contact.hpp"

namespace pdtrack {

struct FloorFitLimits {
  double planted_speed_m_s = 0.2;
  double planted_band_m = 0.04;
  double outlier_m = 0.02;
  int min_samples = 2;  // stances (with the level prior, two determine a plane); fewer: FloorFit::fitted = false
};

// Frames (one flag each) where the points of `foot` given in its frame are
// all still and low: slower than planted_speed_m_s, and within
// planted_band_m of their low height over the clip (its 5th percentile).
std::vector<char> planted_frames(const Trajectory& trajectory, int foot, std::span<const Vec3> points_body,
                                 const FloorFitLimits& limits);

// The sole direction of each foot (for collision_geometry), from the
// desired motion on the model it was captured for.
SoleFrames estimate_sole_frames(const Model& model, const Trajectory& trajectory, const FloorFitLimits& limits = {});

// The floor under the soles of `geometry` (the collision geometry of the
// trajectory's model, with the soles above) over the desired motion.
FloorFit fit_floor(std::span<const CollisionGeometry> geometry, const Trajectory& trajectory,
                   const FloorFitLimits& limits = {});

}  // namespace pdtrack
