#include "tracker/contact_model.hpp"

#include "control/floor_fit.hpp"
#include "control/trajectory.hpp"
#include "pdtrack/human.hpp"

namespace pdtrack {

ContactModel make_contact_model(const Model& original, const Model& simulated, const Trajectory& trajectory,
                                const Skeleton& skeleton, double scale, const ContactSettings& settings,
                                std::vector<State>& planted_motion) {
  ContactModel c;
  c.soles = estimate_sole_frames(original, trajectory);
  c.desired_geometry = collision_geometry(original, settings.shapes, c.soles);
  c.floor = fit_floor(c.desired_geometry, trajectory);
  // Both feet on the plane: the soles as the fit extended them.
  c.soles.left_extension_m = c.floor.sole_extension_m[0];
  c.soles.right_extension_m = c.floor.sole_extension_m[1];
  c.desired_geometry = collision_geometry(original, settings.shapes, c.soles);
  c.geometry = collision_geometry(simulated, settings.shapes, c.soles);
  planted_motion.clear();
  if (settings.plant_feet)
    planted_motion = plant_feet(original, trajectory, c.desired_geometry, c.floor, FootPlantLimits{}, &c.plants);
  // The pairs the desired motion brings into penetration: of the motion tracked.
  const bool planted = !planted_motion.empty();
  c.self_collision = self_collision_table(
      simulated, c.geometry, rest_state(simulated, skeleton, scale),
      [&](int n) -> const State& { return planted ? planted_motion[static_cast<size_t>(n)] : trajectory.state(n); },
      trajectory.frame_count(), settings);
  return c;
}

}  // namespace pdtrack
