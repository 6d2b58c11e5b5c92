#include "motion/retarget.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace pdtrack {
namespace {

// The convention's primary child of each non-leaf body; -1 for the leaves.
constexpr std::array<int, human_body_count> primary_child_of = {
    abdomen, thorax, head, -1,          left_upper_arm, left_forearm, left_hand, -1,  right_upper_arm,
    right_forearm, right_hand, -1, left_shank, left_foot, -1, right_shank, right_foot, -1};

struct Unit {
  double m;
  const char* name;
};
constexpr std::array<Unit, 6> candidate_units = {{{1.0, "metre"},
                                                  {0.01, "centimetre"},
                                                  {0.001, "millimetre"},
                                                  {0.0254, "inch"},
                                                  {0.0254 / 0.45, "CMU unit (1/0.45 inch)"},
                                                  {0.25, "DeepMimic URDF unit (0.25 m)"}}};

std::string unit_name(double unit_m) {
  for (const Unit& u : candidate_units)
    if (std::abs(u.m - unit_m) < 1e-9 * u.m) return u.name;
  return std::to_string(unit_m) + " m";
}

std::string axis_label(const Vec3& a) {
  const char* names[] = {"X", "Y", "Z"};
  for (int k = 0; k < 3; ++k)
    if (a[k] != 0.0) return std::string(a[k] > 0 ? "+" : "-") + names[k];
  return "?";
}

// The coordinate axis (signed) nearest to v, or zero when v is not clearly along one.
Vec3 nearest_axis(const Vec3& v) {
  const double n = glm::length(v);
  if (!(n > 0)) return Vec3(0.0);
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(v[i]) > std::abs(v[k])) k = i;
  if (std::abs(v[k]) < 0.7 * n) return Vec3(0.0);  // more than ~45 degrees off every axis
  Vec3 a(0.0);
  a[k] = v[k] > 0 ? 1.0 : -1.0;
  return a;
}

struct ResolvedBody {
  bool synthesize = false;
  std::vector<int> origin;
  int rotation = -1;
};

[[noreturn]] void fail(const SourceClip& clip, const SkeletonMap& map, const std::string& what) {
  throw std::runtime_error(clip.source_name + ": skeleton map '" + map.name + "': " + what);
}

bool is_below(const SourceClip& clip, int joint, int ancestor) {
  for (int j = clip.joints[static_cast<size_t>(joint)].parent; j >= 0; j = clip.joints[static_cast<size_t>(j)].parent)
    if (j == ancestor) return true;
  return false;
}

double default_size(const Skeleton& k) {
  const auto& L = k.length_m;
  return L[pelvis] + L[abdomen] + L[thorax] + L[head] + 0.5 * (L[left_thigh] + L[right_thigh]) +
         0.5 * (L[left_shank] + L[right_shank]);
}

}  // namespace

double size_ratio(const Skeleton& skeleton, const Subject& subject) {
  return default_size(skeleton) / default_size(default_skeleton(subject));
}

Subject fit_subject(const Subject& base, double ratio, const std::string& clip_name) {
  if (!(ratio > 0.2 && ratio < 5.0))
    throw std::runtime_error(clip_name + ": the skeleton is " + std::to_string(ratio) +
                             " times the default subject's size; expected a human between 0.2 and 5 times");
  Subject s = base;
  for (double& p : s.inputs_cm) p *= ratio;
  s.mass_kg = base.mass_kg * ratio * ratio * ratio;
  char r[32];
  std::snprintf(r, sizeof r, "%.3f", ratio);
  s.name = base.name + ", scaled by " + r + " to fit " + clip_name;
  return s;
}

