#include "motion/source_clip.hpp"

#include <cmath>
#include <stdexcept>
#include <unordered_set>

namespace pdtrack {

int SourceClip::find(std::string_view name) const {
  for (size_t j = 0; j < joints.size(); ++j)
    if (joints[j].name == name) return static_cast<int>(j);
  return -1;
}

void validate_source_clip(const SourceClip& clip) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(clip.source_name + ": " + what); };
  if (clip.joints.empty()) fail("the skeleton has no joints");
  std::unordered_set<std::string_view> names;
  for (int j = 0; j < clip.joint_count(); ++j) {
    const SourceJoint& joint = clip.joints[static_cast<size_t>(j)];
    // Regular order (parent before child) also rules out cycles.
    if (j == 0 ? joint.parent != -1 : (joint.parent < 0 || joint.parent >= j))
      fail("joint '" + joint.name + "': its parent must come before it (the skeleton must be a tree with one root)");
    if (!names.insert(joint.name).second) fail("joint name '" + joint.name + "' appears twice");
  }
  if (clip.frame_count() < 1) fail("the clip has no frames");
  const size_t n = static_cast<size_t>(clip.frame_count()) * clip.joints.size();
  if (clip.local_rotation.size() != n || clip.local_translation.size() != n)
    fail("per-frame arrays do not hold one rotation and translation per joint and frame");
  for (size_t k = 1; k < clip.times_s.size(); ++k)
    if (!(clip.times_s[k] > clip.times_s[k - 1])) fail("frame times must increase");
}

void source_rest_pose(const SourceClip& clip, std::span<SourcePose> poses) {
  for (int j = 0; j < clip.joint_count(); ++j) {
    const SourceJoint& joint = clip.joints[static_cast<size_t>(j)];
    SourcePose& p = poses[static_cast<size_t>(j)];
    p.world_from_joint = identity_quat();
    p.origin = joint.parent < 0 ? joint.offset : poses[static_cast<size_t>(joint.parent)].origin + joint.offset;
  }
}

void source_frame_pose(const SourceClip& clip, int frame, std::span<SourcePose> poses) {
  for (int j = 0; j < clip.joint_count(); ++j) {
    const int parent = clip.joints[static_cast<size_t>(j)].parent;
    SourcePose& p = poses[static_cast<size_t>(j)];
    if (parent < 0) {
      p.world_from_joint = clip.rotation(frame, j);
      p.origin = clip.translation(frame, j);
    } else {
      const SourcePose& pp = poses[static_cast<size_t>(parent)];
      p.world_from_joint = pp.world_from_joint * clip.rotation(frame, j);
      p.origin = pp.origin + pp.world_from_joint * clip.translation(frame, j);
    }
  }
}

}  // namespace pdtrack
