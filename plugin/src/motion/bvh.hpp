#pragma once
// Biovision hierarchy (BVH) files: parse, write, and turn into a SourceClip.
//
// Written for real files (docs/motion.md): any channel order, 0 to 6
// channels per joint, End Sites, zero offsets, CRLF or LF, numbers such as
// `.0083333` or `1.9e-14`. Errors name the source, the line and what was
// expected; nothing in a malformed file can crash the parser (it is a fuzz
// target: text in, document or std::runtime_error out).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "motion/source_clip.hpp"

namespace pdtrack {

enum class BvhChannel : std::uint8_t { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };
std::string_view to_string(BvhChannel c);  // "Xposition", ...

struct BvhJoint {
  std::string name;
  int parent = -1;                   // joints are in file order (a depth-first pre-order)
  Vec3 offset = Vec3(0.0);           // file units
  std::vector<BvhChannel> channels;  // in file order
  std::vector<Vec3> end_sites;
};

struct BvhDocument {
  std::vector<BvhJoint> joints;
  double frame_time_s = 0.0;
  int frame_count = 0;
  std::vector<double> values;  // frame-major, channel_count() per frame, as written (degrees, file units)
  std::vector<std::string> warnings;  // "source:line: ..." (a Frames: line read past: BvhReadOptions)

  int channel_count() const;
};

// Limits that make absurd files fail early instead of exhausting memory.
inline constexpr int bvh_max_joints = 10000;
inline constexpr int bvh_max_frames = 10'000'000;
inline constexpr size_t bvh_max_text_bytes = size_t{1} << 31;

struct BvhReadOptions {
  // A `Frames:` line that disagrees with the number of frame lines that
  // follow it: false, refused (source:line: truncated, or more data); true,
  // every frame line is read and a warning names both counts.
  bool frames_from_data = false;
};

BvhDocument parse_bvh(std::string_view text, std::string_view source_name, const BvhReadOptions& options = {});
BvhDocument load_bvh(const std::filesystem::path& path, const BvhReadOptions& options = {});

// Text of a BVH file (LF, tabs, shortest round-trip numbers). The joints must
// be in a depth-first pre-order, as parse_bvh gives them.
std::string format_bvh(const BvhDocument& doc);

// The clip: rotation channels compose in file order (`Zrotation Xrotation
// Yrotation` is Rz * Rx * Ry), angles in degrees; position channels replace
// the offset's component on their axis (the root's absolute position).
SourceClip source_clip_from_bvh(const BvhDocument& doc, std::string_view source_name);

}  // namespace pdtrack
