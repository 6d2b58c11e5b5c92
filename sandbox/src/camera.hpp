#pragma once
// An orbit camera for the Z-up world (pdtrack's convention): it looks at a
// target from yaw/pitch/distance, the target following the character's
// pelvis on the ground plane plus a user pan offset.
#include <string_view>

#include <glm/glm.hpp>

namespace sandbox {

// Where the camera starts (and Home puts it back): the orbit's angles and
// distance, and the height above the floor of the point it follows.
struct CameraStart {
  double yaw_rad = 1.85;  // azimuth of the eye about +z from +x (pi/2: in front of a character facing +y)
  double pitch_rad = 0.18;
  double distance_m = 3.3;
  double follow_height_m = 0.85;  // above the floor, under the desired pelvis
};
// "YAW:PITCH:DISTANCE:HEIGHT" (degrees, degrees, m, m); throws
// std::invalid_argument naming the text when it is not that.
CameraStart parse_camera_start(std::string_view text);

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
  void reset();  // back to the start (set_start), the pan undone
  void set_start(const CameraStart& start);
  const CameraStart& start() const { return start_; }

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
  CameraStart start_;
  // Azimuth of the eye about +z from +x: pi/2 is in front of a character
  // facing +y; a little more puts it slightly to the character's left (-x).
  double yaw_rad_ = start_.yaw_rad;
  double pitch_rad_ = start_.pitch_rad;  // elevation of the eye
  double distance_m_ = start_.distance_m;
  double fov_y_rad_ = 0.7;
  glm::dvec3 follow_world_m_{0.0, 0.0, 0.85};
  glm::dvec3 pan_world_m_{0.0};
  double lens_shift_ndc_x_ = 0.0;
};

}  // namespace sandbox
