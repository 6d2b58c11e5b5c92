#include "control/foot_plants.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "dynamics/kinematics.hpp"
#include "math/rotation.hpp"
#include "motion/lowpass.hpp"
#include "pdtrack/human.hpp"

namespace pdtrack {
namespace {

constexpr int feet[2] = {left_foot, right_foot};
constexpr int thighs[2] = {left_thigh, right_thigh};
constexpr int shanks[2] = {left_shank, right_shank};

struct Stance {
  int first = 0, last = 0;  // planted frames, inclusive
  BodyPose foot;            // the planted foot, flat on the floor
};

Vec3 sole_centre_body(const CollisionGeometry& g) {
  return 0.25 * (g.sole_m[0] + g.sole_m[1] + g.sole_m[2] + g.sole_m[3]);
}

double height_above(const FloorFit& floor, const Vec3& p_world) {
  return glm::dot(floor.normal_world, p_world) - floor.offset_m;
}

double lowest_corner_m(const BodyPose& foot, const CollisionGeometry& g, const FloorFit& floor) {
  double h = 1e300;
  for (const Vec3& p : g.sole_m) h = std::min(h, height_above(floor, world_point(foot, p)));
  return h;
}

// The foot turned about its sole's centre until the sole lies flat, then
// moved along the normal until it lies on the floor.
BodyPose flat_on_floor(const BodyPose& foot, const CollisionGeometry& g, const FloorFit& floor) {
  const Quat turn = rotation_between(foot.world_from_body * g.sole_down, -floor.normal_world);
  const Vec3 centre_body = sole_centre_body(g), centre_world = world_point(foot, centre_body);
  BodyPose flat{glm::normalize(turn * foot.world_from_body), Vec3(0.0)};
  flat.origin_world_m = centre_world - flat.world_from_body * centre_body;
  flat.origin_world_m -= height_above(floor, world_point(flat, centre_body)) * floor.normal_world;
  return flat;
}

// The stances of one foot: the planted stretches of at least min_frames, each
// planted where the foot was stillest (its sole centre slowest).
std::vector<Stance> stances_of(const Trajectory& t, int side, const CollisionGeometry& g, const FloorFit& floor,
                               const FootPlantLimits& limits) {
  const int foot = feet[side];
  const std::vector<char> planted = planted_frames(t, foot, g.sole_m, limits.planted);
  std::vector<Stance> stances;
  const int n = t.frame_count();
  for (int a = 0; a < n;) {
    if (!planted[static_cast<size_t>(a)]) { ++a; continue; }
    int b = a;
    while (b + 1 < n && planted[static_cast<size_t>(b) + 1]) ++b;
    if (b - a + 1 >= limits.min_frames) {
      int still = a;
      double slowest = 1e300;
      for (int f = a; f <= b; ++f) {
        const TrajectorySample s = t.sample(f);
        const BodyPose& pose = s.poses[static_cast<size_t>(foot)];
        const BodyVelocity& v = s.velocities[static_cast<size_t>(foot)];
        const double speed = glm::length(point_velocity(pose, v, world_point(pose, sole_centre_body(g))));
        if (speed < slowest) slowest = speed, still = f;
      }
      stances.push_back({a, b, flat_on_floor(t.sample(still).poses[static_cast<size_t>(foot)], g, floor)});
    }
    a = b + 1;
  }
  return stances;
}

// How much of stance s frame f takes: 1 inside it, a smoothstep down to 0
// over `blend` frames either side.
double weight(const Stance& s, int f, int blend) {
  if (f >= s.first && f <= s.last) return 1.0;
  const int d = f < s.first ? s.first - f : f - s.last;
  if (d >= blend) return 0.0;
  const double x = 1.0 - static_cast<double>(d) / blend;
  return x * x * (3.0 - 2.0 * x);
}

// Where foot `side` goes at frame f, before the lift onto the floor: the
// capture's pose blended towards the stances near f (their weighted mean
// where two overlap, so that the goal never jumps from one to the next).
BodyPose foot_goal(const BodyPose& captured, std::span<const Stance> stances, int f, int blend) {
  double w_max = 0.0, w_sum = 0.0;
  Vec3 origin_sum(0.0);
  const Stance* heaviest = nullptr;
  for (const Stance& s : stances) {
    const double w = weight(s, f, blend);
    if (w <= 0.0) continue;
    w_sum += w;
    origin_sum += w * s.foot.origin_world_m;
    if (w > w_max) w_max = w, heaviest = &s;
  }
  BodyPose goal = captured;
  if (heaviest) {
    Quat target = heaviest->foot.world_from_body;
    for (const Stance& s : stances)  // the other overlapping stance, in its share
      if (&s != heaviest && weight(s, f, blend) > 0.0)
        target = slerp_short(target, s.foot.world_from_body, weight(s, f, blend) / w_sum);
    goal.world_from_body = slerp_short(captured.world_from_body, target, w_max);
    goal.origin_world_m = captured.origin_world_m + w_max * (origin_sum / w_sum - captured.origin_world_m);
  }
  return goal;
}

// The change from the capture's foot to the goal: the origin's offset and
// the world rotation (a rotation vector), six numbers.
void correction(const BodyPose& captured, const BodyPose& goal, double* out) {
  const Vec3 d = goal.origin_world_m - captured.origin_world_m;
  const Vec3 r = rotation_vector(goal.world_from_body * glm::conjugate(captured.world_from_body));
  for (int i = 0; i < 3; ++i) out[i] = d[i], out[3 + i] = r[i];
}

BodyPose corrected(const BodyPose& captured, const double* c) {
  return {glm::normalize(quat_from_rotation_vector(Vec3(c[3], c[4], c[5])) * captured.world_from_body),
          captured.origin_world_m + Vec3(c[0], c[1], c[2])};
}

// The joint rotation parent_from_body that keeps a joint consistent when its
// parent's and its body's world orientations change from (qp, qc) to (qp2, qc2).
Quat joint_rotation(const Quat& rotation, const Quat& qp, const Quat& qc, const Quat& qp2, const Quat& qc2) {
  return glm::normalize(rotation * glm::conjugate(qc) * qp * glm::conjugate(qp2) * qc2);
}

// The angle about the unit `axis` through `knee` that takes the ankle to
// `distance_m` from the hip, nearest to no turn; the nearest reachable
// distance when it is out of reach. Rotating u = ankle - knee by a about the
// axis, v . u(a) = C + A cos a + B sin a (v = hip - knee), and the distance
// |v - u(a)|^2 = |v|^2 + |u|^2 - 2 v . u(a) fixes v . u(a).
double hinge_angle_rad(const Vec3& hip, const Vec3& knee, const Vec3& ankle, const Vec3& axis, double distance_m) {
  const Vec3 v = hip - knee, u = ankle - knee;
  const Vec3 u_along = glm::dot(u, axis) * axis, u_across = u - u_along;
  const double C = glm::dot(v, u_along), A = glm::dot(v, u_across), B = glm::dot(v, glm::cross(axis, u_across));
  const double amplitude = std::hypot(A, B);
  if (amplitude < 1e-12) return 0.0;  // the ankle on the axis: turning it changes nothing
  const double wanted = 0.5 * (glm::dot(v, v) + glm::dot(u, u) - distance_m * distance_m);
  const double phase = std::atan2(B, A), spread = std::acos(std::clamp((wanted - C) / amplitude, -1.0, 1.0));
  auto wrapped = [](double a) { return std::remainder(a, 2.0 * std::numbers::pi); };
  const double a1 = wrapped(phase + spread), a2 = wrapped(phase - spread);
  return std::abs(a1) <= std::abs(a2) ? a1 : a2;
}

// The hip-to-ankle distance the leg is asked for, `wanted_m` softened where
// it would lengthen the leg: an extension e beyond the capture's own
// distance d0, with room R = thigh + shank - d0 left before the knee is
// straight, becomes R (1 - exp(-e / R)): the same for small e, never
// straight. Near a straight knee the angle for a distance has an infinite
// derivative; a hard clamp there snaps the knee (thousands of rad/s^2 in the
// desired acceleration) where a planted foot is held behind the hip.
double reachable_m(const Vec3& hip, const Vec3& knee, const Vec3& ankle, double wanted_m) {
  const double now_m = glm::length(ankle - hip);
  const double room_m = glm::length(knee - hip) + glm::length(ankle - knee) - now_m;
  if (wanted_m <= now_m) return wanted_m;
  if (room_m < 1e-9) return now_m;
  return now_m + room_m * (1.0 - std::exp(-(wanted_m - now_m) / room_m));
}

// The leg of `side` bent at the knee about the shank's flexion axis (its x,
// right: docs/conventions.md; not the plane of hip, knee and ankle, whose
// normal flips where the capture's leg passes straight) and swung at the hip
// so that its ankle reaches goal's origin from the unchanged hip, the foot
// taking goal's orientation. Returns how far the ankle stays from the goal
// (out of the leg's reach).
double reach(const Model& model, std::span<const BodyPose> poses, int side, const BodyPose& goal, State& state) {
  const BodyPose& H = poses[static_cast<size_t>(thighs[side])];
  const BodyPose& K = poses[static_cast<size_t>(shanks[side])];
  const BodyPose& A = poses[static_cast<size_t>(feet[side])];
  const Vec3 hip = H.origin_world_m, knee = K.origin_world_m, ankle = A.origin_world_m;
  const Vec3 axis = glm::normalize(K.world_from_body * Vec3(1.0, 0.0, 0.0));
  const double wanted_m = glm::length(goal.origin_world_m - hip);
  const double knee_rad = hinge_angle_rad(hip, knee, ankle, axis, reachable_m(hip, knee, ankle, wanted_m));
  const Quat bend = glm::angleAxis(knee_rad, axis);
  const Vec3 ankle_bent = knee + bend * (ankle - knee);
  const Quat swing = rotation_between(ankle_bent - hip, goal.origin_world_m - hip);
  const Quat thigh2 = glm::normalize(swing * H.world_from_body);
  const Quat shank2 = glm::normalize(swing * bend * K.world_from_body);
  const Quat& pelvis = poses[static_cast<size_t>(model.parent(thighs[side]))].world_from_body;
  auto& r = state.rotation;
  const auto t = static_cast<size_t>(thighs[side]), s = static_cast<size_t>(shanks[side]);
  const auto f = static_cast<size_t>(feet[side]);
  r[t] = joint_rotation(r[t], pelvis, H.world_from_body, pelvis, thigh2);
  r[s] = joint_rotation(r[s], H.world_from_body, K.world_from_body, thigh2, shank2);
  r[f] = joint_rotation(r[f], K.world_from_body, A.world_from_body, shank2, goal.world_from_body);
  return std::abs(wanted_m - glm::length(ankle_bent - hip));
}

// The corrections of foot `side` over the clip, six series of n frames in
// `out` (component-major), smoothed as the capture is: the ends of a stance
// are kinks, which the second difference would turn into spikes of
// acceleration no foot can supply. Then what is below the floor is lifted:
// added to the correction, the whole smoothed again (a lift is a kink too,
// and the smoothing takes part of it back), lift_passes times.
void smooth_corrections(const Trajectory& t, int side, std::span<const Stance> stances, int blend,
                        const CollisionGeometry& g, const FloorFit& floor, const FootPlantLimits& limits,
                        std::span<double> out) {
  const int n = t.frame_count();
  const auto foot = static_cast<size_t>(feet[side]);
  std::vector<double> raw(static_cast<size_t>(6 * n));
  auto at = [n](std::span<double> series, int i, int f) -> double& {
    return series[static_cast<size_t>(i * n + f)];
  };
  for (int f = 0; f < n; ++f) {
    const BodyPose& captured = t.sample(f).poses[foot];
    double one[6];
    correction(captured, foot_goal(captured, stances, f, blend), one);
    for (int i = 0; i < 6; ++i) at(raw, i, f) = one[i];
  }
  for (int pass = 0;; ++pass) {
    std::copy(raw.begin(), raw.end(), out.begin());
    for (int i = 0; i < 6; ++i) {
      const std::span<double> series = out.subspan(static_cast<size_t>(i * n), static_cast<size_t>(n));
      lowpass_filtfilt(series, t.rate_hz(), limits.smoothing_hz);
    }
    if (pass == limits.lift_passes) return;
    for (int f = 0; f < n; ++f) {
      double one[6];
      for (int i = 0; i < 6; ++i) one[i] = at(out, i, f);
      const double below = lowest_corner_m(corrected(t.sample(f).poses[foot], one), g, floor);
      if (below < 0.0)
        for (int i = 0; i < 3; ++i) at(raw, i, f) -= below * floor.normal_world[i];
    }
  }
}

// How far the legs moved from the capture, summed over the frames.
class LegChange {
 public:
  explicit LegChange(int body_count) : after_(static_cast<size_t>(body_count)) {}
  void add(const Model& model, std::span<const BodyPose> before, const State& state) {
    forward_kinematics(model, state, after_);
    for (int side = 0; side < 2; ++side)
      for (const int b : {thighs[side], shanks[side], feet[side]}) {
        const BodyPose &was = before[static_cast<size_t>(b)], &is = after_[static_cast<size_t>(b)];
        const double deg = angle_between_rad(is.world_from_body, was.world_from_body) * 180.0 / std::numbers::pi;
        sum_deg_ += deg;
        sum_cm_ += 100.0 * glm::length(is.origin_world_m - was.origin_world_m);
        max_deg_ = std::max(max_deg_, deg);
      }
  }
  // Means over n frames: of the six leg bodies, and of all bodies (the others do not move).
  void report(int n, FootPlantReport& r) const {
    const double bodies = static_cast<double>(after_.size());
    r.mean_leg_change_deg = sum_deg_ / (6.0 * n);
    r.max_leg_change_deg = max_deg_;
    r.mean_change_deg = sum_deg_ / (bodies * n);
    r.mean_change_cm = sum_cm_ / (bodies * n);
  }

