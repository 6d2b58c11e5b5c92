#include "model/joint_limits.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "math/rotation.hpp"
#include "model/human_topology.hpp"

namespace pdtrack {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

// Sources (docs/recovery.md, "Joint limits"), one for each number:
//  [VA]  U.S. Department of Veterans Affairs, Schedule for Rating Disabilities,
//        38 CFR 4.71a: Plate I (shoulder, elbow, forearm, wrist), Plate II
//        (hip, knee, ankle), and the General Rating Formula for the spine,
//        Note (2) (normal cervical and thoracolumbar ranges).
//  [MM]  The Merck Manual (Professional), "Normal Values for Range of Motion
//        of Joints" (shoulder extension, foot inversion and eversion).
//  [our] not from a published table: our estimate, said so in the docs
//        (sternoclavicular motion, the sideways play of the knee and elbow,
//        the knee's and elbow's 5 degrees past straight, the wrist's twist,
//        the shoulder's adduction, the knee's axial rotation, the foot's
//        toe-in/out at the ankle).
// The thoracolumbar ranges of [VA] are split equally between our two trunk
// joints (pelvis-abdomen, abdomen-thorax) [our split].
//
// Names per joint: flexion / extension about the sagittal axis, abduction /
// adduction about the frontal one, external / internal rotation about the
// bone; for the trunk and neck "abduction" is bending to the right and
// "adduction" to the left; for the clavicle flexion is elevation, extension
// depression, abduction protraction, adduction retraction; for the ankle
// flexion is dorsiflexion, extension plantarflexion, external rotation
// inversion, internal eversion; for the elbow external rotation is
// supination, internal pronation (of the forearm, about the forearm's bone).
RangeOfMotionDeg range_deg(int body) {
  switch (body) {
    case abdomen:
    case thorax:  // [VA] thoracolumbar: flexion 90, extension 30, lateral 30 each way, rotation 30 each way; halved
      return {45, 15, 15, 15, 15, 15};
    case head:  // [VA] cervical: flexion 45, extension 45, lateral 45 each way, rotation 80 each way
      return {45, 45, 45, 45, 80, 80};
    case left_clavicle:
    case right_clavicle:  // [our] elevation 40, depression 10, protraction 20, retraction 25, axial 30 each way
      return {40, 10, 20, 25, 30, 30};
    case left_upper_arm:
    case right_upper_arm:  // [VA] flexion 180, abduction 180, rotation 90 each way; [MM] extension 50; [our] adduction 40
      return {180, 50, 180, 40, 90, 90};
    case left_forearm:
    case right_forearm:  // [VA] flexion 145, supination 85, pronation 80; [our] 5 past straight, 3 sideways
      return {145, 5, 10, 10, 85, 80};
    case left_hand:
    case right_hand:  // [VA] palmar flexion 80, dorsiflexion 70, radial 20, ulnar 45; [our] twist 10 each way
      return {80, 70, 20, 45, 10, 10};
    case left_thigh:
    case right_thigh:  // [VA] flexion 125, extension 30, abduction 45, adduction 25, external 60, internal 40
      return {125, 30, 45, 25, 60, 40};
    case left_shank:
    case right_shank:  // [VA] flexion 140; [our] 5 past straight, 3 sideways (straight), axial 20 each way
      return {140, 5, 10, 10, 20, 20};
    case left_foot:
    case right_foot:  // [VA] dorsiflexion 20, plantarflexion 45; [MM] inversion 35, eversion 25; [our] toe in/out 15
      return {20, 45, 15, 15, 35, 25};
    default:
      return {0, 0, 0, 0, 0, 0};
  }
}

// How each joint's anatomical motions lie in its body's rest frame (frames
// of default_skeleton, docs/conventions.md), found from the frames (right
// hand rule; the tests check each on the geometry): which body axis the
// flexion is about (0: x, 1: y) and the sign of a positive flexion about
// it; abduction about the other axis and its sign; the sign of external
// rotation about +z. The arms' frames are the same on both sides, so their
// side-dependent motions flip sign; the legs' too.
struct AxisMap {
  int flexion_axis;
  double flexion_sign, abduction_sign, external_sign;
};
AxisMap axis_map(int body) {
  switch (body) {
    case abdomen:
    case thorax:
    case head: return {0, -1, +1, +1};      // x right, z up: flexion tips +z forward (-x rotation)
    case left_clavicle: return {0, +1, +1, +1};   // x forward, y down, z left: elevation +x
    case right_clavicle: return {0, -1, +1, +1};  // x forward, y up, z right: elevation -x
    case left_upper_arm: return {1, +1, +1, -1};  // x forward, y right, z down: flexion +y; abduction +x
    case right_upper_arm: return {1, +1, -1, +1};
    case left_forearm: return {1, +1, +1, -1};    // supination: -z on the left
    case right_forearm: return {1, +1, +1, +1};
    case left_hand: return {0, -1, +1, +1};       // palmar flexion towards the palm (+X on the left)
    case right_hand: return {0, +1, +1, +1};      // radial deviation +y (towards the thumb) on both
    case left_thigh: return {0, +1, -1, -1};      // x right, y back, z down: flexion +x; abduction -y on the left
    case right_thigh: return {0, +1, +1, +1};
    case left_shank:
    case right_shank: return {0, -1, +1, +1};     // flexion takes the foot back: -x
    case left_foot: return {0, +1, +1, -1};       // x right, y down, z forward: dorsiflexion +x; inversion -z on the left
    case right_foot: return {0, +1, +1, +1};
    default: return {0, 1, 1, 1};
  }
}

// The swing ellipse through the four published extremes, each measured
// (as goniometry measures it) from the anatomical zero of the other motion:
// in (flexion, abduction) its centre is the middle of both ranges,
// (c_f, c_a), and its half-spans A, B solve
//   (a0 / A)^2 + (c_a / B)^2 = 1   (full flexion or extension, no abduction)
//   (c_f / A)^2 + (b0 / B)^2 = 1   (full abduction or adduction, no flexion)
// with a0, b0 the half ranges. An ellipse centred at the middle with the
// half ranges as half-spans would cut both extremes short (the hip's
// 45 degrees of abduction would become 38) wherever the other range is not
// centred on zero. Between the extremes the ellipse is what it is: wider
// than the box of both ranges on the axes through its centre, narrower at
// its corners (docs/recovery.md).
JointLimit make_limit(int body, const Quat& parent_from_body_rest) {
  const RangeOfMotionDeg r = range_deg(body);
  const AxisMap m = axis_map(body);
  const int flex = m.flexion_axis, front = 1 - flex;
  const double a0 = 0.5 * (r.flexion + r.extension) * deg, c_f = 0.5 * (r.flexion - r.extension) * deg;
  const double b0 = 0.5 * (r.abduction + r.adduction) * deg, c_a = 0.5 * (r.abduction - r.adduction) * deg;
  const double det = a0 * a0 * b0 * b0 - c_a * c_a * c_f * c_f;  // > 0: every range has both sides > 0
  const double u = (b0 * b0 - c_a * c_a) / det, v = (a0 * a0 - c_f * c_f) / det;  // 1 / A^2, 1 / B^2
  Vec3 centre(0.0);
  double span[2];
  centre[flex] = m.flexion_sign * c_f;
  centre[front] = m.abduction_sign * c_a;
  span[flex] = 1.0 / std::sqrt(u);
  span[front] = 1.0 / std::sqrt(v);
  JointLimit limit;
  limit.parent_from_centre = glm::normalize(parent_from_body_rest * quat_from_rotation_vector(centre));
  limit.swing_x_rad = span[0];
  limit.swing_y_rad = span[1];
  const double ext = r.rotation_external * deg, internal = r.rotation_internal * deg;
  limit.twist_min_rad = m.external_sign > 0 ? -internal : -ext;
  limit.twist_max_rad = m.external_sign > 0 ? ext : internal;
  return limit;
}

HumanJointLimits make_limits() {
  // The rest frames are the same for every subject (only the lengths differ).
  const Skeleton k = default_skeleton(default_subject());
  HumanJointLimits limits{};
  for (int b = 1; b < human_body_count; ++b) {
    const auto u = static_cast<size_t>(b);
    const Quat rest = glm::conjugate(k.rest_world_from_body[static_cast<size_t>(human_body_parent(b))]) *
                      k.rest_world_from_body[u];
    limits[u] = make_limit(b, glm::normalize(rest));
  }
  return limits;
}

double wrap_pi(double a) {
  while (a > std::numbers::pi) a -= 2.0 * std::numbers::pi;
  while (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

// The twist of r = swing * twist about +z (r: centre_from_body), in (-pi, pi].
double twist_of(const Quat& r) {
  const Vec3 z = rotated_unit_z(r);
  const double s = std::hypot(z.x, z.y);
  const Vec3 axis = s > 1e-12 ? Vec3(-z.y / s, z.x / s, 0.0) : Vec3(1.0, 0.0, 0.0);
  const Quat twist = glm::conjugate(glm::angleAxis(std::atan2(s, z.z), axis)) * r;
  return wrap_pi(2.0 * std::atan2(twist.z, twist.w));
}

}  // namespace

RangeOfMotionDeg human_range_of_motion(int body) { return range_deg(body); }

const HumanJointLimits& human_joint_limits() {
  static const HumanJointLimits limits = make_limits();  // immutable after its first use
  return limits;
}

LimitViolation limit_violation(const JointLimit& limit, const Quat& parent_from_body) {
  LimitViolation v;
  const Quat r = glm::normalize(glm::conjugate(limit.parent_from_centre) * parent_from_body);  // centre_from_body
  const Vec3 z = rotated_unit_z(r);
  // The swing's axis z_centre x z_body = (-z.y, z.x, 0) and its angle.
  const double s = std::hypot(z.x, z.y);
  const double theta = std::atan2(s, z.z);
  Vec3 axis = s > 1e-12 ? Vec3(-z.y / s, z.x / s, 0.0) : Vec3(1.0, 0.0, 0.0);
  const double A2 = limit.swing_x_rad * limit.swing_x_rad, B2 = limit.swing_y_rad * limit.swing_y_rad;
  const double theta_max = 1.0 / std::sqrt(axis.x * axis.x / A2 + axis.y * axis.y / B2);  // the ellipse's radius
  v.swing_rad = theta - theta_max;
  if (s > 1e-12) {
    v.swing_axis_centre = axis;
    // a = (-sin phi, cos phi, 0): theta_max(phi) = (sin^2 phi / A^2 + cos^2 phi / B^2)^(-1/2).
    const double sin_phi = -axis.x, cos_phi = axis.y;
    const double d_theta_max = -theta_max * theta_max * theta_max * sin_phi * cos_phi * (1.0 / A2 - 1.0 / B2);
    const Vec3 e_theta(z.z * cos_phi, z.z * sin_phi, -s);
    v.swing_gradient_centre = axis + (d_theta_max / s) * e_theta;
  }
  v.twist_rad = twist_of(r);
  if (v.twist_rad > limit.twist_max_rad) v.twist_over_rad = v.twist_rad - limit.twist_max_rad;
  if (v.twist_rad < limit.twist_min_rad) v.twist_over_rad = v.twist_rad - limit.twist_min_rad;
  const double to_max = v.twist_rad - limit.twist_max_rad, to_min = limit.twist_min_rad - v.twist_rad;
  v.twist_side = to_max >= to_min ? 1.0 : -1.0;
  v.twist_excess_rad = std::max(to_max, to_min);
  {
    constexpr double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      Vec3 e(0.0);
      e[i] = h;
      v.twist_gradient_body[i] =
          wrap_pi(twist_of(r * quat_from_rotation_vector(e)) - twist_of(r * quat_from_rotation_vector(-e))) / (2.0 * h);
    }
  }
  return v;
}

double limit_excess_rad(const JointLimit& limit, const Quat& parent_from_body) {
  const LimitViolation v = limit_violation(limit, parent_from_body);
  return std::max({0.0, v.swing_rad, std::abs(v.twist_over_rad)});
}

}  // namespace pdtrack
