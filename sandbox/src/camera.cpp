#include "camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

namespace sandbox {

void OrbitCamera::orbit(double dx_px, double dy_px) {
  yaw_rad_ -= 0.008 * dx_px;
  pitch_rad_ = std::clamp(pitch_rad_ + 0.008 * dy_px, -0.2, 1.5);
}

void OrbitCamera::pan(double dx_px, double dy_px, double height_px) {
  // Move the target in the view plane by as many metres as the drag covers
  // at the target's distance, so that the grabbed point stays under the cursor.
  const double metres_per_px = 2.0 * distance_m_ * std::tan(fov_y_rad_ / 2) / std::max(height_px, 1.0);
  const glm::dvec3 forward = glm::normalize(target_world_m() - eye_world_m());
  const glm::dvec3 right = glm::normalize(glm::cross(forward, glm::dvec3(0, 0, 1)));
  const glm::dvec3 up = glm::cross(right, forward);
  pan_world_m_ += metres_per_px * (-dx_px * right + dy_px * up);
}

void OrbitCamera::zoom(double wheel_steps) { distance_m_ = std::clamp(distance_m_ * std::pow(0.9, wheel_steps), 0.5, 30.0); }

void OrbitCamera::reset() {
  const double shift = lens_shift_ndc_x_;
  const CameraStart start = start_;
  *this = OrbitCamera{};
  set_start(start);
  lens_shift_ndc_x_ = shift;
}

void OrbitCamera::set_start(const CameraStart& start) {
  start_ = start;
  yaw_rad_ = start.yaw_rad;
  pitch_rad_ = std::clamp(start.pitch_rad, -0.2, 1.5);
  distance_m_ = std::clamp(start.distance_m, 0.5, 30.0);
}

CameraStart parse_camera_start(std::string_view text) {
  const std::string t(text);
  double yaw_deg = 0, pitch_deg = 0, distance = 0, height = 0;
  char tail = 0;
  if (std::sscanf(t.c_str(), "%lf:%lf:%lf:%lf%c", &yaw_deg, &pitch_deg, &distance, &height, &tail) != 4 ||
      !(distance > 0))
    throw std::invalid_argument("--camera: '" + t + "' is not YAW:PITCH:DISTANCE:HEIGHT (degrees, m; distance > 0)");
  constexpr double rad = std::numbers::pi / 180.0;
  return {yaw_deg * rad, pitch_deg * rad, distance, height};
}

glm::dvec3 OrbitCamera::eye_world_m() const {
  const glm::dvec3 dir(std::cos(pitch_rad_) * std::cos(yaw_rad_), std::cos(pitch_rad_) * std::sin(yaw_rad_),
                       std::sin(pitch_rad_));
  return target_world_m() + distance_m_ * dir;
}

glm::mat4 OrbitCamera::view_from_world() const {
  return glm::mat4(glm::lookAt(eye_world_m(), target_world_m(), glm::dvec3(0, 0, 1)));
}

glm::mat4 OrbitCamera::clip_from_view(double aspect) const {
  glm::dmat4 p = glm::perspective(fov_y_rad_, aspect, near_m(), far_m());
  p[2][0] = -lens_shift_ndc_x_;  // x_ndc += shift (w_clip = -z_view)
  return glm::mat4(p);
}

Ray OrbitCamera::ray_through(double x_px, double y_px, double width_px, double height_px) const {
  const double ndc_x = 2.0 * x_px / width_px - 1.0, ndc_y = 1.0 - 2.0 * y_px / height_px;
  const glm::dmat4 world_from_clip =
      glm::inverse(glm::dmat4(clip_from_view(width_px / height_px)) * glm::dmat4(view_from_world()));
  const glm::dvec4 near_h = world_from_clip * glm::dvec4(ndc_x, ndc_y, -1.0, 1.0);
  const glm::dvec4 far_h = world_from_clip * glm::dvec4(ndc_x, ndc_y, 1.0, 1.0);
  const glm::dvec3 near_p = glm::dvec3(near_h) / near_h.w, far_p = glm::dvec3(far_h) / far_h.w;
  return {near_p, glm::normalize(far_p - near_p)};
}

}  // namespace sandbox
