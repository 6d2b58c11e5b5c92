#pragma once
// The paper's tracking measurements (sec. 4.1 and 5): per body and step, the
// linear error (cm, distance between desired and actual body origins) and
// the angular error (degrees, the single axis-angle rotation between desired
// and actual orientations), all in the world frame and always against theta
// (never theta'); aggregated as mean and max over all bodies and over the leaves.
#include <span>

#include "dynamics/kinematics.hpp"
#include "pdtrack/model.hpp"

namespace pdtrack {

struct ErrorStats {
  long long n = 0;
  double sum_angular_deg = 0, sum_linear_cm = 0;
  double max_angular_deg = 0, max_linear_cm = 0;

  void add(double angular_deg, double linear_cm);
  // Appends another run's samples (sums in a fixed order keep results
  // bit-identical however the runs were scheduled).
  void merge(const ErrorStats& other);
  double mean_angular_deg() const { return n ? sum_angular_deg / static_cast<double>(n) : 0.0; }
  double mean_linear_cm() const { return n ? sum_linear_cm / static_cast<double>(n) : 0.0; }
};

struct TrackingStats {
  ErrorStats all, leaf;
  void merge(const TrackingStats& other) {
    all.merge(other.all);
    leaf.merge(other.leaf);
  }
};

// Per-body errors of `actual` against `desired` (body_count entries each).
void body_errors(std::span<const BodyPose> desired, std::span<const BodyPose> actual, std::span<double> angular_deg,
                 std::span<double> linear_cm);

// Adds one step's per-body errors to `stats` (all bodies; the model's leaves).
void accumulate(const Model& model, std::span<const double> angular_deg, std::span<const double> linear_cm,
                TrackingStats& stats);

}  // namespace pdtrack
