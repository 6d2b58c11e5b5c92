#include "model/solid.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pdtrack {
namespace {

constexpr double pi = std::numbers::pi;

// Integral over t in [0, 1] of the product of four linear functions, each given
// by its values at t = 0 and t = 1 (the A4 of the source, expanded exactly).
double integral_of_four_linear(const double (&p0)[4], const double (&p1)[4]) {
  // Product of (p0_k + (p1_k - p0_k) t): accumulate polynomial coefficients.
  double c[5] = {1, 0, 0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    const double d = p1[k] - p0[k];
    for (int n = 4; n >= 1; --n) c[n] = c[n] * p0[k] + c[n - 1] * d;
    c[0] *= p0[k];
  }
  return c[0] + c[1] / 2 + c[2] / 3 + c[3] / 4 + c[4] / 5;
}

// Elliptical frustum: x in [-a(t), a(t)], y in [-b(t), b(t)] inside the ellipse.
SolidMoments frustum_moments(const Solid& s) {
  const double a0 = s.a0_m, a1 = s.a1_m, b0 = s.b0_m, b1 = s.b1_m, L = s.length_m;
  // Cross-section area pi a b; moments of the ellipse: int x^2 = pi a^3 b / 4.
  const double B1 = (a1 - a0) * (b1 - b0);
  const double B2 = a0 * (b1 - b0) + b0 * (a1 - a0);
  const double B3 = a0 * b0;
  const double A1 = B1 / 3 + B2 / 2 + B3;  // int a b dt
  const double A2 = B1 / 4 + B2 / 3 + B3 / 2;  // int a b t dt
  const double A3 = B1 / 5 + B2 / 4 + B3 / 3;  // int a b t^2 dt
  const double aaab = integral_of_four_linear({a0, a0, a0, b0}, {a1, a1, a1, b1});
  const double abbb = integral_of_four_linear({a0, b0, b0, b0}, {a1, b1, b1, b1});
  SolidMoments m;
  m.volume_m3 = pi * L * A1;
  m.centroid_m = Vec3(0, 0, L * A2 / A1);
  m.second_moment_m5 = Vec3(pi * L * aaab / 4, pi * L * abbb / 4, pi * L * L * L * A3);
  return m;
}

SolidMoments ellipsoid_moments(const Solid& s) {
  const double a = s.a0_m, b = s.b0_m, c = s.length_m / 2;
  SolidMoments m;
  m.volume_m3 = 4.0 / 3.0 * pi * a * b * c;
  m.centroid_m = Vec3(0, 0, c);
  // About the centre: int x^2 = V a^2 / 5; shift z to the solid's z = 0 end.
  m.second_moment_m5 = m.volume_m3 * Vec3(a * a / 5, b * b / 5, c * c / 5 + c * c);
  return m;
}

// Unit-disc segment u >= h: area, first moment in u, and second moments in u and v.
struct DiscSegment {
  double area, first_u, second_u, second_v;
};

DiscSegment disc_segment(double h) {
  const double r = std::sqrt(1 - h * h);
  // Antiderivatives of u^2 sqrt(1-u^2) and (1-u^2)^(3/2).
  auto G = [](double u) { return (u * (2 * u * u - 1) * std::sqrt(1 - u * u) + std::asin(u)) / 8; };
  auto K = [](double u) { return (u * (5 - 2 * u * u) * std::sqrt(1 - u * u) + 3 * std::asin(u)) / 8; };
  DiscSegment d;
  d.area = std::acos(h) - h * r;
  d.first_u = 2.0 / 3.0 * r * r * r;
  d.second_u = 2 * (G(1) - G(h));
  d.second_v = 2.0 / 3.0 * (K(1) - K(h));
  return d;
}

SolidMoments cap_moments(const Solid& s) {
  const double a = s.a0_m, b = s.b0_m, L = s.length_m;
  const DiscSegment d = disc_segment(s.cut);
  SolidMoments m;
  m.volume_m3 = a * b * L * d.area;
  m.centroid_m = Vec3(a * d.first_u / d.area, 0, L / 2);
  m.second_moment_m5 = Vec3(a * a * a * b * L * d.second_u, a * b * b * b * L * d.second_v,
                            m.volume_m3 * L * L / 3);
  return m;
}

SolidMoments core_moments(const Solid& s) {
  Solid cylinder = s;
  cylinder.kind = SolidKind::elliptical_frustum;
  cylinder.a1_m = s.a0_m;
  cylinder.b1_m = s.b0_m;
  const SolidMoments full = frustum_moments(cylinder);
  const SolidMoments cap = cap_moments(s);
  SolidMoments m;
  m.volume_m3 = full.volume_m3 - 2 * cap.volume_m3;
  m.centroid_m = Vec3(0, 0, s.length_m / 2);
  m.second_moment_m5 = full.second_moment_m5 - 2.0 * cap.second_moment_m5;
  return m;
}

}  // namespace

SolidMoments solid_moments(const Solid& solid) {
  switch (solid.kind) {
    case SolidKind::elliptical_frustum: return frustum_moments(solid);
    case SolidKind::ellipsoid: return ellipsoid_moments(solid);
    case SolidKind::elliptical_cylinder_cap: return cap_moments(solid);
    case SolidKind::elliptical_cylinder_core: return core_moments(solid);
  }
  throw std::logic_error("solid_moments: unknown solid kind");
}

MassProperties mass_properties(const Solid& solid, double density) {
  const SolidMoments m = solid_moments(solid);
  MassProperties p;
  p.mass_kg = density * m.volume_m3;
  p.com_m = m.centroid_m;
  const Vec3 s = density * m.second_moment_m5;  // int x^2 dm, ...
  const Vec3 c = p.com_m;
  // Inertia about the origin minus the parallel-axis shift to the centroid.
  p.inertia_com_kgm2 = Vec3(s.y + s.z - p.mass_kg * (c.y * c.y + c.z * c.z),
                            s.x + s.z - p.mass_kg * (c.x * c.x + c.z * c.z),
                            s.x + s.y - p.mass_kg * (c.x * c.x + c.y * c.y));
  return p;
}

std::string_view to_string(SolidKind kind) {
  switch (kind) {
    case SolidKind::elliptical_frustum: return "elliptical_frustum";
    case SolidKind::ellipsoid: return "ellipsoid";
    case SolidKind::elliptical_cylinder_cap: return "elliptical_cylinder_cap";
    case SolidKind::elliptical_cylinder_core: return "elliptical_cylinder_core";
  }
  return "unknown";
}

}  // namespace pdtrack
