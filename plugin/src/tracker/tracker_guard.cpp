#include "tracker/tracker_guard.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "tracker/tracker_guard_limits.hpp"

namespace pdtrack::guard {
namespace {

using Limits = TrackerGuardLimits;

// False for NaN and infinities too: every comparison with NaN is false.
// Written with & rather than && so that the loops below stay branch-free.
inline bool within(double v, double limit) { return std::abs(v) <= limit; }
inline bool within(const Vec3& v, double limit) {
  return within(v.x, limit) & within(v.y, limit) & within(v.z, limit);
}
// Any non-zero finite quaternion is a rotation once normalised; zero or huge ones are not.
inline bool rotation_ok(const Quat& q) {
  const double n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  return (n > 1e-12) & (n <= std::numeric_limits<double>::max());
}

bool all_within(std::span<const double> values, double limit) {
  bool ok = true;
  for (double v : values) ok &= within(v, limit);
  return ok;
}

bool state_ok(const State& s) {
  bool ok = within(s.root_position_world_m, Limits::position_m);
  for (const Quat& q : s.rotation) ok &= rotation_ok(q);
  return ok & all_within(s.velocity, Limits::velocity);
}

bool world_ok(std::span<const BodyPose> poses, std::span<const BodyVelocity> velocities) {
  bool ok = true;
  for (const BodyPose& p : poses) ok &= rotation_ok(p.world_from_body) & within(p.origin_world_m, Limits::position_m);
  for (const BodyVelocity& v : velocities)
    ok &= within(v.omega_world, Limits::velocity) & within(v.origin_velocity_world, Limits::velocity);
  return ok;
}

}  // namespace

long long first_bad_value(std::span<const double> values, double limit) {
  if (all_within(values, limit)) return -1;
  for (size_t k = 0; k < values.size(); ++k)
    if (!within(values[k], limit)) return static_cast<long long>(k);
  return -1;
}

std::string describe(const char* what, long long k, double v) {
  char line[160];
  std::snprintf(line, sizeof line, "%s[%lld] = %g", what, k, v);
  return line;
}

std::string check_state(const char* what, const State& s) {
  if (state_ok(s)) return {};
  const Vec3& p = s.root_position_world_m;
  for (int k = 0; k < 3; ++k)
    if (!within(p[k], Limits::position_m)) return describe((std::string(what) + " root position").c_str(), k, p[k]);
  for (size_t i = 0; i < s.rotation.size(); ++i) {
    const Quat& q = s.rotation[i];
    if (!rotation_ok(q)) {
      char line[200];
      std::snprintf(line, sizeof line, "%s rotation[%zu] = (%g, %g, %g, %g)", what, i, q.w, q.x, q.y, q.z);
      return line;
    }
  }
  const long long k = first_bad_value(s.velocity, Limits::velocity);
  return describe((std::string(what) + " velocity").c_str(), k, s.velocity[static_cast<size_t>(k)]);
}

std::string check_world(const char* what, std::span<const BodyPose> poses, std::span<const BodyVelocity> velocities) {
  if (world_ok(poses, velocities)) return {};
  for (size_t i = 0; i < poses.size(); ++i) {
    if (!rotation_ok(poses[i].world_from_body) || !within(poses[i].origin_world_m, Limits::position_m))
      return describe((std::string(what) + " world pose of body").c_str(), static_cast<long long>(i),
                      poses[i].origin_world_m.x);
  }
  for (size_t i = 0; i < velocities.size(); ++i) {
    if (!within(velocities[i].omega_world, Limits::velocity) ||
        !within(velocities[i].origin_velocity_world, Limits::velocity))
      return describe((std::string(what) + " world velocity of body").c_str(), static_cast<long long>(i),
                      glm::length(velocities[i].omega_world) + glm::length(velocities[i].origin_velocity_world));
  }
  return {};
}

std::string check_sample(const TrajectorySample& d) {
  std::string bad = check_state("target", *d.state);
  if (!bad.empty()) return bad;
  const long long k = first_bad_value(d.acceleration, Limits::acceleration);
  if (k >= 0) return describe("target acceleration", k, d.acceleration[static_cast<size_t>(k)]);
  return check_world("target", d.poses, d.velocities);
}

}  // namespace pdtrack::guard
