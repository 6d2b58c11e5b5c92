#include "control/floor_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "dynamics/kinematics.hpp"
#include "math/cholesky.hpp"
#include "math/quantile.hpp"
#include "pdtrack/human.hpp"

namespace pdtrack {

std::vector<char> planted_frames(const Trajectory& t, int foot, std::span<const Vec3> points_body,
                                 const FloorFitLimits& limits) {
  const int n = t.frame_count();
  std::vector<double> lowest(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    const BodyPose& pose = t.sample(f).poses[static_cast<size_t>(foot)];
    double z = 1e300;
    for (const Vec3& p : points_body) z = std::min(z, world_point(pose, p).z);
    lowest[static_cast<size_t>(f)] = z;
  }
  // The 5th percentile, not the minimum: a toe-down must not set the band.
  const double low = quantile(lowest, 0.05);
  std::vector<char> planted(static_cast<size_t>(n), 0);
  for (int f = 0; f < n; ++f) {
    const TrajectorySample s = t.sample(f);
    const BodyPose& pose = s.poses[static_cast<size_t>(foot)];
    const BodyVelocity& v = s.velocities[static_cast<size_t>(foot)];
    bool still = lowest[static_cast<size_t>(f)] <= low + limits.planted_band_m;
    for (const Vec3& p : points_body)
      still = still && glm::length(point_velocity(pose, v, world_point(pose, p))) < limits.planted_speed_m_s;
    planted[static_cast<size_t>(f)] = still ? 1 : 0;
  }
  return planted;
}

namespace {

constexpr int feet[2] = {left_foot, right_foot};

struct Plane {
  Vec3 normal = Vec3(0, 0, 1);
  double offset = 0.0;
  double distance(const Vec3& p) const { return glm::dot(normal, p) - offset; }
};

// The sole of a planted foot over one stance: where it stood, and which foot (0 left, 1 right).
struct Corner {
  Vec3 point;
  int foot;
};

// The floor z = a x + b y + c and the feet's height difference d (left
// minus right; each foot's corners are at z + d/2 or z - d/2), by least
// squares over `corners`, with a Gaussian prior on the slopes (a level
// floor, within `slope_prior` in tan): a floor's tilt and the two feet's
// heights are indistinguishable when each foot stays on its own side
// (stepping drills), and a capture floor tilted by degrees is less likely
// than a centimetre between the two ankle markers (docs/contacts.md).
bool fit_floor_and_feet(std::span<const Corner> corners, bool two_feet, Plane& plane, double& difference) {
  if (corners.size() < 2) return false;
  Vec3 mean(0.0);
  for (const Corner& c : corners) mean += c.point / static_cast<double>(corners.size());
  constexpr double noise_m = 0.01, slope_prior = 0.01745;  // a stance between captures to 1 cm; tan(1 degree)
  const int n = two_feet ? 4 : 3;
  double A[16] = {}, r[4] = {};
  for (const Corner& c : corners) {
    const Vec3 p = c.point - mean;
    const double row[4] = {p.x, p.y, 1.0, c.foot == 0 ? 0.5 : -0.5};
    for (int i = 0; i < n; ++i) {
      r[i] += row[i] * p.z;
      for (int j = 0; j < n; ++j) A[i * n + j] += row[i] * row[j];
    }
  }
  const double ridge = (noise_m / slope_prior) * (noise_m / slope_prior);
  A[0] += ridge;
  A[n + 1] += ridge;
  if (!cholesky_solve(std::span<double>(A, 16), std::span<double>(r, 4), static_cast<size_t>(n))) return false;
  plane.normal = glm::normalize(Vec3(-r[0], -r[1], 1.0));
  plane.offset = glm::dot(plane.normal, mean + Vec3(0, 0, r[2]));
  difference = two_feet ? r[3] : 0.0;
  return std::isfinite(plane.offset) && std::isfinite(difference);
}

}  // namespace

SoleFrames estimate_sole_frames(const Model& model, const Trajectory& t, const FloorFitLimits& limits) {
  SoleFrames soles;
  for (int k = 0; k < 2; ++k) {
    const int foot = feet[k];
    const Vec3 points[2] = {Vec3(0.0), Vec3(0, 0, model.body(foot).length_m)};  // the ankle and the toe joint
    const std::vector<char> planted = planted_frames(t, foot, points, limits);
    Vec3 down(0.0);
    for (int f = 0; f < t.frame_count(); ++f)
      if (planted[static_cast<size_t>(f)])
        down += glm::conjugate(t.sample(f).poses[static_cast<size_t>(foot)].world_from_body) * Vec3(0, 0, -1);
    if (glm::length(down) > 1e-9) (k == 0 ? soles.left_down : soles.right_down) = glm::normalize(down);
  }
  return soles;
}

FloorFit fit_floor(std::span<const CollisionGeometry> geometry, const Trajectory& t, const FloorFitLimits& limits) {
  FloorFit fit;
  // The planted sole corners, per foot: world positions and the foot's outward sole normal.
  struct Sample {
    Vec3 point, down;
    int foot, frame;
  };
  std::vector<Sample> samples;
  for (int k = 0; k < 2; ++k) {
    const int foot = feet[k];
    const CollisionGeometry& g = geometry[static_cast<size_t>(foot)];
    const std::vector<char> planted = planted_frames(t, foot, g.sole_m, limits);
    for (int f = 0; f < t.frame_count(); ++f) {
      if (!planted[static_cast<size_t>(f)]) continue;
      ++fit.planted_frames[k];
      const BodyPose& pose = t.sample(f).poses[static_cast<size_t>(foot)];
      for (const Vec3& p : g.sole_m) samples.push_back({world_point(pose, p), pose.world_from_body * g.sole_down, k, f});
    }
  }
  // One observation of the floor per stance, not per frame or per corner:
  // the frames of one planted stretch of a foot see the same spot of floor
  // (hundreds of them would outvote the level-floor prior of
  // fit_floor_and_feet), and the corners of a sole are level by
  // construction (the sole's direction is the planted foot's world down),
  // so they carry no slope, only a bias towards level. Each stance gives
  // the centre of its sole, averaged over its frames.
  std::vector<Corner> corners;
  for (size_t begin = 0; begin < samples.size();) {
    size_t end = begin;
    while (end < samples.size() && samples[end].foot == samples[begin].foot &&
           samples[end].frame - samples[begin].frame == static_cast<int>((end - begin) / 4))
      end += 4;
    Vec3 mean(0.0);
    for (size_t k = begin; k < end; ++k) mean += samples[k].point / static_cast<double>(end - begin);
    corners.push_back({mean, samples[begin].foot});
    begin = end;
  }
  const bool two_feet = fit.planted_frames[0] > 0 && fit.planted_frames[1] > 0;
  Plane plane;
  double difference = 0.0;
  bool fitted = static_cast<int>(corners.size()) >= limits.min_samples &&
                fit_floor_and_feet(corners, two_feet, plane, difference);
  auto distance = [&](const Corner& c) { return plane.distance(c.point) - (c.foot == 0 ? 0.5 : -0.5) * difference; };
  for (int round = 0; fitted && round < 2; ++round) {
    std::vector<Corner> kept;
    for (const Corner& c : corners)
      if (std::abs(distance(c)) <= limits.outlier_m) kept.push_back(c);
    Plane refit;
    double refit_difference = 0.0;
    if (static_cast<int>(kept.size()) < limits.min_samples ||
        !fit_floor_and_feet(kept, two_feet, refit, refit_difference))
      break;
    plane = refit;
    difference = refit_difference;
  }
  // Each sole extended along its normal to meet the plane (half the
  // difference each way; a sole's normal is within a few degrees of the plane's).
  double extension[2] = {0.0, 0.0};
  if (fitted) {
    extension[0] = 0.5 * difference;
    extension[1] = -0.5 * difference;
  }
  auto extended = [&](const Sample& s) { return s.point + extension[s.foot] * s.down; };
  auto lowest_sole = [&](const Plane& from) {
    double lowest = 1e300;
    for (int f = 0; f < t.frame_count(); ++f)
      for (int k = 0; k < 2; ++k) {
        const CollisionGeometry& g = geometry[static_cast<size_t>(feet[k])];
        const BodyPose& pose = t.sample(f).poses[static_cast<size_t>(feet[k])];
        for (const Vec3& p : g.sole_m)
          lowest = std::min(lowest, from.distance(world_point(pose, p + extension[k] * g.sole_down)));
      }
    return lowest;
  };
  if (!fitted) {  // no stance to fit: level, under the lowest sole point
    plane = Plane{Vec3(0, 0, 1), 0.0};
    plane.offset = lowest_sole(plane);
  }
  // The residual per frame, against the final plane and soles.
  double sum2 = 0;
  int used = 0;
  for (const Sample& s : samples) {
    const double d = plane.distance(extended(s));
    if (std::abs(d) > limits.outlier_m) continue;
    sum2 += d * d;
    ++used;
  }
  fit.fitted = fitted;
  fit.normal_world = plane.normal;
  fit.offset_m = plane.offset;
  fit.height_at_origin_m = plane.offset / plane.normal.z;
  fit.tilt_deg = std::acos(std::clamp(plane.normal.z, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  fit.samples = fitted ? used : 0;
  fit.rms_m = fitted && used > 0 ? std::sqrt(sum2 / used) : 0.0;
  fit.sole_extension_m[0] = extension[0];
  fit.sole_extension_m[1] = extension[1];
  fit.lowest_sole_m = lowest_sole(plane);
  return fit;
}

std::string FloorFit::describe() const {
  char text[256];
  if (!fitted) {
    std::snprintf(text, sizeof text, "no stance to fit (%d + %d planted frames): the plane z = %.4f m under the lowest sole",
                  planted_frames[0], planted_frames[1], height_at_origin_m);
    return text;
  }
  std::snprintf(text, sizeof text,
                "plane at z = %.4f m at the origin, tilted %.2f deg, rms %.2f cm over %d sole points (%d + %d planted "
                "frames), soles extended %+.2f / %+.2f cm (left / right); the lowest sole point %.2f cm %s it",
                height_at_origin_m, tilt_deg, 100 * rms_m, samples, planted_frames[0], planted_frames[1],
                100 * sole_extension_m[0], 100 * sole_extension_m[1], 100 * std::abs(lowest_sole_m),
                lowest_sole_m < 0 ? "below" : "above");
  return text;
}

}  // namespace pdtrack
