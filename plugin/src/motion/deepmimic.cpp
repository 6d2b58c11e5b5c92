#include "motion/deepmimic.hpp"

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "motion/text_file.hpp"

namespace pdtrack {
namespace {

// The humanoid of pybullet_data/humanoid/humanoid.urdf (pybullet 3.2.7),
// joint <origin xyz> values in URDF units (Y up, the character faces +X,
// its right is +Z). Every joint's rpy is zero, so joint frames are parallel
// to their parent link's in the zero pose. The wrists are fixed joints.
struct UrdfJoint {
  const char* name;
  int parent;
  Vec3 origin;
};
const std::array<UrdfJoint, 15> urdf_joints = {{
    {"root", -1, {0, 0, 0}},                              // base -> root, fixed (the free root)
    {"chest", 0, {0, 0.944604, 0}},                       // root -> chest, spherical
    {"neck", 1, {0, 0.895576, 0}},                        // chest -> neck, spherical
    {"right_hip", 0, {0, 0, 0.339548}},                   // root -> right_hip, spherical
    {"right_knee", 3, {0, -1.686184, 0}},                 // right_hip -> right_knee, revolute about z
    {"right_ankle", 4, {0, -1.639480, 0}},                // right_knee -> right_ankle, spherical
    {"right_shoulder", 1, {-0.096200, 0.974000, 0.732440}},  // chest -> right_shoulder, spherical
    {"right_elbow", 6, {0, -1.099152, 0}},                // right_shoulder -> right_elbow, revolute about z
    {"right_wrist", 7, {0, -1.035788, 0}},                // right_elbow -> right_wrist, fixed
    {"left_hip", 0, {0, 0, -0.339548}},
    {"left_knee", 9, {0, -1.686184, 0}},
    {"left_ankle", 10, {0, -1.639480, 0}},
    {"left_shoulder", 1, {-0.096200, 0.974000, -0.732440}},
    {"left_elbow", 12, {0, -1.099152, 0}},
    {"left_wrist", 13, {0, -1.035788, 0}},
}};

// Where each joint's values sit in a frame (DeepMimic's humanoid3d layout).
struct Field {
  const char* label;
  int joint;
  int first;  // index in the frame
  bool revolute;
};
const std::array<Field, 12> fields = {{
    {"chest", 1, 8, false},          {"neck", 2, 12, false},           {"right hip", 3, 16, false},
    {"right knee", 4, 20, true},     {"right ankle", 5, 21, false},    {"right shoulder", 6, 25, false},
    {"right elbow", 7, 29, true},    {"left hip", 9, 30, false},       {"left knee", 10, 34, true},
    {"left ankle", 11, 35, false},   {"left shoulder", 12, 39, false}, {"left elbow", 13, 43, true},
}};

[[noreturn]] void fail(std::string_view source, const std::string& what) {
  throw std::runtime_error(std::string(source) + ": " + what);
}

std::string range_label(int first, int count) {
  return count == 1 ? "value " + std::to_string(first)
                    : "values " + std::to_string(first) + "-" + std::to_string(first + count - 1);
}

Quat unit_quat(std::string_view source, int frame, const char* label, int first, const std::array<double, 44>& v) {
  const auto u = static_cast<size_t>(first);
  const Quat q(v[u], v[u + 1], v[u + 2], v[u + 3]);  // w, x, y, z
  const double n = std::sqrt(glm::dot(q, q));
  // The shipped clips hold quaternions up to ~6% off unit length (pybullet
  // normalises them); anything further off is no rotation.
  if (!(n > 0.5 && n < 1.5))
    fail(source, "frame " + std::to_string(frame) + ", " + label + " (" + range_label(first, 4) +
                     "): expected a unit quaternion w, x, y, z, got norm " + std::to_string(n));
  return q / n;
}

}  // namespace

bool looks_like_deepmimic(std::string_view text) {
  size_t i = 0;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n')) ++i;
  return i < text.size() && text[i] == '{' && text.find("\"Frames\"") != std::string_view::npos;
}

SourceClip parse_deepmimic(std::string_view text, std::string_view source) {
  if (text.size() > deepmimic_max_text_bytes) fail(source, "larger than the 1 GiB this importer accepts");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    fail(source, std::string("invalid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) fail(source, "expected a JSON object with a field \"Frames\"");
  if (j.contains("Loop") && !j["Loop"].is_string()) fail(source, "field \"Loop\": expected \"none\" or \"wrap\"");
  if (!j.contains("Frames") || !j["Frames"].is_array())
    fail(source, "field \"Frames\": expected an array of frames of 44 numbers");
  const auto& frames = j["Frames"];
  if (frames.size() < 2) fail(source, "field \"Frames\": expected at least 2 frames, got " + std::to_string(frames.size()));
  if (frames.size() > static_cast<size_t>(deepmimic_max_frames))
    fail(source, "field \"Frames\": more than " + std::to_string(deepmimic_max_frames) + " frames");

  SourceClip clip;
  clip.format = "deepmimic";
  clip.source_name = std::string(source);
  clip.unit_m = deepmimic_unit_m;
  for (const UrdfJoint& u : urdf_joints) clip.joints.push_back({u.name, u.parent, u.origin, {}});
  const size_t nj = clip.joints.size();
  const size_t nf = frames.size();
  clip.times_s.resize(nf);
  clip.local_rotation.assign(nf * nj, identity_quat());
  clip.local_translation.resize(nf * nj);
  double t = 0;
  for (size_t f = 0; f < nf; ++f) {
    const int fi = static_cast<int>(f);
    const auto& frame = frames[f];
    if (!frame.is_array() || frame.size() != static_cast<size_t>(deepmimic_values_per_frame))
      fail(source, "frame " + std::to_string(f) + ": expected an array of 44 numbers, got " +
                       (frame.is_array() ? std::to_string(frame.size()) + " values" : std::string(frame.type_name())));
    std::array<double, 44> v{};
    for (size_t k = 0; k < v.size(); ++k) {
      if (!frame[k].is_number())
        fail(source, "frame " + std::to_string(f) + ", value " + std::to_string(k) + ": expected a number, got " +
                         frame[k].type_name());
      v[k] = frame[k].get<double>();
      if (!std::isfinite(v[k]) || std::abs(v[k]) > 1e6)
        fail(source, "frame " + std::to_string(f) + ", value " + std::to_string(k) + ": expected a finite number");
    }
    // Value 0 is the time from this frame to the next (the last frame's is unused and may be 0).
    if (!((v[0] > 0.0 || (f + 1 == nf && v[0] == 0.0)) && v[0] <= 10.0))
      fail(source, "frame " + std::to_string(f) + ", duration (value 0): expected seconds in (0, 10], got " +
                       std::to_string(v[0]));
    clip.times_s[f] = t;
    t += v[0];
    for (size_t k = 0; k < nj; ++k) clip.local_translation[f * nj + k] = clip.joints[k].offset;
    // The root position is in metres (pybullet's world); URDF units here.
    clip.local_translation[f * nj] = Vec3(v[1], v[2], v[3]) / deepmimic_unit_m;
    clip.local_rotation[f * nj] = unit_quat(source, fi, "root orientation", 4, v);
    for (const Field& field : fields) {
      Quat q;
      if (field.revolute) {
        // URDF <axis xyz="0 0 1">: about the joint frame's z.
        const double a = v[static_cast<size_t>(field.first)];
        q = Quat(std::cos(0.5 * a), 0, 0, std::sin(0.5 * a));
      } else {
        q = unit_quat(source, fi, field.label, field.first, v);
      }
      clip.local_rotation[f * nj + static_cast<size_t>(field.joint)] = q;
    }
  }
  validate_source_clip(clip);
  return clip;
}

SourceClip load_deepmimic(const std::filesystem::path& path) {
  return parse_deepmimic(detail::read_text_file(path, deepmimic_max_text_bytes, "DeepMimic clip"), path.string());
}

}  // namespace pdtrack
