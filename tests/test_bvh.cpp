// BVH import: a file written from a known synthetic skeleton and motion
// imports back to the same world joint positions,
// through the parser alone and through load_motion's retargeting; real-file
// details (CRLF, `.5`, exponents, any channel order, zero offsets).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "motion/bvh.hpp"
#include "dynamics/kinematics.hpp"
#include "pdtrack/motion.hpp"
#include "test_support.hpp"

namespace pdtrack {
namespace {

namespace fs = std::filesystem;
using Mat4 = glm::dmat4;

// A synthetic skeleton in BVH style: centimetres, Y up, facing +Z, its left
// at +X. The joint names are the 18 bodies', plus a zero-offset joint
// (neck_twist, carrying the head and clavicles as CMU's Spine1 does) and a
// 6-channel prop on the right hand whose translation is animated.
struct SynthJoint {
  const char* name;
  const char* parent;
  Vec3 offset_cm;
  bool end_site = false;
  Vec3 end_cm = Vec3(0.0);
};
const std::vector<SynthJoint> synth = {
    {"pelvis", "", {0, 0, 0}},
    {"abdomen", "pelvis", {0, 16, 0.5}},
    {"thorax", "abdomen", {0, 13, -0.5}},
    {"neck_twist", "thorax", {0, 0, 0}},
    {"head", "neck_twist", {0, 26, 1}, true, {0, 24, 2}},
    {"left_clavicle", "neck_twist", {2, -1, -1}},
    {"left_upper_arm", "left_clavicle", {14, 2, 0}},
    {"left_forearm", "left_upper_arm", {0, -30, 0}},
    {"left_hand", "left_forearm", {0, -27, 1}, true, {0, -9, 0}},
    {"right_clavicle", "neck_twist", {-2, -1, -1}},
    {"right_upper_arm", "right_clavicle", {-14, 2, 0}},
    {"right_forearm", "right_upper_arm", {0, -30, 0}},
    {"right_hand", "right_forearm", {0, -27, 1}, true, {0, -9, 0}},
    {"prop", "right_hand", {0, -12, 3}, true, {0, 0, 10}},
    {"left_thigh", "pelvis", {9, -4, 0}},
    {"left_shank", "left_thigh", {0, -42, 1}},
    {"left_foot", "left_shank", {0, -41, -2}, true, {0, -5, 15}},
    {"right_thigh", "pelvis", {-9, -4, 0}},
    {"right_shank", "right_thigh", {0, -42, 1}},
    {"right_foot", "right_shank", {0, -41, -2}, true, {0, -5, 15}},
};

struct SynthMotion {
  std::vector<std::vector<std::string>> channels;  // per joint, in file order
  std::vector<std::vector<double>> frames;         // values per frame, file order
};

SynthMotion make_motion(int frames, std::mt19937_64& rng) {
  SynthMotion m;
  std::vector<std::string> rot = {"Xrotation", "Yrotation", "Zrotation"};
  std::uniform_real_distribution<double> u(-1, 1);
  for (const SynthJoint& j : synth) {
    std::shuffle(rot.begin(), rot.end(), rng);  // any rotation order
    std::vector<std::string> ch = rot;
    const std::string name = j.name;
    if (name == "pelvis" || name == "prop") {
      // Position channels anywhere among the rotations.
      for (const char* p : {"Xposition", "Yposition", "Zposition"})
        ch.insert(ch.begin() + static_cast<std::ptrdiff_t>(rng() % (ch.size() + 1)), p);
    }
    m.channels.push_back(ch);
  }
  // Smooth motion: per channel a sinusoid with random amplitude, frequency and phase.
  struct Wave {
    double base, amp, freq, phase;
  };
  std::vector<std::vector<Wave>> waves;
  for (size_t j = 0; j < synth.size(); ++j) {
    std::vector<Wave> w;
    for (const std::string& c : m.channels[j]) {
      const bool pos = c.find("position") != std::string::npos;
      const double base = !pos ? 0.0 : (j == 0 ? (c[0] == 'Y' ? 95.0 : 20 * u(rng)) : synth[j].offset_cm[c[0] - 'X']);
      w.push_back({base, pos ? 10 * u(rng) : 60 * u(rng), 0.2 + std::abs(u(rng)), 3 * u(rng)});
    }
    waves.push_back(w);
  }
  for (int f = 0; f < frames; ++f) {
    std::vector<double> v;
    const double t = 0.01 * f;
    for (const auto& w : waves)
      for (const Wave& x : w) v.push_back(x.base + x.amp * std::sin(2 * std::numbers::pi * x.freq * t + x.phase));
    m.frames.push_back(v);
  }
  return m;
}

// The test's own number format: leading-dot, exponent and plain forms mixed,
// all exact to the last bit.
std::string number(double v, int k) {
  char buf[64];
  if (k % 3 == 1) {
    std::snprintf(buf, sizeof buf, "%.17e", v);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (k % 3 == 2 && s.rfind("0.", 0) == 0) s.erase(0, 1);         // .5
  if (k % 3 == 2 && s.rfind("-0.", 0) == 0) s.erase(1, 1);        // -.5
  return s;
}

std::string write_bvh(const SynthMotion& m, double frame_time, const char* eol) {
  std::string out = std::string("HIERARCHY") + eol;
  int k = 0;
  // Joints are listed in pre-order already; close braces by depth.
  std::vector<int> depth(synth.size());
  auto index = [&](const std::string& n) {
    for (size_t i = 0; i < synth.size(); ++i)
      if (n == synth[i].name) return static_cast<int>(i);
    return -1;
  };
  std::vector<int> open;
  for (size_t i = 0; i < synth.size(); ++i) {
    const int p = index(synth[i].parent);
    while (!open.empty() && open.back() != p) {
      const int d = depth[static_cast<size_t>(open.back())];
      out += std::string(static_cast<size_t>(d), '\t') + "}" + eol;
      open.pop_back();
    }
    depth[i] = p < 0 ? 0 : depth[static_cast<size_t>(p)] + 1;
    const std::string ind(static_cast<size_t>(depth[i]), '\t');
    out += ind + (p < 0 ? "ROOT " : "JOINT ") + synth[i].name + eol + ind + "{" + eol + ind + "\tOFFSET";
    for (int a = 0; a < 3; ++a) out += " " + number(synth[i].offset_cm[a], k++);
    out += eol + ind + "\tCHANNELS " + std::to_string(m.channels[i].size());
    for (const auto& c : m.channels[i]) out += " " + c;
    out += eol;
    if (synth[i].end_site) {
      out += ind + "\tEnd Site" + eol + ind + "\t{" + eol + ind + "\t\tOFFSET";
      for (int a = 0; a < 3; ++a) out += " " + number(synth[i].end_cm[a], k++);
      out += eol + ind + "\t}" + eol;
    }
    open.push_back(static_cast<int>(i));
  }
  while (!open.empty()) {
    out += std::string(static_cast<size_t>(depth[static_cast<size_t>(open.back())]), '\t') + "}" + eol;
    open.pop_back();
  }
  out += std::string("MOTION") + eol + "Frames: " + std::to_string(m.frames.size()) + eol + "Frame Time: " + number(frame_time, 2) + eol;
  for (const auto& f : m.frames) {
    for (size_t c = 0; c < f.size(); ++c) out += (c ? " " : "") + number(f[c], k++);
    out += eol;
  }
  return out;
}

// World joint positions (cm, source axes) by 4x4 matrices: an implementation
// independent of the library's quaternion forward kinematics.
size_t synth_index(const std::string& name) {
  for (size_t i = 0; i < synth.size(); ++i)
    if (name == synth[i].name) return i;
  return synth.size();
}

// `sites`: each joint's End Site instead of its origin (the origin when it has none).
std::vector<std::vector<Vec3>> world_positions(const SynthMotion& m, bool sites = false) {
  std::vector<std::vector<Vec3>> out;
  for (const auto& f : m.frames) {
    std::vector<Mat4> M(synth.size());
    std::vector<Vec3> p(synth.size());
    size_t v = 0;
    for (size_t i = 0; i < synth.size(); ++i) {
      Vec3 t = synth[i].offset_cm;
      Mat4 R(1.0);
      for (const auto& c : m.channels[i]) {
        const double x = f[v++];
        const int a = c[0] - 'X';
        if (c.find("position") != std::string::npos) {
          t[a] = x;
        } else {
          Vec3 ax(0.0);
          ax[a] = 1.0;
          R = glm::rotate(R, x * std::numbers::pi / 180.0, ax);
        }
      }
      int parent = -1;
      for (size_t q = 0; q < i; ++q)
        if (std::string(synth[i].parent) == synth[q].name) parent = static_cast<int>(q);
      const Mat4 parent_M = parent < 0 ? Mat4(1.0) : M[static_cast<size_t>(parent)];
      M[i] = parent_M * glm::translate(Mat4(1.0), t) * R;
      p[i] = Vec3(M[i] * glm::dvec4(sites && synth[i].end_site ? synth[i].end_cm : Vec3(0.0), 1.0));
    }
    out.push_back(p);
  }
  return out;
}

TEST(BvhRoundTrip, ParsedFileReproducesTheWorldJointPositions) {
  std::mt19937_64 rng(7);
  for (const char* eol : {"\n", "\r\n"}) {
    const SynthMotion m = make_motion(120, rng);
    const std::string text = write_bvh(m, 0.01, eol);
    const BvhDocument doc = parse_bvh(text, "synthetic.bvh");
    ASSERT_EQ(doc.joints.size(), synth.size());
    EXPECT_EQ(doc.frame_count, 120);
    EXPECT_DOUBLE_EQ(doc.frame_time_s, 0.01);
    const SourceClip clip = source_clip_from_bvh(doc, "synthetic.bvh");
    const auto expected = world_positions(m);
    std::vector<SourcePose> poses(synth.size());
    double worst = 0;
    for (int f = 0; f < clip.frame_count(); ++f) {
      source_frame_pose(clip, f, poses);
      for (size_t j = 0; j < synth.size(); ++j)
        worst = std::max(worst, glm::length(poses[j].origin - expected[static_cast<size_t>(f)][j]));
    }
    EXPECT_LT(worst, 1e-9) << "cm";
    // The library's own writer round-trips the document exactly.
    const BvhDocument again = parse_bvh(format_bvh(doc), "formatted.bvh");
    EXPECT_EQ(again.values, doc.values);
    ASSERT_EQ(again.joints.size(), doc.joints.size());
    for (size_t j = 0; j < doc.joints.size(); ++j) {
      EXPECT_EQ(again.joints[j].name, doc.joints[j].name);
      EXPECT_EQ(again.joints[j].parent, doc.joints[j].parent);
      EXPECT_EQ(again.joints[j].offset, doc.joints[j].offset);
      EXPECT_EQ(again.joints[j].channels, doc.joints[j].channels);
      EXPECT_EQ(again.joints[j].end_sites, doc.joints[j].end_sites);
    }
  }
}

// Through load_motion: a user map for the synthetic skeleton, 100 Hz frames
// (so resampling samples the frames themselves); the model's body origins
// are the file's joint positions, converted to metres, Z up, facing +Y.
TEST(BvhRoundTrip, RetargetedModelReproducesTheWorldJointPositions) {
  std::mt19937_64 rng(11);
  const SynthMotion m = make_motion(150, rng);
  const fs::path dir = fs::path(testing::TempDir()) / "pdtrack_bvh_round_trip";
  fs::create_directories(dir);
  const fs::path bvh = dir / "synthetic.bvh", map = dir / "synthetic_map.json";
  std::ofstream(bvh, std::ios::binary) << write_bvh(m, 0.01, "\n");
  std::string bodies;
  for (int b = 0; b < human_body_count; ++b) {
    const std::string n(human_body_name(b));
    std::string e = "\"origin\": \"" + n + "\"";
    if (b == thorax) e += ", \"rotation\": \"neck_twist\", \"merged\": [\"neck_twist\"]";  // carries head and clavicles
    if (b == head || b == left_hand || b == right_hand || b == left_foot || b == right_foot) e += ", \"tip\": {\"end_site\": \"" + n + "\"}";
    bodies += std::string(b ? ",\n" : "") + "\"" + n + "\": {" + e + "}";
  }
  std::ofstream(map, std::ios::binary) << "{\"format\": \"pdtrack-skeleton-map\", \"version\": 1, \"name\": \"synthetic\", \"bodies\": {" + bodies + "}}";
  MotionOptions o;
  o.map_file = map;
  o.drop_leading_tpose = false;
  const RetargetedMotion r = load_motion(bvh, o);
  EXPECT_EQ(r.info.map_name, "synthetic");
  EXPECT_EQ(r.info.unit_name, "centimetre");  // detected from the rest stature
  EXPECT_EQ(r.info.source_up, "+Y");
  EXPECT_EQ(r.info.source_forward, "+Z");
  ASSERT_EQ(r.frames.size(), 150u);
  const Model model = motion_model(r);
  const auto expected = world_positions(m);
  const auto expected_sites = world_positions(m, true);
  // Y up, facing +Z, left +X  ->  Z up, facing +Y, right +X.
  auto to_world = [](const Vec3& p_cm) { return 0.01 * Vec3(-p_cm.x, p_cm.z, p_cm.y); };
  std::vector<BodyPose> p(18);
  double worst = 0, worst_tip = 0;
  for (size_t f = 0; f < r.frames.size(); ++f) {
    forward_kinematics(model, r.frames[f], p);
    for (int b = 0; b < human_body_count; ++b) {
      const size_t j = synth_index(std::string(human_body_name(b)));
      worst = std::max(worst, glm::length(p[static_cast<size_t>(b)].origin_world_m - to_world(expected[f][j])));
      // The unmerged leaves end at their End Sites.
      if (model.is_leaf(b)) {
        const Vec3 tip = world_point(p[static_cast<size_t>(b)], Vec3(0, 0, model.body(b).length_m));
        worst_tip = std::max(worst_tip, glm::length(tip - to_world(expected_sites[f][j])));
      }
    }
  }
  EXPECT_LT(worst_tip, 1e-9) << "m";
  EXPECT_LT(worst, 1e-9) << "m";
  fs::remove_all(dir);
}

TEST(Bvh, ChannelOrderComposesInFileOrder) {
  // One joint, two orders of the same angles: Rz(90) Rx(90) and Rx(90) Rz(90)
  // move a child at +Y to different places.
  auto child_position = [](const std::string& order, const std::string& values) {
    const std::string text = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 2 " + order +
                             "\nJOINT b\n{\nOFFSET 0 1 0\nCHANNELS 0\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 1\n" + values + "\n";
    const SourceClip c = source_clip_from_bvh(parse_bvh(text, "order.bvh"), "order.bvh");
    std::vector<SourcePose> p(2);
    source_frame_pose(c, 0, p);
    return p[1].origin;
  };
  // Rz(90) Rx(90) y = Rz(90) z = z;  Rx(90) Rz(90) y = Rx(90) (-x) = -x.
  const Vec3 zx = child_position("Zrotation Xrotation", "90 90");
  const Vec3 xz = child_position("Xrotation Zrotation", "90 90");
  EXPECT_NEAR(glm::length(zx - Vec3(0, 0, 1)), 0, 1e-12);
  EXPECT_NEAR(glm::length(xz - Vec3(-1, 0, 0)), 0, 1e-12);
}

TEST(Bvh, RealFileDetails) {
  // Lone CR line ends, a leading '+', `.5` and exponents, keywords in other
  // cases, a name with a space, a brace on the name's line, 0 channels.
  const std::string text =
      "HIERARCHY\rROOT Hips {\r  OFFSET +0 .5 -1e-2\r  CHANNELS 3 Xposition Yposition Zposition\r"
      "  JOINT Left Arm\r  {\r    OFFSET 1 0 0\r    CHANNELS 0\r    end site\r    {\r      OFFSET 1 0 0\r    }\r  }\r}\r"
      "MOTION\rFrames:\t2\rFrame  Time: .0083333\r1 2 3\r\r.5 -.5 5E-1\r";
  const BvhDocument d = parse_bvh(text, "details.bvh");
  ASSERT_EQ(d.joints.size(), 2u);
  EXPECT_EQ(d.joints[1].name, "Left Arm");
  EXPECT_EQ(d.joints[0].offset, Vec3(0, 0.5, -0.01));
  EXPECT_EQ(d.joints[1].end_sites.size(), 1u);
  EXPECT_DOUBLE_EQ(d.frame_time_s, 0.0083333);
  EXPECT_EQ(d.values, (std::vector<double>{1, 2, 3, 0.5, -0.5, 0.5}));
}

// The largest shared clip (3.5 MB) parses whole: every frame, every channel,
// every joint. How fast is bench/bench_bvh.cpp's to show.
TEST(Bvh, TheLargestSharedClipParsesWhole) {
  PDTRACK_REQUIRE_SHARED();
  const BvhDocument d = load_bvh(test::shared_dir() / "mocap/cmu/135_03.bvh");
  EXPECT_EQ(d.frame_count, 2750);
  EXPECT_EQ(d.channel_count(), 132);
  EXPECT_EQ(d.joints.size(), 43u);
  EXPECT_EQ(d.values.size(), 2750u * 132u);
}

}  // namespace
}  // namespace pdtrack
