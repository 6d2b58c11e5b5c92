#include "tracker/capture_residual.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "control/contact_distribution.hpp"
#include "control/trajectory.hpp"
#include "dynamics/rnea.hpp"
#include "math/quantile.hpp"
#include "pdtrack/physics_world.hpp"
#include "pdtrack/settings.hpp"
#include "tracker/contact_model.hpp"

namespace pdtrack {
namespace {

constexpr int max_corners = 16;  // every sole's four corners: two feet, room for more soles

// The desired soles' corners within `within_m` of the floor, as contacts on it.
int corners_near_floor(const ContactModel& contact, std::span<const BodyPose> poses, const FloorFit& floor,
                       double within_m, double friction, std::span<PlannedContact> out) {
  int count = 0;
  for (size_t body = 0; body < contact.desired_geometry.size(); ++body) {
    if (!contact.desired_geometry[body].has_sole) continue;
    for (const Vec3& corner : contact.desired_geometry[body].sole_m) {
      const Vec3 p = world_point(poses[body], corner);
      const double height_m = glm::dot(floor.normal_world, p) - floor.offset_m;
      if (height_m > within_m || count == static_cast<int>(out.size())) continue;
      // On the floor under the corner: the capture's sole may hover or sink a little.
      out[static_cast<size_t>(count++)] =
          PlannedContact{static_cast<int>(body), p - height_m * floor.normal_world, floor.normal_world, friction, Vec3(0.0)};
    }
  }
  return count;
}

}  // namespace

double CaptureResidual::force_mean() const {
  double sum = 0.0;
  for (const float f : force_fraction_bw) sum += f;
  return frames() > 0 ? sum / frames() : 0.0;
}

double CaptureResidual::force_percentile(double q) const { return quantile(force_fraction_bw, q); }

double CaptureResidual::force_max() const {
  return force_fraction_bw.empty() ? 0.0 : *std::max_element(force_fraction_bw.begin(), force_fraction_bw.end());
}

void CaptureResidual::add(const CaptureResidual& other) {
  force_fraction_bw.insert(force_fraction_bw.end(), other.force_fraction_bw.begin(), other.force_fraction_bw.end());
  moment_sum_nm += other.moment_sum_nm;
  frames_without_contact += other.frames_without_contact;
}

CaptureResidual capture_residual(const TrackedMotion& motion, double within_m) {
  const ContactModel* contact = motion.contact_model();
  if (!contact) throw std::invalid_argument("capture residual: the motion is not in contact mode");
  if (!(within_m >= 0.0)) throw std::invalid_argument("capture residual: within_m must be >= 0");
  const Model& model = motion.trajectory_model();
  const Trajectory& theta = motion.trajectory();
  const FloorFit floor = motion.floor();
  const double friction = Ground{}.material.friction * motion.options().contact.sole.friction;
  const double weight_n = model.total_mass_kg() * glm::length(model.gravity_world());
  RneaWorkspace rnea_workspace(model);
  std::vector<double> tau(static_cast<size_t>(model.dof()));
  ContactDistributionWorkspace distribution(max_corners);
  std::array<PlannedContact, max_corners> corners{};
  CaptureResidual out;
  out.force_fraction_bw.reserve(static_cast<size_t>(theta.frame_count()));
  for (int n = 0; n < theta.frame_count(); ++n) {
    const TrajectorySample s = theta.sample(n);
    rnea(model, *s.state, s.acceleration, rnea_workspace, tau);  // its root block: [moment; force], world
    const int count = corners_near_floor(*contact, s.poses, floor, within_m, friction, corners);
    if (count == 0) ++out.frames_without_contact;
    const std::span<PlannedContact> near = std::span(corners).first(static_cast<size_t>(count));
    const DistributionResult left = distribute_root_wrench(near, s.poses[0].origin_world_m, block3(tau, 0), block3(tau, 3),
                                                           ContactControl{}.regularization, ConeCut{}, distribution);
    out.force_fraction_bw.push_back(static_cast<float>(glm::length(left.residual_force_n) / weight_n));
    out.moment_sum_nm += glm::length(left.residual_moment_nm);
  }
  return out;
}

}  // namespace pdtrack
