#include "control/feedforward_compensation.hpp"

#include <stdexcept>

#include "math/rotation.hpp"

namespace pdtrack {

State feedforward_compensated_configuration(const Model& simulated, std::span<const BodyPose> desired, double beta,
                                            std::span<BodyPose> compensated) {
  State s;
  s.rotation.resize(static_cast<size_t>(simulated.body_count()));
  // The root keeps its desired pose.
  compensated[0] = desired[0];
  s.root_position_world_m = desired[0].origin_world_m;
  s.rotation[0] = desired[0].world_from_body;
  // Regular numbering: a parent's compensated pose is known before its children's.
  for (int i = 1; i < simulated.body_count(); ++i) {
    const auto u = static_cast<size_t>(i);
    const BodyPose& parent = compensated[static_cast<size_t>(simulated.parent(i))];
    BodyPose& pose = compensated[u];
    // The origin follows from the parent's compensated pose and the
    // simulated model's own offset (its dimensions, not the capture's).
    pose.origin_world_m = world_point(parent, simulated.body(i).origin_in_parent_m);
    const Quat& R_theta = desired[u].world_from_body;
    pose.world_from_body = R_theta;  // leaves keep their desired orientation
    if (!simulated.is_leaf(i)) {
      // Fig. 3 on the desired chain: turn body i so that its primary child's
      // joint, drawn from i's compensated origin, lies on the line to that
      // child's desired origin (eq. 7-9, with the compensated origin in
      // place of the measured one).
      const int c = simulated.primary_child(i);
      const Vec3 from = R_theta * simulated.body(c).origin_in_parent_m;  // d_i R_theta e_z for an on-axis child
      const Vec3 to = desired[static_cast<size_t>(c)].origin_world_m - pose.origin_world_m;
      pose.world_from_body = glm::normalize(rotation_between(from, to, beta) * R_theta);  // eq. (9)
    }
    s.rotation[u] = glm::normalize(glm::conjugate(parent.world_from_body) * pose.world_from_body);
  }
  return s;
}

Trajectory feedforward_compensated_trajectory(const Model& simulated, const Trajectory& desired, double beta) {
  if (desired.body_count() != simulated.body_count())
    throw std::invalid_argument("feed-forward compensation: the simulated model has " +
                                std::to_string(simulated.body_count()) + " bodies, the desired motion " +
                                std::to_string(desired.body_count()));
  const int n = desired.frame_count();
  std::vector<State> frames;
  frames.reserve(static_cast<size_t>(n));
  std::vector<BodyPose> compensated(static_cast<size_t>(simulated.body_count()));
  for (int k = 0; k < n; ++k)
    frames.push_back(feedforward_compensated_configuration(simulated, desired.sample(k).poses, beta, compensated));
  // Differentiated like theta (eq. 13): its velocities and the feed-forward
  // acceleration are those of theta* itself.
  return Trajectory(simulated, std::move(frames), desired.rate_hz(), desired.differences());
}

}  // namespace pdtrack
