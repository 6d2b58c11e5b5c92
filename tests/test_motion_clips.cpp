// Every clip in ../shared/mocap loads and retargets consistently: frame counts and durations match the files, the joint
// offsets hold to 1e-9 m on every frame at original dimensions, and the
// model's body origins reproduce the captured joint positions where the map
// is exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "motion/bvh.hpp"
#include "motion/deepmimic.hpp"
#include "dynamics/kinematics.hpp"
#include "pdtrack/motion.hpp"
#include "motion/skeleton_map.hpp"
#include "test_support.hpp"

namespace pdtrack {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> shared_clips() {
  std::vector<fs::path> files;
  for (const char* sub : {"mocap/cmu", "mocap/deepmimic"})
    for (const auto& e : fs::directory_iterator(test::shared_dir() / sub))
      if (e.path().extension() == ".bvh" || e.path().extension() == ".txt") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// What the file itself says, read without the library: frame count, the
// time per frame and the clip's length.
struct FileFacts {
  int frames = 0;
  double frame_time_s = 0;
  double duration_s = 0;
};

FileFacts bvh_facts(const std::string& text) {
  FileFacts f;
  std::istringstream in(text);
  std::string line;
  int data_lines = 0;
  bool motion = false, after_time = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!motion) {
      motion = line.rfind("MOTION", 0) == 0;
      continue;
    }
    if (line.rfind("Frames:", 0) == 0) f.frames = std::stoi(line.substr(7));
    else if (line.rfind("Frame Time:", 0) == 0) {
      f.frame_time_s = std::stod(line.substr(11));
      after_time = true;
    } else if (after_time && line.find_first_not_of(" \t") != std::string::npos) ++data_lines;
  }
  EXPECT_EQ(data_lines, f.frames) << "the Frames: line and the data disagree";
  f.duration_s = (f.frames - 1) * f.frame_time_s;
  return f;
}

FileFacts deepmimic_facts(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  FileFacts f;
  f.frames = static_cast<int>(j["Frames"].size());
  for (int k = 0; k + 1 < f.frames; ++k) f.duration_s += j["Frames"][static_cast<size_t>(k)][0].get<double>();
  f.frame_time_s = j["Frames"][0][0].get<double>();
  return f;
}

Vec3 axis(const std::string& label) {
  Vec3 a(0.0);
  a[label[1] - 'X'] = label[0] == '+' ? 1.0 : -1.0;
  return a;
}

TEST(SharedClips, LoadWithMatchingFrameCountsAndDurations) {
  PDTRACK_REQUIRE_SHARED();
  const auto files = shared_clips();
  ASSERT_EQ(files.size(), 12u) << "expected the 8 CMU and 4 DeepMimic clips of ../shared/mocap";
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const bool bvh = file.extension() == ".bvh";
    const FileFacts facts = bvh ? bvh_facts(slurp(file)) : deepmimic_facts(slurp(file));
    const RetargetedMotion m = load_motion(file);
    EXPECT_EQ(m.info.format, bvh ? "bvh" : "deepmimic");
    EXPECT_EQ(m.info.source_frames, facts.frames);
    EXPECT_NEAR(m.info.source_duration_s, facts.duration_s, 1e-9);
    EXPECT_NEAR(m.info.source_rate_hz, (facts.frames - 1) / facts.duration_s, 1e-9);
    // The resampled window starts at the first kept frame and ends at the last.
    const int dropped = m.info.dropped_leading_frames;
    const double kept_s = facts.duration_s - (bvh ? dropped * facts.frame_time_s : 0.0);
    EXPECT_EQ(m.info.frame_count, static_cast<int>(std::floor(kept_s * 100.0 + 1e-7)) + 1);
    EXPECT_EQ(static_cast<int>(m.frames.size()), m.info.frame_count);
    EXPECT_NEAR(m.info.duration_s, (m.info.frame_count - 1) / 100.0, 1e-12);
    EXPECT_LE(m.info.duration_s, kept_s + 1e-9);
    EXPECT_GT(m.info.duration_s, kept_s - 0.01);
    // The converter's T-pose (README: frame 0 of every CMU file) is dropped; DeepMimic has none.
    if (bvh) {
      EXPECT_GE(dropped, 1);
      EXPECT_LE(dropped, 6);
    } else {
      EXPECT_EQ(dropped, 0);
    }
    // The map picked by joint names, and the units it implies (README table).
    if (file.filename().string().rfind("02_", 0) == 0) {
      EXPECT_EQ(m.info.map_name, "CMU MotionBuilder (31 joints)");
      EXPECT_NEAR(m.info.unit_m, 0.0254 / 0.45, 1e-12);
    } else if (bvh) {
      EXPECT_EQ(m.info.map_name, "CMU Daz (43 joints)");
      EXPECT_DOUBLE_EQ(m.info.unit_m, 0.01);
    } else {
      EXPECT_EQ(m.info.map_name, "DeepMimic humanoid (15 links)");
      EXPECT_DOUBLE_EQ(m.info.unit_m, 0.25);
    }
    EXPECT_EQ(m.info.source_up, "+Y");
    EXPECT_EQ(m.info.source_forward, bvh ? "+Z" : "+X");
    // A human: stature-like size between 1.3 and 2.1 m, a plausible mass.
    EXPECT_GT(m.info.size_ratio, 0.8);
    EXPECT_LT(m.info.size_ratio, 1.2);
  }
}

