#pragma once
// Planted feet that stay planted, flat on the floor: contact mode's optional
// clean-up of the desired motion (footskate clean-up after Kovar, Schreiner
// and Gleicher 2002; docs/contact-control.md, "Planted feet").
//
// A capture's planted foot drifts by centimetres and sinks below the floor
// fitted to it (the CMU clips' lowest sole point is 2.2-4.5 cm under it,
// docs/contacts.md), and its sole tilts by degrees: a contact-aware
// controller tracking it holds a foot on the ground where the capture's has
// moved on, or presses it into the floor. Here each stance of each foot
// (the floor fit's planted frames: still and low, at least `min_frames`)
// gets one pose, the foot's at the stance's stillest frame turned flat onto
// the floor; the desired foot is held there through the stance and blended
// back to the capture's over `blend_s` on either side; any other frame whose
// sole goes below the floor is lifted onto it. The leg follows by an
// analytic two-bone IK from the desired hip (the pelvis and the rest of the
// body are untouched), the foot taking the planted orientation.
#include <span>
#include <string>
#include <vector>

#include "control/floor_fit.hpp"
#include "control/trajectory.hpp"
#include "model/collision_geometry.hpp"
#include "pdtrack/contact.hpp"
#include "pdtrack/motion.hpp"

namespace pdtrack {

struct FootPlantLimits {
  FloorFitLimits planted;  // which frames are planted: the floor fit's own rule
  int min_frames = 5;      // shorter planted stretches are not stances
  double blend_s = 0.1;    // the ramp from the capture's foot to the planted one, each side
  double smoothing_hz = MotionOptions{}.lowpass_hz;  // the corrections low-passed as the paper's capture
  int lift_passes = 4;     // what the smoothing leaves below the floor lifted again, this many times
};

// What the clean-up did, for the report.
struct FootPlantReport {
  int stances[2] = {0, 0};          // left, right
  int frames_changed = 0;           // frames where a leg moved
  double max_ankle_shift_m = 0.0;   // the largest move of an ankle goal from the capture's ankle
  double max_miss_m = 0.0;          // the farthest an ankle ended from its goal (out of the leg's reach)
  double mean_leg_change_deg = 0.0;  // mean world-orientation change of the six leg bodies, over all frames
  double max_leg_change_deg = 0.0;
  // The cleaned motion's distance from the capture in the Tables' form (the
  // mean over every body and frame, as the tracking errors are measured):
  // the world orientation change and the body origin's displacement.
  double mean_change_deg = 0.0, mean_change_cm = 0.0;
  std::string describe() const;
};

// The trajectory's configurations with the feet planted (same length and
// rate), on `model` (the trajectory's), over the floor `floor`, the soles
// those of `geometry` (the trajectory model's collision geometry).
std::vector<State> plant_feet(const Model& model, const Trajectory& trajectory,
                              std::span<const CollisionGeometry> geometry, const FloorFit& floor,
                              const FootPlantLimits& limits = {}, FootPlantReport* report = nullptr);

}  // namespace pdtrack
