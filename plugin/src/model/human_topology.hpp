#pragma once
// The 18-body human's topology, written once: each body's name, parent and
// primary child (the child its +z axis points at: d_i is the distance to
// that child's joint; -1 for a leaf, whose d_i is its own segment length).
// The model builder, the retargeting, the skeleton maps and the keyframe
// reader all read this table; the public HumanBody enum (pdtrack/human.hpp)
// names its rows, human_body_name / human_body_parent / human_body_index
// read it for the library's users (docs/conventions.md).
#include <array>
#include <string_view>

#include "pdtrack/human.hpp"

namespace pdtrack {

struct HumanBodyTopology {
  std::string_view name;
  int parent;         // -1 for the root
  int primary_child;  // -1 for a leaf
};

inline constexpr std::array<HumanBodyTopology, human_body_count> human_topology = {{
    {"pelvis", -1, abdomen},
    {"abdomen", pelvis, thorax},
    {"thorax", abdomen, head},
    {"head", thorax, -1},
    {"left_clavicle", thorax, left_upper_arm},
    {"left_upper_arm", left_clavicle, left_forearm},
    {"left_forearm", left_upper_arm, left_hand},
    {"left_hand", left_forearm, -1},
    {"right_clavicle", thorax, right_upper_arm},
    {"right_upper_arm", right_clavicle, right_forearm},
    {"right_forearm", right_upper_arm, right_hand},
    {"right_hand", right_forearm, -1},
    {"left_thigh", pelvis, left_shank},
    {"left_shank", left_thigh, left_foot},
    {"left_foot", left_shank, -1},
    {"right_thigh", pelvis, right_shank},
    {"right_shank", right_thigh, right_foot},
    {"right_foot", right_shank, -1},
}};

constexpr int human_primary_child(int body) { return human_topology.at(static_cast<size_t>(body)).primary_child; }
// The leaves (head, hands, feet): the bodies with no child.
constexpr bool is_human_leaf(int body) { return human_primary_child(body) < 0; }

namespace detail {
// The table is a tree in regular numbering (every parent before its
// children), each primary child is a child of its body, and a body is a
// leaf exactly when no body names it as parent.
constexpr bool human_topology_is_consistent() {
  for (int b = 0; b < human_body_count; ++b) {
    const HumanBodyTopology& t = human_topology[static_cast<size_t>(b)];
    if ((b == 0) != (t.parent < 0) || t.parent >= b) return false;
    if (t.primary_child >= 0 && human_topology[static_cast<size_t>(t.primary_child)].parent != b) return false;
    bool has_child = false;
    for (const HumanBodyTopology& c : human_topology) has_child = has_child || c.parent == b;
    if (has_child != (t.primary_child >= 0)) return false;
  }
  return true;
}
static_assert(human_topology_is_consistent(), "human_topology: not a regular tree with primary children");
}  // namespace detail

}  // namespace pdtrack
