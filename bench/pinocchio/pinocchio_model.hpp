#pragma once
// Our Model and State in Pinocchio's terms, for the speed reference only
// (bench/pinocchio/ is never part of the normal build).
//
// Same tree, same numbering: Pinocchio joint i + 1 (0 is the universe) is our
// body i, its frame our body frame (origin at the joint, inertia diagonal in
// its axes). Coordinates differ only at the root and in quaternion order:
//  - ours  q: root origin (world), glm quats (w, x, y, z); Pinocchio: (x, y, z, w);
//  - ours  v root: [omega_world, v_origin_world];
//    Pinocchio free-flyer: [v_origin, omega] in the root frame (linear first);
//  - ours  a root: time derivatives of ours v; Pinocchio's: of its own v, so
//    a_lin = R^T a_origin_world - omega_root x v_root (the frame turns);
//  - ours  tau root: [moment about the origin; force], world;
//    Pinocchio's: [force; moment about the origin], root frame.
// Spherical joints agree: rate = child's angular velocity relative to its
// parent in the child frame; torque = moment about the joint, child frame.
#include <pinocchio/multibody.hpp>

#include <Eigen/Core>
#include <span>

#include "pdtrack/model.hpp"
#include "pdtrack/state.hpp"

namespace pdtrack::pin {

pinocchio::Model to_pinocchio(const Model& model);

struct PinocchioInput {
  Eigen::VectorXd q, v, a;  // nq = 7 + 4 (n - 1), nv = dof
};
PinocchioInput to_pinocchio(const Model& model, const State& state, std::span<const double> qddot);

// Pinocchio's generalised forces in our layout and frames.
void tau_from_pinocchio(const Model& model, const State& state, const Eigen::VectorXd& tau_pinocchio,
                        std::span<double> tau);

}  // namespace pdtrack::pin
