#pragma once
// A motion clip retargeted to the 18-body human: the paper's "trajectory
// data" (sec. 4.1) before differentiation. load_motion() reads any supported
// format (BVH, DeepMimic JSON, the project's own keyframes), picks the
// skeleton map, fits the model's dimensions to the clip's skeleton and
// resamples to the simulation rate.
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "pdtrack/human_model.hpp"
#include "pdtrack/state.hpp"

namespace pdtrack {

struct MotionInfo {
  std::filesystem::path source_file;
  std::string format;         // "bvh", "deepmimic", "keyframes"
  std::string skeleton_name;  // e.g. "CMU MotionBuilder (31 joints)"
  std::string map_name;       // the skeleton map used
  int source_frames = 0;
  double source_rate_hz = 0;
  double duration_s = 0;      // of the resampled, trimmed motion
};

struct MotionOptions {
  double rate_hz = 100.0;                  // resampling rate (the simulation's)
  bool lowpass = false;                    // the paper's low-pass of the raw capture (off by default)
  double lowpass_hz = 6.0;
  std::filesystem::path map_file;          // a user skeleton map; empty: pick by joint names
  std::filesystem::path subject_file;      // girths and widths to fit; empty: the default subject
  double start_s = 0.0;                    // trim, in seconds of the source clip
  double end_s = std::numeric_limits<double>::infinity();
};

struct RetargetedMotion {
  MotionInfo info;
  Subject subject;            // the default (or given) subject, girths scaled to the clip's size
  Skeleton skeleton;          // the clip's rest skeleton in metres, world Z up, facing +Y
  double rate_hz = 100.0;
  // One configuration per frame at rate_hz (velocities zero), for
  // build_human_model(subject, skeleton, 1.0): the desired motion theta.
  std::vector<State> frames;
};

// Throws std::runtime_error naming the file, the line (BVH) or frame and
// field (JSON), and what was expected.
RetargetedMotion load_motion(const std::filesystem::path& file, const MotionOptions& options = {});

}  // namespace pdtrack
