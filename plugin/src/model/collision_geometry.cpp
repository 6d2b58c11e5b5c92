#include "model/collision_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "pdtrack/human.hpp"

namespace pdtrack {
namespace {

constexpr double pi = std::numbers::pi;
constexpr int ring_points = 12;  // per cross-section of a hull

Vec3 to_body(const Solid& s, const Vec3& p_solid) { return s.body_from_solid * p_solid + s.origin_m; }

bool circular(const Solid& s) {
  return s.kind == SolidKind::elliptical_frustum && std::abs(s.a0_m - s.b0_m) <= 1e-9 * s.a0_m &&
         std::abs(s.a1_m - s.b1_m) <= 1e-9 * s.a1_m;
}

// A tapered capsule on the segment [z_begin, z_end] of the solid's axis with
// end radii r_begin and r_end, each sphere touching its end of the segment.
CollisionGeometry tapered_capsule(const Solid& s, double z_begin, double z_end, double r_begin, double r_end) {
  CollisionGeometry g;
  g.kind = CollisionShapeKind::tapered_capsule;
  double c0 = z_begin + r_begin, c1 = z_end - r_end;
  if (c1 < c0) c0 = c1 = 0.5 * (z_begin + z_end);  // shorter than its two radii: the spheres meet in the middle
  g.centre_m = {to_body(s, Vec3(0, 0, c0)), to_body(s, Vec3(0, 0, c1))};
  g.radius_m = {r_begin, r_end};
  return g;
}

// The cross-section of a solid as a convex polygon in the solid's (x, y):
// an ellipse, clipped for the thorax's core (|x| <= h a) and the clavicle's
// cap (x >= h a).
std::vector<Vec3> cross_section(const Solid& s, double a, double b) {
  std::vector<Vec3> ring;
  const double h = s.cut * a;
  for (int k = 0; k < ring_points; ++k) {
    const double t = 2 * pi * k / ring_points;
    Vec3 p(a * std::cos(t), b * std::sin(t), 0.0);
    if (s.kind == SolidKind::elliptical_cylinder_core) p.x = std::clamp(p.x, -h, h);
    if (s.kind == SolidKind::elliptical_cylinder_cap) p.x = std::max(p.x, h);
    ring.push_back(p);
  }
  return ring;
}

// The convex hull of the solid's two end cross-sections, girths scaled by
// `k` about the cross-section's centre, inset by `margin` (Bullet adds it back).
CollisionGeometry end_section_hull(const Solid& s, double k, double margin) {
  CollisionGeometry g;
  g.kind = CollisionShapeKind::convex_hull;
  const double L = s.length_m;
  const bool frustum = s.kind == SolidKind::elliptical_frustum;
  for (int end = 0; end < 2; ++end) {
    const double a = end == 0 || !frustum ? s.a0_m : s.a1_m, b = end == 0 || !frustum ? s.b0_m : s.b1_m;
    std::vector<Vec3> ring = cross_section(s, a, b);
    Vec3 centre(0.0);
    for (const Vec3& p : ring) centre += p / static_cast<double>(ring.size());
    const double z = end == 0 ? margin : L - margin;
    for (const Vec3& p : ring) {
      Vec3 q = centre + k * (p - centre);
      // Inset by the margin in the cross-section's plane, towards its centre.
      const Vec3 out = q - centre;
      const double r = glm::length(out);
      if (r > margin) q -= margin * out / r;
      g.hull_m.push_back(to_body(s, Vec3(q.x, q.y, z)));
    }
  }
  g.margin_m = margin;
  return g;
}

// The foot: a hull with a flat sole (docs/contacts.md). In the foot's frame
// (origin at the ankle, +z towards the toe joint at distance L), with n the
// sole's outward normal, f the forward direction along the sole and l the
// lateral one: the heel lies r0 behind the ankle, the ball under the toe
// joint, the sole b1 below the toe joint (the foot solid's distal vertical
// semi-axis: the toe joint is that far above the floor).
CollisionGeometry foot_hull(const Body& body, const Vec3& sole_down, double extension, double k, double margin) {
  const Solid& s = body.solid;
  const Vec3 ez(0, 0, 1);
  const Vec3 n = glm::normalize(sole_down);
  Vec3 f = ez - glm::dot(ez, n) * n;
  if (!(glm::length(f) > 1e-6)) throw std::invalid_argument("collision geometry: a foot's sole is normal to its axis");
  f = glm::normalize(f);
  const Vec3 l = glm::cross(n, f);
  const double L = body.length_m;
  const double r0 = s.a0_m;               // the ankle's radius: heel behind, top above the ankle
  const double w_heel = k * s.a0_m, w_ball = k * s.a1_m;  // half widths
  const double x_heel = -r0, x_ball = L * glm::dot(ez, f);
  const double toe_depth = L * glm::dot(ez, n);  // the toe joint's depth along n
  const double top_heel = -k * r0, top_ball = toe_depth - k * s.b1_m;
  // A negative extension (a sole raised) keeps the foot at least 1 cm thick.
  const double sole = std::max(toe_depth + s.b1_m + extension, std::max(top_heel, top_ball) + 0.01);
  auto at = [&](double x, double depth, double y) { return x * f + depth * n + y * l; };

  CollisionGeometry g;
  g.kind = CollisionShapeKind::convex_hull;
  g.margin_m = margin;
  g.has_sole = true;
  g.sole_down = n;
  g.sole_m = {at(x_heel, sole, w_heel), at(x_heel, sole, -w_heel), at(x_ball, sole, w_ball), at(x_ball, sole, -w_ball)};
  const double m = margin;
  for (double y : {1.0, -1.0}) {
    g.hull_m.push_back(at(x_heel + m, sole - m, y * (w_heel - m)));
    g.hull_m.push_back(at(x_heel + m, top_heel + m, y * (w_heel - m)));
    g.hull_m.push_back(at(x_ball - m, sole - m, y * (w_ball - m)));
    g.hull_m.push_back(at(x_ball - m, top_ball + m, y * (w_ball - m)));
  }
  return g;
}

CollisionGeometry body_geometry(const Model& model, int i, const CollisionShapeSettings& c, const SoleFrames& soles) {
  const Body& body = model.body(i);
  const Solid& s = body.solid;
  const double k = c.girth_fraction;
  if (model.body_count() == human_body_count && (i == left_foot || i == right_foot))
    return i == left_foot ? foot_hull(body, soles.left_down, soles.left_extension_m, k, c.hull_margin_m)
                          : foot_hull(body, soles.right_down, soles.right_extension_m, k, c.hull_margin_m);
  CollisionGeometry g;
  if (circular(s)) {
    g = tapered_capsule(s, 0.0, s.length_m, k * s.a0_m, k * s.a1_m);
  } else if (s.kind == SolidKind::ellipsoid) {
    // Radius k a; the capsule keeps the ellipsoid's axial extent.
    const double r = k * std::min(s.a0_m, s.b0_m);
    g = tapered_capsule(s, 0.0, s.length_m, r, r);
  } else {
    return end_section_hull(s, k, c.hull_margin_m);
  }
  g.margin_m = std::min(c.hull_margin_m, 0.5 * std::min(g.radius_m[0], g.radius_m[1]));
  return g;
}

}  // namespace

Vec3 CollisionGeometry::support(const Vec3& d) const {
  if (kind == CollisionShapeKind::tapered_capsule) {
    const Vec3 p0 = centre_m[0] + radius_m[0] * d, p1 = centre_m[1] + radius_m[1] * d;
    return glm::dot(p0, d) >= glm::dot(p1, d) ? p0 : p1;
  }
  Vec3 best = hull_m.front();
  for (const Vec3& p : hull_m)
    if (glm::dot(p, d) > glm::dot(best, d)) best = p;
  return best + margin_m * d;
}

std::vector<CollisionGeometry> collision_geometry(const Model& model, const CollisionShapeSettings& settings,
                                                  const SoleFrames& soles) {
  if (!(settings.girth_fraction > 0.05 && settings.girth_fraction <= 1.5))
    throw std::invalid_argument("collision shapes: girth_fraction must be in (0.05, 1.5], got " +
                                std::to_string(settings.girth_fraction));
  if (!(settings.hull_margin_m >= 0.0 && settings.hull_margin_m < 0.02))
    throw std::invalid_argument("collision shapes: hull_margin_m must be in [0, 0.02) m");
  std::vector<CollisionGeometry> out;
  out.reserve(static_cast<size_t>(model.body_count()));
  for (int i = 0; i < model.body_count(); ++i) out.push_back(body_geometry(model, i, settings, soles));
  return out;
}

}  // namespace pdtrack
