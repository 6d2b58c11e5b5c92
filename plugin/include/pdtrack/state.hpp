#pragma once
// The mutable state of a model: configuration and generalised velocity.
//
// Generalised coordinates (docs/conventions.md), the same the Bullet adapter uses:
//  - root: position of the root body's origin in the world (metres) and
//    rotation world_from_root; velocity [omega_world (rad/s), v_origin_world (m/s)];
//  - joint i >= 1: rotation parent_from_body; velocity = the body's angular
//    velocity relative to its parent, expressed in the body (child) frame, as
//    Bullet's spherical joints define it.
// Generalised vectors (velocities, accelerations, forces) are flat arrays of
// Model::dof() numbers with joint i's block at Model::dof_offset(i).
#include <span>
#include <vector>

#include "pdtrack/model.hpp"

namespace pdtrack {

struct State {
  Vec3 root_position_world_m = Vec3(0.0);
  std::vector<Quat> rotation;    // [0] world_from_root, [i] parent_from_body_i
  std::vector<double> velocity;  // Model::dof() entries

  // All rotations identity, at rest, root at the world origin.
  static State zero(const Model& model);
};

// A 3-vector view of a generalised vector's block.
inline Vec3 block3(std::span<const double> v, int offset) {
  const auto o = static_cast<size_t>(offset);
  return Vec3(v[o], v[o + 1], v[o + 2]);
}
inline void set_block3(std::span<double> v, int offset, const Vec3& x) {
  const auto o = static_cast<size_t>(offset);
  v[o] = x.x;
  v[o + 1] = x.y;
  v[o + 2] = x.z;
}

}  // namespace pdtrack
