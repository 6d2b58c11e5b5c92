#pragma once
// The contact half of a TrackedMotion (pdtrack/tracked_motion.hpp): what
// contact mode needs from the clip, computed once when the motion is
// prepared and shared by every tracker of it (docs/contacts.md).
#include <vector>

#include "control/foot_plants.hpp"
#include "model/collision_geometry.hpp"
#include "pdtrack/state.hpp"
#include "physics/self_collision.hpp"
#include "pdtrack/contact.hpp"

namespace pdtrack {

class Trajectory;
struct Skeleton;

struct ContactModel {
  SoleFrames soles;                              // from the desired motion's planted feet
  std::vector<CollisionGeometry> geometry;       // the simulated model's shapes (at its scale)
  std::vector<CollisionGeometry> desired_geometry;  // the same for the trajectory's model (scale 1)
  SelfCollisionTable self_collision;
  FloorFit floor;                                // under the desired motion's planted soles
  FootPlantReport plants;  // ContactSettings::plant_feet: what the clean-up changed (zeros without it)
};

// `simulated` tracks `trajectory`, which was built on `original`; the rest
// pose is `skeleton`'s at `scale`.
// With settings.plant_feet, `planted_motion` gets the trajectory's
// configurations with the feet planted (control/foot_plants.hpp), the
// motion to track; the self-collision scan runs over them. Without it, it
// is left empty.
ContactModel make_contact_model(const Model& original, const Model& simulated, const Trajectory& trajectory,
                                const Skeleton& skeleton, double scale, const ContactSettings& settings,
                                std::vector<State>& planted_motion);

}  // namespace pdtrack
