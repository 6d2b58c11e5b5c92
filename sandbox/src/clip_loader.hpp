#pragma once
// Loading a clip for the sandbox: any file pdtrack::load_motion reads (BVH,
// DeepMimic, the project's keyframes), or the project's default motion.
#include <filesystem>
#include <string>

#include "pdtrack/motion.hpp"

namespace sandbox {

// The project's default motion under a data folder (data/motions/...).
std::filesystem::path default_motion_file(const std::filesystem::path& data_dir);

// Throws std::runtime_error naming the file (load_motion's message).
pdtrack::RetargetedMotion load_clip(const std::filesystem::path& file);

// A short label for the clip picker.
std::string clip_label(const std::filesystem::path& file);

}  // namespace sandbox
