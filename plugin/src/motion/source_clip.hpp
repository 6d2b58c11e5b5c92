#pragma once
// A motion clip as its own skeleton describes it, before retargeting: the
// common form every importer (BVH, DeepMimic) produces and the retargeting
// reads (docs/motion.md).
//
// Source conventions are kept as they are: source units (unit_m converts
// them), the source's up axis and handedness. The rest pose is every joint
// at its offset with identity rotation (a BVH file's bind pose).
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "math/rotation.hpp"

namespace pdtrack {

struct SourceJoint {
  std::string name;
  int parent = -1;                // parents precede children
  Vec3 offset = Vec3(0.0);        // rest origin in the parent's frame, source units
  std::vector<Vec3> end_sites;    // BVH End Site offsets in this joint's frame, source units
};

struct SourceClip {
  std::string format;       // "bvh", "deepmimic"
  std::string source_name;  // for messages
  std::vector<SourceJoint> joints;
  double unit_m = 0.0;      // metres per source unit; 0: unknown (retargeting detects it)
  std::vector<double> times_s;  // one per frame, strictly increasing, from 0
  // Frame-major, joint_count() entries per frame:
  std::vector<Quat> local_rotation;     // parent_from_joint (the root's: source_world_from_root)
  std::vector<Vec3> local_translation;  // the joint's origin in its parent's frame (the root's: in the source world)

  int joint_count() const { return static_cast<int>(joints.size()); }
  int frame_count() const { return static_cast<int>(times_s.size()); }
  int find(std::string_view name) const;  // -1 when absent
  const Quat& rotation(int frame, int joint) const {
    return local_rotation[static_cast<size_t>(frame) * joints.size() + static_cast<size_t>(joint)];
  }
  const Vec3& translation(int frame, int joint) const {
    return local_translation[static_cast<size_t>(frame) * joints.size() + static_cast<size_t>(joint)];
  }
};

// A source joint's frame in the source world (source units).
struct SourcePose {
  Quat world_from_joint = Quat(1, 0, 0, 0);
  Vec3 origin = Vec3(0.0);
};

// Throws std::runtime_error naming the clip when the joints are not a tree in
// regular order, names repeat, or the per-frame arrays have the wrong sizes.
void validate_source_clip(const SourceClip& clip);

// Forward kinematics of the source skeleton; poses.size() == joint_count().
void source_rest_pose(const SourceClip& clip, std::span<SourcePose> poses);
void source_frame_pose(const SourceClip& clip, int frame, std::span<SourcePose> poses);

}  // namespace pdtrack
