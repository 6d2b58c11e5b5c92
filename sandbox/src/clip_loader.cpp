#include "clip_loader.hpp"

namespace sandbox {

std::filesystem::path default_motion_file(const std::filesystem::path& data_dir) {
  return data_dir / "motions" / "default_punch_kick.json";
}

pdtrack::RetargetedMotion load_clip(const std::filesystem::path& file) {
  return pdtrack::load_motion(file, pdtrack::MotionOptions{});
}

std::string clip_label(const std::filesystem::path& file) {
  return file.filename().string();
}

}  // namespace sandbox
