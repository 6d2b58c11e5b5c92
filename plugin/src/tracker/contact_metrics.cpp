#include "tracker/contact_metrics.hpp"

#include <algorithm>
#include <stdexcept>

#include "control/trajectory.hpp"
#include "math/quantile.hpp"
#include "pdtrack/human.hpp"
#include "tracker/contact_model.hpp"

namespace pdtrack {
namespace {

constexpr int feet[2] = {left_foot, right_foot};
constexpr size_t point_capacity = 256;
constexpr double desired_contact_m = 0.01;  // a desired sole this close to the floor stands on it

// The centre of a foot's sole in the world, and its lowest corner's height above the floor.
struct Sole {
  Vec3 centre;
  double lowest_m;
};
Sole sole_of(const BodyPose& pose, const CollisionGeometry& g, const FloorFit& floor) {
  Sole s{Vec3(0.0), 1e300};
  for (const Vec3& c : g.sole_m) {
    const Vec3 p = world_point(pose, c);
    s.centre += 0.25 * p;
    s.lowest_m = std::min(s.lowest_m, glm::dot(floor.normal_world, p) - floor.offset_m);
  }
  return s;
}

// The speed of a point along the floor (its velocity less the normal part).
double along_floor(const Vec3& velocity, const Vec3& normal) {
  return glm::length(velocity - glm::dot(velocity, normal) * normal);
}

}  // namespace

void ContactTotals::merge(const ContactTotals& o) {
  ticks += o.ticks;
  foot_contact_ticks += o.foot_contact_ticks;
  penetration_sum_m += o.penetration_sum_m;
  penetration_max_m = std::max(penetration_max_m, o.penetration_max_m);
  skating_ticks += o.skating_ticks;
  desired_skating_ticks += o.desired_skating_ticks;
  skating_sum_m_s += o.skating_sum_m_s;
  desired_skating_sum_m_s += o.desired_skating_sum_m_s;
  self_points += o.self_points;
  root_force_sum += o.root_force_sum;
  root_force_max = std::max(root_force_max, o.root_force_max);
  root_moment_sum_nm += o.root_moment_sum_nm;
  root_force_samples.insert(root_force_samples.end(), o.root_force_samples.begin(), o.root_force_samples.end());
  planned_force_sum_n += o.planned_force_sum_n;
  produced_force_sum_n += o.produced_force_sum_n;
  planned_ticks += o.planned_ticks;
  root_moment_max_nm = std::max(root_moment_max_nm, o.root_moment_max_nm);
}

double ContactTotals::root_force_percentile(double q) const { return quantile(root_force_samples, q); }

ContactMonitor::ContactMonitor(const Tracker& tracker)
    : points_(point_capacity),
      poses_(static_cast<size_t>(tracker.simulated_model().body_count())),
      desired_(static_cast<size_t>(tracker.trajectory_model().body_count())),
      floor_(tracker.motion().floor()),
      weight_n_(tracker.simulated_model().total_mass_kg() * glm::length(tracker.simulated_model().gravity_world())) {
  if (!tracker.contact_mode()) throw std::invalid_argument("contact metrics: the tracker is not in contact mode");
  totals_.tick_s = 1.0 / tracker.motion().rate_hz();
  totals_.root_force_samples.reserve(static_cast<size_t>(tracker.motion().frame_count()));
}

void ContactMonitor::add_tick(const Tracker& tracker) {
  const ContactModel& model = *tracker.motion().contact_model();
  const int n = std::min<int>(tracker.contact_points(points_), static_cast<int>(point_capacity));
  std::array<double, 2> depth{-1.0, -1.0};  // per foot; < 0: not touching the ground
  Vec3 produced(0.0);
  for (int k = 0; k < n; ++k) {
    const ContactPoint& p = points_[static_cast<size_t>(k)];
    if (p.kind == ContactKind::self) ++totals_.self_points;
    if (p.kind != ContactKind::static_world) continue;
    produced += (p.normal_impulse_ns / totals_.tick_s) * p.normal_world;
    for (int f = 0; f < 2; ++f)
      if (p.body == feet[f]) depth[static_cast<size_t>(f)] = std::max(depth[static_cast<size_t>(f)], p.depth_m);
  }
  tracker.read_poses(poses_);
  tracker.motion().desired_poses(tracker.frame(), desired_);
  const double h = totals_.tick_s;
  for (int f = 0; f < 2; ++f) {
    const auto u = static_cast<size_t>(f);
    const Sole now = sole_of(poses_[static_cast<size_t>(feet[f])], model.geometry[static_cast<size_t>(feet[f])], floor_);
    const Sole wanted = sole_of(desired_[static_cast<size_t>(feet[f])],
                                model.desired_geometry[static_cast<size_t>(feet[f])], floor_);
    if (depth[u] >= 0.0) {
      ++totals_.foot_contact_ticks;
      totals_.penetration_sum_m += depth[u];
      totals_.penetration_max_m = std::max(totals_.penetration_max_m, depth[u]);
      if (has_last_) {
        ++totals_.skating_ticks;
        totals_.skating_sum_m_s += along_floor((now.centre - last_sole_[u]) / h, floor_.normal_world);
      }
    }
    if (has_last_ && wanted.lowest_m < desired_contact_m) {
      ++totals_.desired_skating_ticks;
      totals_.desired_skating_sum_m_s += along_floor((wanted.centre - last_desired_sole_[u]) / h, floor_.normal_world);
    }
    last_sole_[u] = now.centre;
    last_desired_sole_[u] = wanted.centre;
  }
  has_last_ = true;
  Vec3 planned(0.0);
  for (const PlannedContact& c : tracker.planned_contacts()) planned += c.force_world_n;
  totals_.planned_force_sum_n += glm::length(planned);
  totals_.produced_force_sum_n += glm::length(produced);
  totals_.planned_ticks += tracker.planned_contacts().empty() ? 0 : 1;
  const RootWrench root = tracker.root_wrench();
  const double force = glm::length(root.force_n) / weight_n_, moment = glm::length(root.moment_about_origin_nm);
  totals_.root_force_sum += force;
  totals_.root_force_max = std::max(totals_.root_force_max, force);
  totals_.root_force_samples.push_back(static_cast<float>(force));
  totals_.root_moment_sum_nm += moment;
  totals_.root_moment_max_nm = std::max(totals_.root_moment_max_nm, moment);
  ++totals_.ticks;
}

}  // namespace pdtrack