TEST(SharedClips, JointOffsetsHoldOnEveryFrameAtOriginalDimensions) {
  PDTRACK_REQUIRE_SHARED();
  for (const fs::path& file : shared_clips()) {
    SCOPED_TRACE(file.filename().string());
    const RetargetedMotion m = load_motion(file);
    const Model model = motion_model(m);  // Model's constructor checks every primary child lies on +z at d_i
    std::vector<BodyPose> p(static_cast<size_t>(model.body_count()));
    double worst = 0, worst_axis = 0, worst_norm = 0;
    for (const State& s : m.frames) {
      ASSERT_EQ(s.rotation.size(), 18u);
      forward_kinematics(model, s, p);
      for (int i = 0; i < model.body_count(); ++i) {
        worst_norm = std::max(worst_norm, std::abs(glm::length(s.rotation[static_cast<size_t>(i)]) - 1.0));
        if (i == 0) continue;
        const BodyPose& parent = p[static_cast<size_t>(model.parent(i))];
        const Vec3 predicted = parent.origin_world_m + parent.world_from_body * model.body(i).origin_in_parent_m;
        worst = std::max(worst, glm::length(p[static_cast<size_t>(i)].origin_world_m - predicted));
      }
      // The primary child stays on the parent's +z axis at d_i: the rest alignment is consistent.
      for (int i = 0; i < model.body_count(); ++i) {
        const int c = model.primary_child(i);
        if (c < 0) continue;
        const Vec3 tip = world_point(p[static_cast<size_t>(i)], Vec3(0, 0, model.body(i).length_m));
        worst_axis = std::max(worst_axis, glm::length(tip - p[static_cast<size_t>(c)].origin_world_m));
      }
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_LT(worst_axis, 1e-9);
    EXPECT_LT(worst_norm, 1e-12);
  }
}

// The retargeted body origins against the captured joint positions (source
// forward kinematics, converted): exact for every mapped origin, since the
// joints the maps merge carry no rotation that moves an origin. Leaf tips of
// merged chains (CMU's neck, toes and fingers) may differ; their error is
// reported and bounded.
TEST(SharedClips, BodyOriginsReproduceTheCapturedJointPositions) {
  PDTRACK_REQUIRE_SHARED();
  for (const fs::path& file : shared_clips()) {
    SCOPED_TRACE(file.filename().string());
    const bool bvh = file.extension() == ".bvh";
    const SourceClip clip = bvh ? source_clip_from_bvh(load_bvh(file), file.string()) : load_deepmimic(file);
    const SkeletonMap map = select_skeleton_map(clip);
    MotionOptions o;
    o.rate_hz = 1.0 / (clip.times_s[1] - clip.times_s[0]);  // sample exactly the source frames
    const RetargetedMotion m = load_motion(file, o);
    const Model model = motion_model(m);
    const Vec3 up = axis(m.info.source_up), forward = axis(m.info.source_forward);
    const Mat3 C = glm::transpose(Mat3(glm::cross(forward, up), forward, up));
    const double u = m.info.unit_m;
    std::vector<SourcePose> src(static_cast<size_t>(clip.joint_count()));
    std::vector<BodyPose> p(18);
    double worst_origin = 0, worst_tip = 0;
    for (size_t n = 0; n < m.frames.size(); ++n) {
      source_frame_pose(clip, m.info.dropped_leading_frames + static_cast<int>(n), src);
      forward_kinematics(model, m.frames[n], p);
      for (int b = 0; b < 18; ++b) {
        const BodySource& bs = map.bodies[static_cast<size_t>(b)];
        if (bs.synthesize) continue;
        Vec3 o(0.0);
        for (const auto& name : bs.origin) o += src[static_cast<size_t>(clip.find(name))].origin;
        o = u * (C * (o / static_cast<double>(bs.origin.size())));
        worst_origin = std::max(worst_origin, glm::length(o - p[static_cast<size_t>(b)].origin_world_m));
        if (bs.tip.kind == MapTip::Kind::end_site) {
          const SourcePose& j = src[static_cast<size_t>(clip.find(bs.tip.joint))];
          const Vec3 site = u * (C * (j.origin + j.world_from_joint * clip.joints[static_cast<size_t>(clip.find(bs.tip.joint))].end_sites.front()));
          worst_tip = std::max(worst_tip, glm::length(site - world_point(p[static_cast<size_t>(b)], Vec3(0, 0, model.body(b).length_m))));
        }
      }
    }
    std::printf("[          ] %s: body origins within %.2e m of the capture; merged leaf tips within %.3f m\n",
                file.filename().string().c_str(), worst_origin, worst_tip);
    EXPECT_LT(worst_origin, 1e-9);
    EXPECT_LT(worst_tip, 0.1);
  }
}

}  // namespace
}  // namespace pdtrack
