#pragma once
// The mass properties of the Hanavan-Kwon solids (pdtrack/model.hpp) in
// closed form (docs/body-model.md, ../shared/docs/body-model.md section 3).
// Masses come from a density; callers rescale to a target mass (inertia
// scales linearly with it).
#include <string_view>

#include "pdtrack/model.hpp"

namespace pdtrack {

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
