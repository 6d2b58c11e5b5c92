#include "pdtrack/motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "motion/bvh.hpp"
#include "motion/deepmimic.hpp"
#include "motion/keyframes.hpp"
#include "motion/lowpass.hpp"
#include "motion/motion_pipeline.hpp"
#include "motion/resample.hpp"
#include "motion/retarget.hpp"
#include "motion/skeleton_map.hpp"
#include "motion/text_file.hpp"
#include "math/rotation.hpp"
#include "pdtrack/rig.hpp"

namespace pdtrack {
namespace {

[[noreturn]] void fail(std::string_view source, const std::string& what) {
  throw std::runtime_error(std::string(source) + ": " + what);
}

std::string_view strip_bom(std::string_view t) {
  if (t.size() >= 3 && t.substr(0, 3) == "\xEF\xBB\xBF") t.remove_prefix(3);
  return t;
}

std::string detect_format(std::string_view text) {
  size_t i = 0;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n')) ++i;
  const std::string_view head = text.substr(i, 9);
  if (head.size() == 9) {
    bool match = true;
    for (size_t k = 0; k < 9; ++k) match = match && (head[k] & ~0x20) == "HIERARCHY"[k];
    if (match) return "bvh";
  }
  if (looks_like_keyframes(text)) return "keyframes";
  if (looks_like_deepmimic(text)) return "deepmimic";
  return "";
}

// The largest joint-angle change from frame k to k + 1, over all joints.
double largest_jump_rad(const SourceClip& clip, int k) {
  double m = 0;
  for (int j = 0; j < clip.joint_count(); ++j) m = std::max(m, angle_between_rad(clip.rotation(k, j), clip.rotation(k + 1, j)));
  return m;
}

// A converter's T-pose in front of the capture (cgspeed's CMU BVH), and the
// blend frames some later processing put after it (the papagina and
// animation-toolkit copies): frame 0 jumps to frame 1 by more than 20 degrees
// at some joint and by more than twice the 99th percentile of all jumps.
// Then every frame is dropped until the jumps settle below
// max(5 degrees, 3 x the median jump), at most 30 frames in.
int leading_tpose_frames(const SourceClip& clip) {
  const int n = clip.frame_count();
  if (n < 10) return 0;
  std::vector<double> jumps(static_cast<size_t>(n - 1));
  for (int k = 0; k + 1 < n; ++k) jumps[static_cast<size_t>(k)] = largest_jump_rad(clip, k);
  std::vector<double> sorted = jumps;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double p99 = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
  const double deg = 3.14159265358979323846 / 180.0;
  if (!(jumps[0] > 20 * deg && jumps[0] > 2 * p99)) return 0;
  const double settled = std::max(5 * deg, 3 * median);
  int k = 1;
  while (k < 30 && k + 1 < n && jumps[static_cast<size_t>(k)] > settled) ++k;
  return k < 30 ? k : 1;
}

void drop_first_frames(SourceClip& clip, int count) {
  const auto nj = static_cast<std::ptrdiff_t>(clip.joint_count());
  clip.times_s.erase(clip.times_s.begin(), clip.times_s.begin() + count);
  clip.local_rotation.erase(clip.local_rotation.begin(), clip.local_rotation.begin() + nj * count);
  clip.local_translation.erase(clip.local_translation.begin(), clip.local_translation.begin() + nj * count);
}

void check_options(std::string_view source, const MotionOptions& o) {
  if (!(o.rate_hz >= 1 && o.rate_hz <= 10000)) fail(source, "the resampling rate must lie between 1 and 10000 Hz");
  if (o.lowpass && !(o.lowpass_hz > 0)) fail(source, "the low-pass cutoff must be positive");
  if (std::isnan(o.start_s) || std::isnan(o.end_s) || !(o.end_s > o.start_s))
    fail(source, "the trim window must have start_s < end_s");
  if (!(o.unit_m >= 0)) fail(source, "unit_m must be positive (or 0 to detect it)");
}

// The window [start, end] of the source times, and its resampling.
std::vector<double> window(std::string_view source, const std::vector<double>& times, const MotionOptions& o) {
  const double t0 = std::max(o.start_s, times.front()), t1 = std::min(o.end_s, times.back());
  if (!(t1 - t0 >= 2.0 / o.rate_hz - 1e-9))
    fail(source, "the trim window [" + std::to_string(o.start_s) + ", " + std::to_string(o.end_s) + "] s leaves fewer than 3 frames of the clip's [" +
                     std::to_string(times.front()) + ", " + std::to_string(times.back()) + "] s");
  // An hour at 100 Hz (~0.4 GB of frames). Frame times of up to 10 s let a
  // 175 kB file ask for 7000 s, 1.2 GB and 44 s of work (docs/reliability.md).
  constexpr double max_frames = 360000;
  if ((t1 - t0) * o.rate_hz > max_frames)
    fail(source, "the clip lasts " + std::to_string(t1 - t0) + " s: more than the 360000 frames (an hour at 100 Hz) this importer makes, at " +
                     std::to_string(o.rate_hz) + " Hz");
  return resample_times(t0, t1, o.rate_hz);
}

RetargetedMotion from_keyframes(std::string_view text, std::string_view source, const MotionOptions& o, const Subject& base) {
  const KeyframeMotion km = parse_keyframes(text, source);
  RetargetedMotion m;
  m.subject = base;
  m.skeleton = default_skeleton(base);
  m.info.format = "keyframes";
  m.info.skeleton_name = "pdtrack 18-body default skeleton" + (km.name.empty() ? std::string() : " (" + km.name + ")");
  m.info.map_name = "none (the 18 bodies themselves)";
  m.info.source_frames = static_cast<int>(km.keys.size());
  m.info.source_rate_hz = 0;  // keys, not frames: sampled at rate_hz directly
  m.info.source_duration_s = km.keys.back().t_s - km.keys.front().t_s;
  m.info.unit_m = 1;
  m.info.unit_name = "metre";
  m.info.source_up = "+Z";
  m.info.source_forward = "+Y";
  for (int b = 0; b < human_body_count; ++b) {
    m.info.source_joint_names.emplace_back(human_body_name(b));
    m.info.source_joint_parents.push_back(human_body_parent(b));
    m.info.body_source[static_cast<size_t>(b)] = std::string(human_body_name(b));
  }
  std::vector<double> key_times;
  for (const auto& k : km.keys) key_times.push_back(k.t_s);
  const auto times = window(source, key_times, o);
  m.frames = sample_keyframes(km, m.skeleton, times);
  if (o.lowpass) {
    if (!(o.lowpass_hz < 0.45 * o.rate_hz))
      fail(source, "the low-pass cutoff must be below 0.45 times the rate " + std::to_string(o.rate_hz) + " Hz");
    m.frames = lowpass_states(m.frames, o.rate_hz, o.lowpass_hz);
  }
  m.info.start_s = times.front();
  m.info.end_s = times.back();
  return m;
}

}  // namespace

RetargetedMotion retarget_source_clip(SourceClip clip, std::string_view source, const MotionOptions& o, const Subject& base,
                                      const SkeletonMap& map, bool user_map) {
  RetargetedMotion m;
  m.info.format = clip.format;
  m.info.source_frames = clip.frame_count();
  m.info.source_duration_s = clip.times_s.back() - clip.times_s.front();
  m.info.source_rate_hz = clip.frame_count() > 1 ? (clip.frame_count() - 1) / m.info.source_duration_s : 0;
  for (const auto& j : clip.joints) {
    m.info.source_joint_names.push_back(j.name);
    m.info.source_joint_parents.push_back(j.parent);
  }
  m.info.map_name = map.name;
  m.info.skeleton_name = user_map ? "user map " + map.name : map.name;
  for (int b = 0; b < human_body_count; ++b)
    m.info.body_source[static_cast<size_t>(b)] = describe_body_source(map.bodies[static_cast<size_t>(b)]);
  if (o.drop_leading_tpose) {
    m.info.dropped_leading_frames = leading_tpose_frames(clip);
    drop_first_frames(clip, m.info.dropped_leading_frames);
  }
  if (clip.frame_count() < 2) fail(source, "the clip needs at least 2 frames");
  RetargetOptions ro;
  ro.unit_m = o.unit_m;
  Retargeted r = retarget(clip, map, base, ro);
  m.skeleton = r.skeleton;
  m.subject = r.subject;
  m.info.unit_m = r.unit_m;
  m.info.unit_name = r.unit_name;
  m.info.source_up = r.source_up;
  m.info.source_forward = r.source_forward;
  m.info.size_ratio = r.size_ratio;
  std::vector<State> states = std::move(r.frames);
  if (o.lowpass) {
    // The raw capture is filtered at its own rate, which must be uniform.
    const double dt = (r.times_s.back() - r.times_s.front()) / static_cast<double>(r.times_s.size() - 1);
    for (size_t k = 1; k < r.times_s.size(); ++k)
      if (std::abs(r.times_s[k] - r.times_s[k - 1] - dt) > 1e-3 * dt)
        fail(source, "the low-pass needs uniformly spaced frames; frame " + std::to_string(k) + " is off");
    if (!(o.lowpass_hz < 0.45 / dt))
      fail(source, "the low-pass cutoff " + std::to_string(o.lowpass_hz) + " Hz must be below 0.45 times the clip's " +
                       std::to_string(1.0 / dt) + " Hz frame rate");
    states = lowpass_states(states, 1.0 / dt, o.lowpass_hz);
  }
  const auto times = window(source, r.times_s, o);
  m.frames = resample_states(r.times_s, states, times);
  m.info.start_s = times.front();
  m.info.end_s = times.back();
  return m;
}

void finish_motion(RetargetedMotion& m, std::string_view source, const MotionOptions& o) {
  // The model the frames are for must exist (Model validates the masses and inertias).
  try {
    (void)motion_model(m);
  } catch (const std::invalid_argument& e) {
    fail(source, std::string("the retargeted skeleton gives no valid model: ") + e.what());
  }
  m.rate_hz = o.rate_hz;
  m.info.source_file = std::filesystem::path(std::string(source));
  m.info.frame_count = static_cast<int>(m.frames.size());
  m.info.duration_s = static_cast<double>(m.frames.size() - 1) / o.rate_hz;
  m.info.lowpass = o.lowpass;
  m.info.lowpass_hz = o.lowpass ? o.lowpass_hz : 0.0;
}

void check_motion_options(std::string_view source, const MotionOptions& o) { check_options(source, o); }

namespace {

RetargetedMotion from_clip(SourceClip clip, std::string_view source, const MotionOptions& o, const Subject& base) {
  const SkeletonMap map = o.map_file.empty() ? select_skeleton_map(clip) : load_skeleton_map(o.map_file);
  return retarget_source_clip(std::move(clip), source, o, base, map, !o.map_file.empty());
}

}  // namespace

RetargetedMotion load_motion_text(std::string_view text_in, std::string_view source, const MotionOptions& o) {
  check_options(source, o);
  const std::string_view text = strip_bom(text_in);
  const std::string format = o.format.empty() ? detect_format(text) : o.format;
  const Subject base = o.subject_file.empty() ? default_subject() : load_subject(o.subject_file);
  RetargetedMotion m;
  if (format == "bvh") {
    const BvhDocument doc = parse_bvh(text, source, {.frames_from_data = o.bvh_frames_from_data});
    m = from_clip(source_clip_from_bvh(doc, source), source, o, base);
    m.info.warnings = doc.warnings;
  } else if (format == "deepmimic") {
    m = from_clip(parse_deepmimic(text, source), source, o, base);
  } else if (format == "keyframes") {
    m = from_keyframes(text, source, o, base);
  } else if (format.empty()) {
    fail(source, "unknown motion format: expected a BVH file (starting with HIERARCHY), a DeepMimic clip "
                 "(JSON with \"Frames\") or pdtrack keyframes (JSON with \"format\": \"pdtrack-keyframes\")");
  } else {
    fail(source, "unknown motion format '" + format + "' (expected bvh, deepmimic or keyframes)");
  }
  finish_motion(m, source, o);
  return m;
}

RetargetedMotion load_motion(const std::filesystem::path& file, const MotionOptions& options) {
  if (is_rig_file(file)) return rig_file_motion(file, options);
  const std::string text = detail::read_text_file(file, bvh_max_text_bytes, "motion file");
  RetargetedMotion m = load_motion_text(text, file.string(), options);
  m.info.source_file = file;
  return m;
}

std::filesystem::path default_motion_file() {
  // $PDTRACK_DATA_DIR, else the source tree this library was built from,
  // else the install tree it was installed to.
  const std::filesystem::path name = std::filesystem::path("motions") / "default_punch_kick.json";
  const char* env = std::getenv("PDTRACK_DATA_DIR");
  if (env && *env) return std::filesystem::path(env) / name;
  const std::filesystem::path source = std::filesystem::path(PDTRACK_DATA_DIR) / name;
  if (std::filesystem::exists(source)) return source;
  return std::filesystem::path(PDTRACK_INSTALL_DATA_DIR) / name;
}

Model motion_model(const RetargetedMotion& m, double scale) { return build_human_model(m.subject, m.skeleton, scale); }

}  // namespace pdtrack
