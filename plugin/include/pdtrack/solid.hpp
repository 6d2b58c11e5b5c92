#pragma once
// Homogeneous solids of the Hanavan-Kwon body model and their mass properties
// in closed form (docs/body-model.md, ../shared/docs/body-model.md section 3).
//
// Every solid is placed in its body's frame with its axis along +z, starting at
// z = z0_m, its a semi-axes along x and b semi-axes along y. Masses come from a
// density; callers rescale to a target mass (inertia scales linearly with it).
#include <string_view>

#include "pdtrack/rotation.hpp"

namespace pdtrack {

enum class SolidKind {
  elliptical_frustum,   // a(t), b(t) linear in t = z/L: cones, cylinders and the general "elliptical solid"
  ellipsoid,            // semi-axes a (x), b (y), c = L/2 (z), centred at z0 + L/2
  elliptical_cylinder_cap,  // the part x >= h*a of an elliptical cylinder (clavicle split, docs/body-model.md)
  elliptical_cylinder_core, // an elliptical cylinder less both caps |x| >= h*a
};

struct Solid {
  SolidKind kind = SolidKind::elliptical_frustum;
  double a0_m = 0, b0_m = 0;  // semi-axes at the z0 end (ellipsoid, cylinder parts: the only ones)
  double a1_m = 0, b1_m = 0;  // semi-axes at the far end (frustum only)
  double length_m = 0;        // extent along the axis
  double cut = 0.5;           // h of the cap/core kinds, as a fraction of a
  // Placement in the body frame: body_from_solid rotation and the position of
  // the solid's z = 0 end centre. Solids of the trunk and limbs use identity.
  Quat body_from_solid = Quat(1, 0, 0, 0);
  Vec3 origin_m = Vec3(0.0);
};

// Mass properties of a solid of unit density, in the solid's own frame
// (axis along z from 0 to L): volume, centroid, and the second moments
// integral of x^2, y^2, z^2 dV about the solid frame origin. All solids here
// are symmetric enough that the products of inertia vanish in these axes.
struct SolidMoments {
  double volume_m3 = 0;
  Vec3 centroid_m = Vec3(0.0);
  Vec3 second_moment_m5 = Vec3(0.0);  // (int x^2, int y^2, int z^2) dV
};

SolidMoments solid_moments(const Solid& solid);

// Mass, centre of mass and principal inertia about the centre of mass, in the
// solid frame, for a solid of density rho.
struct MassProperties {
  double mass_kg = 0;
  Vec3 com_m = Vec3(0.0);
  Vec3 inertia_com_kgm2 = Vec3(0.0);  // (Ixx, Iyy, Izz) about the COM, solid axes
};

MassProperties mass_properties(const Solid& solid, double density_kg_m3);

std::string_view to_string(SolidKind kind);

}  // namespace pdtrack
