#pragma once
// The paper's 18-body human (sec. 4.1): topology, rest skeleton and the
// Hanavan-Kwon mass model. World convention: Z up, the character faces +Y in
// its rest pose, +X is its right (docs/conventions.md).
#include <array>
#include <string_view>

#include "pdtrack/model.hpp"
#include "pdtrack/subject.hpp"

namespace pdtrack {

// Regular numbering: every parent precedes its children.
enum HumanBody : int {
  pelvis = 0,
  abdomen,
  thorax,
  head,
  left_clavicle,
  left_upper_arm,
  left_forearm,
  left_hand,
  right_clavicle,
  right_upper_arm,
  right_forearm,
  right_hand,
  left_thigh,
  left_shank,
  left_foot,
  right_thigh,
  right_shank,
  right_foot,
};
inline constexpr int human_body_count = 18;

std::string_view human_body_name(int body);
int human_body_parent(int body);

// The joint layout of a human in its rest pose, in the world frame: where each
// body's joint is, how its frame is oriented (+z along its bone) and its
// segment length. From the subject (default_skeleton) or from a motion clip's
// skeleton (retargeting).
struct Skeleton {
  std::array<Vec3, human_body_count> rest_origin_world_m{};
  std::array<Quat, human_body_count> rest_world_from_body{};
  std::array<double, human_body_count> length_m{};  // d_i; a leaf's own segment length
};

// Standing anatomical pose (arms at the sides, feet flat), from the subject's lengths.
Skeleton default_skeleton(const Subject& subject);

// Segment masses (kg) from the regressions of the modified model, normalised
// to the subject's body mass; the upper trunk is split into the thorax and the
// two clavicles by the volume of the cylinder's lateral caps (docs/body-model.md).
std::array<double, human_body_count> segment_masses_kg(const Subject& subject);

// The model: geometry from `skeleton`, every kinematic dimension (joint
// offsets, segment lengths, the solids' axial lengths) multiplied by `scale`;
// masses from the subject, unchanged by `scale` (docs/body-model.md).
Model build_human_model(const Subject& subject, const Skeleton& skeleton, double scale = 1.0);

// The rest pose of a model built from `skeleton` as a State (root at the
// skeleton's pelvis, scaled), at rest.
struct State;
State rest_state(const Model& model, const Skeleton& skeleton, double scale = 1.0);

}  // namespace pdtrack
