// `pdtrack eval` and `pdtrack sweep` end to end on a short real clip: the
// JSON's counts and ratios, results independent of the thread count, the
// OpenEXR maps against the CSV, beta = 0 giving World, output files never
// overwritten silently, a malformed motion refused with nothing reported.
#include <gtest/gtest.h>

#include <OpenEXR/ImfArray.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_runs.hpp"
#include "test_support.hpp"

#ifdef PDTRACK_CLI
namespace pdtrack {
namespace {
namespace fs = std::filesystem;

using test::read_json;
using test::run_cli;
fs::path scratch(const std::string& name) { return test::empty_scratch_dir("test_runner/" + name); }

std::string kick() { return (test::shared_dir() / "mocap/deepmimic/humanoid3d_kick.txt").string(); }

TEST(Runner, JsonHasThreeMethodsTimesTwoScalesWithConsistentCountsAndRatios) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path dir = scratch("json");
  const test::CliResult r = run_cli("eval " + kick() + " --json " + (dir / "out.json").string() + " --threads 2");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = read_json(dir / "out.json");
  ASSERT_EQ(j["clips"].size(), 1u);
  const long long steps = j["clips"][0]["steps"];
  EXPECT_GT(steps, 100);
  ASSERT_EQ(j["results"].size(), 6u);
  for (const auto& res : j["results"]) {
    EXPECT_EQ(res["all"]["n"].get<long long>(), 18 * steps);
    EXPECT_EQ(res["leaf"]["n"].get<long long>(), 5 * steps);
    for (const char* block : {"all", "leaf"})
      for (const char* key : {"mean_angular_deg", "mean_linear_cm", "max_angular_deg", "max_linear_cm"}) {
        const double v = res[block][key];
        EXPECT_TRUE(std::isfinite(v) && v > 0) << block << " " << key << " = " << v;
      }
  }
  // The printed normalised tables are the ratios of the numerical values.
  auto result = [&](const std::string& method, double scale) {
    for (const auto& res : j["results"])
      if (res["method"] == method && res["scale"] == scale) return res;
    return nlohmann::json();
  };
  for (double scale : {1.0, 1.1}) {
    const auto local = result("local", scale);
    for (const auto& [method, row] : {std::pair{"world", "World Space"}, std::pair{"lincomp", "Linear Comp"}}) {
      const auto m = result(method, scale);
      char expected[256];
      std::snprintf(expected, sizeof expected, "| %s | %.3f | %.3f | %.3f | %.3f |", row,
                    m["all"]["mean_angular_deg"].get<double>() / local["all"]["mean_angular_deg"].get<double>(),
                    m["all"]["mean_linear_cm"].get<double>() / local["all"]["mean_linear_cm"].get<double>(),
                    m["all"]["max_angular_deg"].get<double>() / local["all"]["max_angular_deg"].get<double>(),
                    m["all"]["max_linear_cm"].get<double>() / local["all"]["max_linear_cm"].get<double>());
      EXPECT_NE(r.out.find(expected), std::string::npos) << expected << "\n" << r.out;
    }
  }
}

TEST(Runner, ResultsAreByteIdenticalWhateverTheThreadCount) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path dir = scratch("threads");
  std::string dumps[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path f = dir / ("t" + std::to_string(k) + ".json");
    const test::CliResult r = run_cli("eval " + kick() + " " + (test::shared_dir() / "mocap/cmu/88_06.bvh").string() +
                         " --json " + f.string() + " --threads " + (k == 0 ? "1" : "3"));
    ASSERT_EQ(r.status, 0) << r.out;
    auto j = read_json(f);
    j.erase("timing");
    dumps[k] = j.dump();
  }
  EXPECT_EQ(dumps[0], dumps[1]);
}

