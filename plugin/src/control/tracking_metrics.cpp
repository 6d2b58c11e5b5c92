#include "control/tracking_metrics.hpp"
#include "math/rotation.hpp"

#include <algorithm>
#include <numbers>

namespace pdtrack {

void ErrorStats::add(double angular_deg, double linear_cm) {
  ++n;
  sum_angular_deg += angular_deg;
  sum_linear_cm += linear_cm;
  max_angular_deg = std::max(max_angular_deg, angular_deg);
  max_linear_cm = std::max(max_linear_cm, linear_cm);
}

void ErrorStats::merge(const ErrorStats& o) {
  n += o.n;
  sum_angular_deg += o.sum_angular_deg;
  sum_linear_cm += o.sum_linear_cm;
  max_angular_deg = std::max(max_angular_deg, o.max_angular_deg);
  max_linear_cm = std::max(max_linear_cm, o.max_linear_cm);
}

void body_errors(std::span<const BodyPose> desired, std::span<const BodyPose> actual, std::span<double> angular_deg,
                 std::span<double> linear_cm) {
  for (size_t i = 0; i < desired.size(); ++i) {
    angular_deg[i] = angle_between_rad(desired[i].world_from_body, actual[i].world_from_body) * (180.0 / std::numbers::pi);
    linear_cm[i] = 100.0 * glm::length(desired[i].origin_world_m - actual[i].origin_world_m);
  }
}

void accumulate(const Model& model, std::span<const double> angular_deg, std::span<const double> linear_cm,
                TrackingStats& stats) {
  for (size_t i = 0; i < angular_deg.size(); ++i) stats.all.add(angular_deg[i], linear_cm[i]);
  for (int i : model.leaves())
    stats.leaf.add(angular_deg[static_cast<size_t>(i)], linear_cm[static_cast<size_t>(i)]);
}

}  // namespace pdtrack