Quat rest_frame(int body, const Vec3& origin, const Vec3& end) {
  const Vec3 z = glm::normalize(end - origin);
  const bool forward_hint = (body >= left_clavicle && body <= right_hand);
  const Vec3 hints[2] = {forward_hint ? Vec3(0, 1, 0) : Vec3(1, 0, 0), forward_hint ? Vec3(0, 0, 1) : Vec3(0, 1, 0)};
  Vec3 x(0.0);
  for (const Vec3& h : hints) {
    x = h - glm::dot(h, z) * z;
    if (glm::length(x) > 0.1) break;  // the hint is not (nearly) along the bone
  }
  x = glm::normalize(x);
  const Vec3 y = glm::cross(z, x);
  return glm::normalize(glm::quat_cast(Mat3(x, y, z)));
}

Retargeted retarget(const SourceClip& clip, const SkeletonMap& map, const Subject& base, const RetargetOptions& options) {
  validate_source_clip(clip);
  const int nj = clip.joint_count();

  // Names to joints.
  auto joint = [&](const std::string& name, int body, const char* field) {
    const int j = clip.find(name);
    if (j < 0)
      fail(clip, map, "body '" + std::string(human_body_name(body)) + "' " + field + " names joint '" + name +
                          "', which the skeleton does not have");
    return j;
  };
  std::array<ResolvedBody, human_body_count> res;
  for (int b = 0; b < human_body_count; ++b) {
    const BodySource& s = map.bodies[static_cast<size_t>(b)];
    ResolvedBody& r = res[static_cast<size_t>(b)];
    r.synthesize = s.synthesize;
    if (s.synthesize) continue;
    for (const auto& n : s.origin) r.origin.push_back(joint(n, b, "origin"));
    r.rotation = joint(s.rotation, b, "rotation");
    for (const auto& n : s.merged) joint(n, b, "merged");
  }
  if (res[pelvis].synthesize || res[thorax].synthesize) fail(clip, map, "the pelvis and thorax need source joints");
  // The map must follow the source tree (this also rules out cycles): each
  // body's joint lies below the joint of its nearest mapped ancestor body.
  for (int b = 1; b < human_body_count; ++b) {
    if (res[static_cast<size_t>(b)].synthesize) continue;
    int p = human_body_parent(b);
    while (res[static_cast<size_t>(p)].synthesize) p = human_body_parent(p);
    const int jb = res[static_cast<size_t>(b)].rotation, jp = res[static_cast<size_t>(p)].rotation;
    if (!is_below(clip, jb, jp))
      fail(clip, map, "body '" + std::string(human_body_name(b)) + "' follows joint '" + clip.joints[static_cast<size_t>(jb)].name +
                          "', which is not below joint '" + clip.joints[static_cast<size_t>(jp)].name + "' of its parent body '" +
                          std::string(human_body_name(p)) + "'");
  }

  // The rest pose in source coordinates.
  std::vector<SourcePose> rest(static_cast<size_t>(nj));
  source_rest_pose(clip, rest);
  auto mean_origin = [&](const std::vector<SourcePose>& poses, const std::vector<int>& joints) {
    Vec3 s(0.0);
    for (int j : joints) s += poses[static_cast<size_t>(j)].origin;
    return s / static_cast<double>(joints.size());
  };
  std::array<Vec3, human_body_count> origin_src{};
  for (int b = 0; b < human_body_count; ++b)
    if (!res[static_cast<size_t>(b)].synthesize) origin_src[static_cast<size_t>(b)] = mean_origin(rest, res[static_cast<size_t>(b)].origin);
  // Leaf tips, in source coordinates.
  std::array<Vec3, human_body_count> tip_src{};
  for (int b : {head, left_hand, right_hand, left_foot, right_foot}) {
    const MapTip& tip = map.bodies[static_cast<size_t>(b)].tip;
    const int jr = res[static_cast<size_t>(b)].rotation;
    auto only_site = [&](int j) {
      const auto& sites = clip.joints[static_cast<size_t>(j)].end_sites;
      if (sites.size() != 1)
        fail(clip, map, "body '" + std::string(human_body_name(b)) + "': joint '" + clip.joints[static_cast<size_t>(j)].name + "' has " +
                            std::to_string(sites.size()) + " End Sites, expected exactly one for the tip");
      return rest[static_cast<size_t>(j)].origin + sites.front();
    };
    switch (tip.kind) {
      case MapTip::Kind::none: tip_src[static_cast<size_t>(b)] = only_site(jr); break;
      case MapTip::Kind::end_site: tip_src[static_cast<size_t>(b)] = only_site(joint(tip.joint, b, "tip")); break;
      case MapTip::Kind::joint: tip_src[static_cast<size_t>(b)] = rest[static_cast<size_t>(joint(tip.joint, b, "tip"))].origin; break;
      case MapTip::Kind::offset: tip_src[static_cast<size_t>(b)] = rest[static_cast<size_t>(jr)].origin + tip.offset; break;
    }
  }

  // Axes: up along the spine, right from the left hip to the right hip, both
  // rounded to the nearest source axis.
  const Vec3 up = nearest_axis(origin_src[head] - origin_src[pelvis]);
  const Vec3 right = nearest_axis(origin_src[right_thigh] - origin_src[left_thigh]);
  if (glm::length(up) == 0.0 || glm::length(right) == 0.0 || std::abs(glm::dot(up, right)) > 0.5)
    fail(clip, map, "cannot tell the skeleton's up and right axes from its rest pose (the spine and the hips should lie along source axes)");
  const Vec3 forward = glm::cross(up, right);  // forward x up = right
  // Rows right, forward, up: world X, Y, Z.
  const Mat3 C = glm::transpose(Mat3(right, forward, up));
  const Quat Cq = glm::normalize(glm::quat_cast(C));

  // Units.
  Retargeted out;
  double u = options.unit_m > 0 ? options.unit_m : map.unit_m > 0 ? map.unit_m : clip.unit_m;
  if (!(u > 0)) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    auto extend = [&](const Vec3& p) {
      const double h = glm::dot(p, up);
      lo = std::min(lo, h);
      hi = std::max(hi, h);
    };
    for (int j = 0; j < nj; ++j) {
      extend(rest[static_cast<size_t>(j)].origin);
      for (const Vec3& s : clip.joints[static_cast<size_t>(j)].end_sites) extend(rest[static_cast<size_t>(j)].origin + s);
    }
    for (const Vec3& t : tip_src) extend(t);
    const double height = hi - lo;
    double best = std::numeric_limits<double>::infinity();
    for (const Unit& c : candidate_units) {
      const double h = height * c.m;
      if (h < 0.8 || h > 2.6) continue;  // a human's rest height in metres
      const double d = std::abs(std::log(h / 1.7));
      if (d < best) {
        best = d;
        u = c.m;
      }
    }
    if (!(u > 0))
      fail(clip, map, "cannot tell the units: the rest pose is " + std::to_string(height) +
                          " units tall, which is no human in metres, centimetres, millimetres, inches or CMU units; give unit_m in the map");
  }
  out.unit_m = u;
  out.unit_name = unit_name(u);
  out.source_up = axis_label(up);
  out.source_forward = axis_label(forward);
  out.world_from_source = C;
  auto to_world = [&](const Vec3& p) { return u * (C * p); };

  // The rest skeleton in the world.
  Skeleton& k = out.skeleton;
  std::array<Vec3, human_body_count> end{};
  auto& o = k.rest_origin_world_m;
  for (int b = 0; b < human_body_count; ++b)
    if (!res[static_cast<size_t>(b)].synthesize) o[static_cast<size_t>(b)] = to_world(origin_src[static_cast<size_t>(b)]);
  if (res[abdomen].synthesize) {
    // On the pelvis-to-thorax segment at the default subject's proportion.
    const double f = base.P(13) / (base.P(13) + base.P(12));
    o[abdomen] = o[pelvis] + f * (o[thorax] - o[pelvis]);
  }
  for (int c : {left_clavicle, right_clavicle}) {
    if (!res[static_cast<size_t>(c)].synthesize) continue;
    // Halfway between the thorax axis and the shoulder, at the shoulder's height along it.
    const Vec3 s = o[static_cast<size_t>(c + 1)];
    const Vec3 zt = glm::normalize(o[head] - o[thorax]);
    const Vec3 axis_point = o[thorax] + glm::dot(s - o[thorax], zt) * zt;
    o[static_cast<size_t>(c)] = 0.5 * (axis_point + s);
  }
  for (int b = 0; b < human_body_count; ++b) {
    const int c = primary_child_of[static_cast<size_t>(b)];
    end[static_cast<size_t>(b)] = c >= 0 ? o[static_cast<size_t>(c)] : to_world(tip_src[static_cast<size_t>(b)]);
    const double L = glm::length(end[static_cast<size_t>(b)] - o[static_cast<size_t>(b)]);
    if (!(L > 1e-4))
      fail(clip, map, "body '" + std::string(human_body_name(b)) + "' has zero length in the rest pose (its origin and " +
                          (c >= 0 ? "the origin of '" + std::string(human_body_name(c)) + "'" : std::string("its tip")) +
                          " coincide)");
    k.length_m[static_cast<size_t>(b)] = L;
    k.rest_world_from_body[static_cast<size_t>(b)] = rest_frame(b, o[static_cast<size_t>(b)], end[static_cast<size_t>(b)]);
  }
  // Feet on z = 0, the pelvis over the world origin (the rest skeleton only; frames keep the capture's positions).
  double floor = std::numeric_limits<double>::infinity();
  for (int b = 0; b < human_body_count; ++b)
    floor = std::min({floor, o[static_cast<size_t>(b)].z, end[static_cast<size_t>(b)].z});
  const Vec3 shift(-o[pelvis].x, -o[pelvis].y, -floor);
  for (auto& p : o) p += shift;

  out.size_ratio = size_ratio(k, base);
  out.subject = fit_subject(base, out.size_ratio, std::filesystem::path(clip.source_name).filename().string());

  // Constant alignments: R_body(t) = C W_joint(t) C^T A_body.
  std::array<Quat, human_body_count> align{};
  std::array<Quat, human_body_count> rest_in_parent{};
  for (int b = 0; b < human_body_count; ++b) {
    const auto ub = static_cast<size_t>(b);
    if (res[ub].synthesize) {
      rest_in_parent[ub] = glm::conjugate(k.rest_world_from_body[static_cast<size_t>(human_body_parent(b))]) * k.rest_world_from_body[ub];
    } else {
      const Quat w_rest = Cq * rest[static_cast<size_t>(res[ub].rotation)].world_from_joint * glm::conjugate(Cq);
      align[ub] = glm::conjugate(w_rest) * k.rest_world_from_body[ub];
    }
  }

  const int nf = clip.frame_count();
  out.times_s = clip.times_s;
  out.frames.reserve(static_cast<size_t>(nf));
  std::vector<SourcePose> poses(static_cast<size_t>(nj));
  std::array<Quat, human_body_count> world{};
  for (int f = 0; f < nf; ++f) {
    source_frame_pose(clip, f, poses);
    State s;
    s.rotation.resize(human_body_count);
    s.velocity.assign(static_cast<size_t>(6 + 3 * (human_body_count - 1)), 0.0);
    for (int b = 0; b < human_body_count; ++b) {
      const auto ub = static_cast<size_t>(b);
      if (res[ub].synthesize) {
        world[ub] = world[static_cast<size_t>(human_body_parent(b))] * rest_in_parent[ub];
      } else {
        world[ub] = Cq * poses[static_cast<size_t>(res[ub].rotation)].world_from_joint * glm::conjugate(Cq) * align[ub];
      }
      world[ub] = glm::normalize(world[ub]);
      s.rotation[ub] = b == 0 ? world[ub] : glm::normalize(glm::conjugate(world[static_cast<size_t>(human_body_parent(b))]) * world[ub]);
    }
    s.root_position_world_m = to_world(mean_origin(poses, res[pelvis].origin));
    out.frames.push_back(std::move(s));
  }
  return out;
}

}  // namespace pdtrack
