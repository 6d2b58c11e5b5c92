#pragma once
// The project's own motion format: keyframed poses of the 18-body human on
// a subject's default skeleton, interpolated smoothly (docs/motion.md).
//
// A pose gives the root's offset from its rest position (metres, world) and,
// per body, a rotation vector in degrees about the body's own rest axes
// (docs/conventions.md: legs and trunk x = right, arms x = forward; z along
// the bone), applied after the rest pose: parent_from_body = rest * exp(r).
// Between keys every component follows a monotone piecewise cubic
// (Fritsch-Carlson PCHIP): C1, no overshoot, zero velocity at extremes, so
// the desired accelerations stay bounded.
#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pdtrack/human.hpp"
#include "pdtrack/state.hpp"

namespace pdtrack {

struct KeyPose {
  Vec3 root_offset_m = Vec3(0.0);
  std::array<Vec3, human_body_count> rotation_deg{};  // [0]: the pelvis (root)
};

struct Keyframe {
  double t_s = 0.0;
  std::string pose_name;  // empty for an inline pose
  KeyPose pose;
};

struct KeyframeMotion {
  std::string name;
  std::string description;
  std::vector<Keyframe> keys;  // at least 2, times strictly increasing
};

inline constexpr int keyframes_max_keys = 100000;

// Errors name the source, the key or pose and the field (std::runtime_error).
KeyframeMotion parse_keyframes(std::string_view json_text, std::string_view source_name);
KeyframeMotion load_keyframes(const std::filesystem::path& path);
bool looks_like_keyframes(std::string_view text);

// The motion's pose at time t (clamped to the keys), on `skeleton`.
State keyframe_state(const KeyframeMotion& motion, const Skeleton& skeleton, double t_s);
// One state per time (increasing), linear in the number of keys and times.
std::vector<State> sample_keyframes(const KeyframeMotion& motion, const Skeleton& skeleton, std::span<const double> times_s);

}  // namespace pdtrack
