#pragma once
// An orbit camera for the Z-up world (pdtrack's convention): it looks at a
// target from yaw/pitch/distance, the target following the character's
// pelvis on the ground plane plus a user pan offset.
#include <glm/glm.hpp>

namespace sandbox {

struct Ray {
  glm::dvec3 origin_world_m;
  glm::dvec3 direction_world;  // unit
};

class OrbitCamera {
 public:
  // Drag deltas in pixels of a window `height_px` tall.
  void orbit(double dx_px, double dy_px);
  void pan(double dx_px, double dy_px, double height_px);
  void zoom(double wheel_steps);
  void reset();

  // Where the camera looks before the pan offset (e.g. the pelvis on the ground).
  void set_follow_point(const glm::dvec3& point_world_m) { follow_world_m_ = point_world_m; }
  const glm::dvec3& follow_point_world_m() const { return follow_world_m_; }
  glm::dvec3 target_world_m() const { return follow_world_m_ + pan_world_m_; }
  glm::dvec3 eye_world_m() const;

  // Moves the image sideways (in NDC x) so that the target shows at the
  // centre of the part of the window the panel leaves free.
  void set_lens_shift(double ndc_x) { lens_shift_ndc_x_ = ndc_x; }

  glm::mat4 view_from_world() const;
  glm::mat4 clip_from_view(double aspect) const;
  double near_m() const { return 0.05; }
  double far_m() const { return 60.0; }

  // The ray through a pixel (origin top-left, as GLFW reports the cursor).
  Ray ray_through(double x_px, double y_px, double width_px, double height_px) const;

 private:
  // Azimuth of the eye about +z from +x: pi/2 is in front of a character
  // facing +y; a little more puts it slightly to the character's left (-x).
  double yaw_rad_ = 1.85;
  double pitch_rad_ = 0.18;  // elevation of the eye
  double distance_m_ = 3.3;
  double fov_y_rad_ = 0.7;
  glm::dvec3 follow_world_m_{0.0, 0.0, 0.85};
  glm::dvec3 pan_world_m_{0.0};
  double lens_shift_ndc_x_ = 0.0;
};

}  // namespace sandbox
