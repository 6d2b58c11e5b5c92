#pragma once
// A body tree's kinetic energy from its bodies' world poses and velocities.
#include <span>

#include "pdtrack/math.hpp"
#include "pdtrack/model.hpp"

namespace pdtrack {

// sum_i 1/2 m_i |v_com,i|^2 + 1/2 omega_i . (R_i I_i R_i^T) omega_i (J).
double kinetic_energy_j(const Model& model, std::span<const BodyPose> poses, std::span<const BodyVelocity> velocities);

}  // namespace pdtrack
