#pragma once
// DeepMimic motion clips as pybullet ships them (pybullet_data/data/motions/
// humanoid3d_*.txt): JSON {"Loop": ..., "Frames": [[44 numbers], ...]} for the
// 15-link humanoid of pybullet_data/humanoid/humanoid.urdf.
//
// The humanoid's joint offsets are compiled in (from humanoid.urdf, see
// deepmimic.cpp); the library reads no file but the clip. Source units are
// the URDF's, which pybullet loads with a global scaling of 0.25
// (deepmimic_unit_m); the clip's root positions are in metres and are
// converted to URDF units here so the whole clip has one unit.
#include <filesystem>
#include <string_view>

#include "motion/source_clip.hpp"

namespace pdtrack {

inline constexpr double deepmimic_unit_m = 0.25;
inline constexpr int deepmimic_values_per_frame = 44;
inline constexpr int deepmimic_max_frames = 1'000'000;
inline constexpr size_t deepmimic_max_text_bytes = size_t{1} << 30;

// Errors name the source, the frame and the field ("frame 3, right knee (value 20)").
SourceClip parse_deepmimic(std::string_view json_text, std::string_view source_name);
SourceClip load_deepmimic(const std::filesystem::path& path);

// True when the text looks like a DeepMimic clip (a JSON object with "Frames").
bool looks_like_deepmimic(std::string_view text);

}  // namespace pdtrack
