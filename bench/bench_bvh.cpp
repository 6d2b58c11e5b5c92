// BVH import speed on the largest shared CMU clip (135_03.bvh, 3.5 MB,
// 2750 frames x 132 values): the parser on the file's own text, the parser
// on the first quarter, half and whole of the clip (to show the time is
// linear in the frames), and the whole load_motion path (parse, retarget,
// resample to 100 Hz). Skipped with a message when ../shared is absent.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bench_support.hpp"
#include "motion/bvh.hpp"

namespace pdtrack::bench {
namespace {

std::filesystem::path largest_clip() {
  for (const auto& f : cmu_clips())
    if (f.filename() == "135_03.bvh") return f;
  return {};
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Texts {
  std::filesystem::path file = largest_clip();
  std::string whole;  // the file as written
  BvhDocument document;
  Texts() {
    if (file.empty()) return;
    whole = read_text(file);
    document = parse_bvh(whole, file.string());
  }
  // The first `frames` frames, written back by format_bvh.
  std::string first_frames(int frames) const {
    BvhDocument d = document;
    d.frame_count = frames;
    d.values.resize(static_cast<size_t>(frames) * static_cast<size_t>(d.channel_count()));
    return format_bvh(d);
  }
};

const Texts& texts() {
  static const Texts t;
  return t;
}

void BM_ParseBvhFile(benchmark::State& st) {
  const Texts& t = texts();
  if (t.file.empty()) {
    st.SkipWithError("../shared/mocap/cmu/135_03.bvh is absent");
    return;
  }
  for (auto _ : st) benchmark::DoNotOptimize(parse_bvh(t.whole, "135_03.bvh"));
  st.SetBytesProcessed(static_cast<int64_t>(st.iterations()) * static_cast<int64_t>(t.whole.size()));
  st.counters["frames/s"] = benchmark::Counter(static_cast<double>(st.iterations()) * t.document.frame_count,
                                               benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ParseBvhFile)->Unit(benchmark::kMillisecond);

void BM_ParseBvhFrames(benchmark::State& st) {
  const Texts& t = texts();
  if (t.file.empty()) {
    st.SkipWithError("../shared/mocap/cmu/135_03.bvh is absent");
    return;
  }
  const int frames = static_cast<int>(st.range(0));
  const std::string text = t.first_frames(frames);
  for (auto _ : st) benchmark::DoNotOptimize(parse_bvh(text, "135_03.bvh"));
  st.SetComplexityN(frames);
  st.SetBytesProcessed(static_cast<int64_t>(st.iterations()) * static_cast<int64_t>(text.size()));
}
BENCHMARK(BM_ParseBvhFrames)->Arg(687)->Arg(1375)->Arg(2750)->Complexity(benchmark::oN)->Unit(benchmark::kMillisecond);

void BM_LoadMotionBvh(benchmark::State& st) {
  const Texts& t = texts();
  if (t.file.empty()) {
    st.SkipWithError("../shared/mocap/cmu/135_03.bvh is absent");
    return;
  }
  for (auto _ : st) benchmark::DoNotOptimize(load_motion(t.file));
}
BENCHMARK(BM_LoadMotionBvh)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pdtrack::bench
