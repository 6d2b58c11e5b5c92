// A BVH whose `Frames:` line disagrees with its data: refused by default (the
// errors of test_motion_errors.cpp); with MotionOptions::bvh_frames_from_data
// (`--frames-from-data`) every frame line is read and MotionInfo::warnings
// names both counts, which `pdtrack motion info` and `pdtrack eval` print.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "motion/bvh.hpp"
#include "pdtrack/motion.hpp"
#include "test_support.hpp"

namespace pdtrack {
namespace {
namespace fs = std::filesystem;

// The project's own walk-like CMU MotionBuilder clip (24 frames).
std::string walk_text() {
  std::ifstream in(test::source_dir() / "fuzz/corpus/bvh/mb_walkish.bvh", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string with_frames_line(std::string text, const std::string& line) {
  const size_t at = text.find("Frames: 24");
  EXPECT_NE(at, std::string::npos);
  return text.replace(at, 10, line);
}

MotionOptions from_data() {
  MotionOptions o;
  o.bvh_frames_from_data = true;
  return o;
}

TEST(MotionWarnings, AnAgreeingFramesLineGivesNoWarningEitherWay) {
  for (bool lenient : {false, true}) {
    MotionOptions o;
    o.bvh_frames_from_data = lenient;
    const RetargetedMotion m = load_motion_text(walk_text(), "walk.bvh", o);
    EXPECT_EQ(m.info.source_frames, 24);
    EXPECT_TRUE(m.info.warnings.empty()) << m.info.warnings.front();
  }
}

TEST(MotionWarnings, AFramesLineThatSaysMoreIsReadAsTheDataHoldsWithAWarning) {
  const std::string text = with_frames_line(walk_text(), "Frames: 30");
  EXPECT_THROW(load_motion_text(text, "walk.bvh"), std::runtime_error);  // the default: refused
  const RetargetedMotion m = load_motion_text(text, "walk.bvh", from_data());
  EXPECT_EQ(m.info.source_frames, 24);
  ASSERT_EQ(m.info.warnings.size(), 1u);
  EXPECT_EQ(m.info.warnings[0], "walk.bvh:186: 'Frames: 30' but the data holds 24 frames; read 24");
  // The frames read are the file's: the same motion as the agreeing file's.
  const RetargetedMotion agreeing = load_motion_text(walk_text(), "walk.bvh");
  ASSERT_EQ(m.frames.size(), agreeing.frames.size());
  for (size_t k = 0; k < m.frames.size(); ++k) {
    EXPECT_EQ(m.frames[k].root_position_world_m, agreeing.frames[k].root_position_world_m) << k;
    EXPECT_EQ(m.frames[k].rotation, agreeing.frames[k].rotation) << k;
  }
}

TEST(MotionWarnings, AFramesLineThatSaysLessIsReadAsTheDataHoldsWithAWarning) {
  const std::string text = with_frames_line(walk_text(), "Frames: 20");
  EXPECT_THROW(load_motion_text(text, "walk.bvh"), std::runtime_error);
  const RetargetedMotion m = load_motion_text(text, "walk.bvh", from_data());
  EXPECT_EQ(m.info.source_frames, 24);
  ASSERT_EQ(m.info.warnings.size(), 1u);
  EXPECT_EQ(m.info.warnings[0], "walk.bvh:186: 'Frames: 20' but the data holds 24 frames; read 24");
}

// Reading past the Frames: line forgives nothing else: a short frame line,
// a bad number, or no frame at all are errors as before.
TEST(MotionWarnings, ReadingFromTheDataStillRefusesMalformedFrames) {
  const std::string head = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\n";
  BvhReadOptions o;
  o.frames_from_data = true;
  const BvhDocument two = parse_bvh(head + "Frames: 5\nFrame Time: 0.1\n1 2 3\n4 5 6\n", "two.bvh", o);
  EXPECT_EQ(two.frame_count, 2);
  EXPECT_EQ(two.values.size(), 6u);
  ASSERT_EQ(two.warnings.size(), 1u);
  EXPECT_EQ(two.warnings[0], "two.bvh:8: 'Frames: 5' but the data holds 2 frames; read 2");
  auto error = [&](const std::string& tail) {
    try {
      parse_bvh(head + tail, "bad.bvh", o);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("Frames: 1\nFrame Time: 0.1\n1 2 3\n4 5\n"), "bad.bvh:11: frame 1 has 2 values, expected 3");
  EXPECT_EQ(error("Frames: 1\nFrame Time: 0.1\n1 2 3\n4 x 6\n"), "bad.bvh:11: frame 1, value 2: 'x' is not a number");
  EXPECT_EQ(error("Frames: 3\nFrame Time: 0.1\n\n"), "bad.bvh:11: the file ends before the first of the 3 frames declared");
}

#ifdef PDTRACK_CLI
TEST(MotionWarnings, MotionInfoAndEvalPrintTheWarning) {
  const fs::path dir = fs::path(PDTRACK_BINARY_DIR) / "test_motion_warnings";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "lying.bvh";
  std::ofstream(file, std::ios::binary) << with_frames_line(walk_text(), "Frames: 30");
  const std::string warning = "lying.bvh:186: 'Frames: 30' but the data holds 24 frames; read 24";
  int status = 0;
  std::string out = test::run_command(std::string(PDTRACK_CLI) + " motion info " + file.string(), status);
  EXPECT_NE(status, 0) << out;  // refused by default
  EXPECT_NE(out.find("lying.bvh:"), std::string::npos) << out;
  out = test::run_command(std::string(PDTRACK_CLI) + " motion info --frames-from-data " + file.string(), status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("  warning          " + file.parent_path().string() + "/" + warning), std::string::npos) << out;
  out = test::run_command(std::string(PDTRACK_CLI) + " motion info --json --frames-from-data " + file.string(), status);
  ASSERT_EQ(status, 0) << out;
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_EQ(j["warnings"][0], file.parent_path().string() + "/" + warning);
  out = test::run_command(std::string(PDTRACK_CLI) + " eval --frames-from-data --methods local --scales 1 " +
                              file.string() + " --json " + (dir / "eval.json").string(),
                          status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("pdtrack: warning: " + file.parent_path().string() + "/" + warning), std::string::npos) << out;
  std::ifstream in(dir / "eval.json");
  EXPECT_EQ(nlohmann::json::parse(in)["clips"][0]["warnings"][0], file.parent_path().string() + "/" + warning);
}
#endif

}  // namespace
}  // namespace pdtrack
