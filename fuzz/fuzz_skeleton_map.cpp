// libFuzzer target: the skeleton-map file, parse_skeleton_map, then
// retargeting a small synthetic CMU-style clip (fuzz/corpus/bvh/mb_walkish.bvh's
// skeleton, built in below) with the map.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "motion/bvh.hpp"
#include "motion/retarget.hpp"
#include "motion/skeleton_map.hpp"

using namespace pdtrack;

namespace {

// A CMU MotionBuilder-style hierarchy (joint names only; offsets made up), 3 frames.
SourceClip make_clip() {
  struct J {
    const char* name;
    int parent;
    double x, y, z;
    bool end;
  };
  const J joints[] = {
      {"Hips", -1, 0, 0, 0, false},          {"LHipJoint", 0, 0, 0, 0, false},
      {"LeftUpLeg", 1, 1.5, -1.8, 0.6, false}, {"LeftLeg", 2, 0.9, -7.2, 0, false},
      {"LeftFoot", 3, 0.3, -7.0, -0.2, false}, {"LeftToeBase", 4, 0.1, -0.6, 2.2, true},
      {"RHipJoint", 0, 0, 0, 0, false},      {"RightUpLeg", 6, -1.5, -1.8, 0.6, false},
      {"RightLeg", 7, -0.9, -7.2, 0, false}, {"RightFoot", 8, -0.3, -7.0, -0.2, false},
      {"RightToeBase", 9, -0.1, -0.6, 2.2, true}, {"LowerBack", 0, 0, 0, 0, false},
      {"Spine", 11, 0, 2.1, -0.1, false},    {"Spine1", 12, 0, 2.1, 0, false},
      {"Neck", 13, 0, 0, 0, false},          {"Neck1", 14, 0, 1.6, 0.1, false},
      {"Head", 15, 0, 1.6, 0.1, true},       {"LeftShoulder", 13, 0, 0, 0, false},
      {"LeftArm", 17, 3.2, 1.0, 0, false},   {"LeftForeArm", 18, 5.3, 0, 0, false},
      {"LeftHand", 19, 3.9, 0, 0, false},    {"LeftFingerBase", 20, 0, 0, 0, false},
      {"LeftHandIndex1", 21, 0.6, 0, 0, true}, {"LThumb", 20, 0, 0, 0, true},
      {"RightShoulder", 13, 0, 0, 0, false}, {"RightArm", 24, -3.2, 1.0, 0, false},
      {"RightForeArm", 25, -5.3, 0, 0, false}, {"RightHand", 26, -3.9, 0, 0, false},
      {"RightFingerBase", 27, 0, 0, 0, false}, {"RightHandIndex1", 28, -0.6, 0, 0, true},
      {"RThumb", 27, 0, 0, 0, true},
  };
  BvhDocument doc;
  for (const J& j : joints) {
    BvhJoint b;
    b.name = j.name;
    b.parent = j.parent;
    b.offset = Vec3(j.x, j.y, j.z);
    b.channels = {BvhChannel::z_rotation, BvhChannel::y_rotation, BvhChannel::x_rotation};
    if (j.parent < 0)
      b.channels.insert(b.channels.begin(), {BvhChannel::x_position, BvhChannel::y_position, BvhChannel::z_position});
    if (j.end) b.end_sites.push_back(Vec3(0, 0.5, 0.5));
    doc.joints.push_back(b);
  }
  doc.frame_count = 3;
  doc.frame_time_s = 1.0 / 120;
  for (int f = 0; f < doc.frame_count; ++f)
    for (int c = 0; c < doc.channel_count(); ++c) doc.values.push_back(c < 3 ? (c == 1 ? 17.0 : 0.1 * f) : 5.0 * f);
  return source_clip_from_bvh(doc, "built-in fuzz clip");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  static const SourceClip clip = make_clip();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  SkeletonMap map;
  try {
    map = parse_skeleton_map(text, "fuzz.json");
  } catch (const std::runtime_error&) {
    return 0;
  }
  for (const BodySource& b : map.bodies) {
    if (b.synthesize) continue;
    PDTRACK_FUZZ_CHECK(!b.origin.empty() && !b.rotation.empty());
  }
  try {
    const Retargeted r = retarget(clip, map, default_subject());
    PDTRACK_FUZZ_CHECK(r.frames.size() == static_cast<size_t>(clip.frame_count()));
    for (const State& s : r.frames) {
      PDTRACK_FUZZ_CHECK(fuzz::finite(s.root_position_world_m));
      for (const Quat& q : s.rotation) PDTRACK_FUZZ_CHECK(fuzz::unit(q));
    }
    for (int b = 0; b < human_body_count; ++b)
      PDTRACK_FUZZ_CHECK(std::isfinite(r.skeleton.length_m[static_cast<size_t>(b)]));
  } catch (const std::runtime_error&) {
    return 0;  // the map does not fit the clip: a message naming the joint
  }
  return 0;
}