 private:
  std::vector<BodyPose> after_;
  double sum_deg_ = 0.0, sum_cm_ = 0.0, max_deg_ = 0.0;
};

}  // namespace

std::string FootPlantReport::describe() const {
  char text[256];
  std::snprintf(text, sizeof text,
                "%d + %d stances planted (left + right), %d frames changed; ankles moved up to %.1f cm, missed by up "
                "to %.1f cm; leg bodies turned %.2f deg on average, %.1f at most; from the capture over all bodies "
                "%.2f deg, %.2f cm",
                stances[0], stances[1], frames_changed, 100 * max_ankle_shift_m, 100 * max_miss_m, mean_leg_change_deg,
                max_leg_change_deg, mean_change_deg, mean_change_cm);
  return text;
}

std::vector<State> plant_feet(const Model& model, const Trajectory& t, std::span<const CollisionGeometry> geometry,
                              const FloorFit& floor, const FootPlantLimits& limits, FootPlantReport* report) {
  FootPlantReport r;
  const int n = t.frame_count(), blend = std::max(1, static_cast<int>(std::lround(limits.blend_s * t.rate_hz())));
  // The corrections: per foot six series of n frames (offset x y z, rotation vector x y z).
  std::vector<double> c(static_cast<size_t>(12 * n));
  for (int side = 0; side < 2; ++side) {
    const CollisionGeometry& g = geometry[static_cast<size_t>(feet[side])];
    const std::vector<Stance> stances = stances_of(t, side, g, floor, limits);
    r.stances[side] = static_cast<int>(stances.size());
    smooth_corrections(t, side, stances, blend, g, floor, limits,
                       std::span<double>(c).subspan(static_cast<size_t>(6 * side * n), static_cast<size_t>(6 * n)));
  }
  std::vector<State> out;
  out.reserve(static_cast<size_t>(n));
  LegChange change(model.body_count());
  for (int f = 0; f < n; ++f) {
    const std::span<const BodyPose> poses = t.sample(f).poses;
    State s = t.state(f);
    bool changed = false;
    for (int side = 0; side < 2; ++side) {
      double one[6], size = 0.0;
      for (int i = 0; i < 6; ++i) one[i] = c[static_cast<size_t>((6 * side + i) * n + f)], size += std::abs(one[i]);
      if (size < 1e-12) continue;
      r.max_ankle_shift_m = std::max(r.max_ankle_shift_m, glm::length(Vec3(one[0], one[1], one[2])));
      const BodyPose goal = corrected(poses[static_cast<size_t>(feet[side])], one);
      r.max_miss_m = std::max(r.max_miss_m, reach(model, poses, side, goal, s));
      changed = true;
    }
    if (changed) {
      ++r.frames_changed;
      change.add(model, poses, s);
    }
    out.push_back(std::move(s));
  }
  change.report(n, r);
  if (report) *report = r;
  return out;
}

}  // namespace pdtrack