TEST(Runner, ExrErrorMapsHoldTheSameNumbersAsTheCsv) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path dir = scratch("maps");
  const test::CliResult r = run_cli("eval " + kick() + " --methods lincomp --scales 1.1 --csv " + (dir / "csv").string() +
                       " --exr " + (dir / "exr").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const fs::path exr = dir / "exr" / "humanoid3d_kick_lincomp_scale1.1.exr";
  const fs::path csv = dir / "csv" / "humanoid3d_kick_lincomp_scale1.1.csv";
  ASSERT_TRUE(fs::exists(exr) && fs::exists(csv)) << r.out;
  Imf::InputFile in(exr.string().c_str());
  const Imath::Box2i dw = in.header().dataWindow();
  const int width = dw.max.x - dw.min.x + 1, height = dw.max.y - dw.min.y + 1;
  EXPECT_EQ(height, 18);
  std::vector<float> ang(static_cast<size_t>(width * height)), lin(ang.size());
  Imf::FrameBuffer fb;
  fb.insert("angular_deg", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(ang.data()), sizeof(float),
                                      sizeof(float) * static_cast<size_t>(width)));
  fb.insert("linear_cm", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(lin.data()), sizeof(float),
                                    sizeof(float) * static_cast<size_t>(width)));
  in.setFrameBuffer(fb);
  in.readPixels(dw.min.y, dw.max.y);
  std::ifstream c(csv);
  std::string line;
  std::getline(c, line);
  EXPECT_EQ(line, "step,time_s,body,angular_deg,linear_cm");
  long rows = 0;
  while (std::getline(c, line)) {
    std::stringstream ss(line);
    std::string step, t, body, a, l;
    std::getline(ss, step, ',');
    std::getline(ss, t, ',');
    std::getline(ss, body, ',');
    std::getline(ss, a, ',');
    std::getline(ss, l, ',');
    const int x = std::stoi(step) - 1, y = static_cast<int>(rows % 18);
    ASSERT_LT(x, width);
    EXPECT_EQ(std::stof(a), ang[static_cast<size_t>(y * width + x)]) << line;
    EXPECT_EQ(std::stof(l), lin[static_cast<size_t>(y * width + x)]) << line;
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<long>(width) * 18);
  // Outputs are never overwritten unless asked.
  const test::CliResult again = run_cli("eval " + kick() + " --methods lincomp --scales 1.1 --exr " + (dir / "exr").string());
  EXPECT_NE(again.status, 0);
  EXPECT_NE(again.out.find("not overwritten"), std::string::npos) << again.out;
}

// The sweep measures what eval measures; at beta = 0 Linear Compensation is
// exactly World (the property holds end to end, through the simulation).
TEST(Runner, SweepOverBetaAtZeroGivesWorldExactly) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path dir = scratch("sweep");
  const test::CliResult r = run_cli("sweep " + kick() + " --param beta --values 0,1 --methods world,lincomp --scales 1.1 --json " +
                       (dir / "s.json").string() + " --csv " + (dir / "s.csv").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = read_json(dir / "s.json");
  ASSERT_EQ(j["points"].size(), 2u);
  const auto& at0 = j["points"][0]["results"];
  EXPECT_EQ(at0[0]["method"], "world");
  EXPECT_EQ(at0[0]["all"], at0[1]["all"]);
  EXPECT_EQ(at0[0]["leaf"], at0[1]["leaf"]);
  const auto& at1 = j["points"][1]["results"];
  EXPECT_NE(at1[0]["all"]["mean_linear_cm"], at1[1]["all"]["mean_linear_cm"]);
  std::ifstream csv(dir / "s.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "param,value,method,block,n,mean_angular_deg,mean_linear_cm,max_angular_deg,max_linear_cm");
}

// Output files: an existing one is kept unless --force, and one that cannot
// be written is a clear error with a non-zero exit, for every command.
TEST(Runner, OutputFilesAreNeverOverwrittenSilentlyNorLostSilently) {
  const fs::path dir = scratch("outputs");
  const std::string motion = (test::source_dir() / "data/motions/default_punch_kick.json").string();
  const std::string trim = " --start 0 --end 0.3";
  const fs::path kept = dir / "kept.json";
  std::ofstream(kept) << "the user's\n";
  for (const std::string& command :
       {"sweep " + motion + trim + " --param kp --values 200 --methods world --json ",
        "stress " + motion + " --max-seconds 0.3 --methods world --json "}) {
    test::CliResult r = run_cli(command + kept.string());
    EXPECT_NE(r.status, 0) << command;
    EXPECT_NE(r.out.find("kept.json: exists; not overwritten (pass --force to replace it)"), std::string::npos)
        << r.out;
    std::ifstream in(kept);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "the user's");
    // A path that cannot be opened: its folder is a file.
    r = run_cli(command + (kept / "x.json").string());
    EXPECT_NE(r.status, 0) << command;
    EXPECT_NE(r.out.find("x.json: cannot open for writing"), std::string::npos) << r.out;
  }
  const test::CliResult forced = run_cli("sweep " + motion + trim + " --param kp --values 200 --methods world --force --json " +
                            kept.string());
  ASSERT_EQ(forced.status, 0) << forced.out;
  EXPECT_EQ(read_json(kept)["param"], "kp");
}

TEST(Runner, MalformedMotionFailsClearlyAndNothingPartialIsReported) {
  PDTRACK_REQUIRE_SHARED();
  const fs::path dir = scratch("bad");
  const fs::path bad = dir / "broken.bvh";
  std::ofstream(bad) << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n";
  const test::CliResult r = run_cli("eval " + kick() + " " + bad.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("broken.bvh"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("Tracking Results"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace pdtrack
#endif
