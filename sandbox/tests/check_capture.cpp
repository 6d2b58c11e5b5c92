// pdtrack-sandbox-check: reads what a headless sandbox run wrote and fails
// (exit 1, with the reason) when it does not show what it must.
//   colours FILE.png MIN_RED MIN_WHITE     red simulated and white desired pixels
//   colours-at-most FILE.png RED WHITE     a control: no more of them than this
//   differ A.png B.png MIN_PIXELS          two screenshots differ
//   exr FILE.exr WIDTH HEIGHT              size, finite colour and depth
//   status LOG FRAME:METHOD...             scripted-key status lines: the method
//                                          reported and a clip time that was not reset
//   pushed LOG BEFORE AFTER                a push between two status lines' frames
//                                          raised the linear error
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "image_files.hpp"

namespace {

bool is_red(const std::uint8_t* p) { return p[0] >= 120 && p[1] <= 0.45 * p[0] && p[2] <= 0.45 * p[0]; }
bool is_white(const std::uint8_t* p) {
  const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
  return lo >= 170 && hi - lo <= 40;
}

int fail(const std::string& why) {
  std::fprintf(stderr, "FAIL: %s\n", why.c_str());
  return 1;
}

int colours(const char* file, long min_red, long min_white, bool at_most = false) {
  const sandbox::Rgba8Image img = sandbox::read_png(file);
  long red = 0, white = 0;
  for (size_t k = 0; k < img.rgba.size(); k += 4) {
    red += is_red(&img.rgba[k]);
    white += is_white(&img.rgba[k]);
  }
  std::printf("%s: %dx%d red %ld white %ld\n", file, img.width, img.height, red, white);
  if (at_most) {
    if (red > min_red) return fail("red pixels where no red character is drawn");
    if (white > min_white) return fail("white pixels where no white character is drawn");
    return 0;
  }
  if (red < min_red) return fail("too few red (simulated) pixels");
  if (white < min_white) return fail("too few white (desired) pixels");
  return 0;
}

int differ(const char* a_file, const char* b_file, long min_pixels) {
  const auto a = sandbox::read_png(a_file), b = sandbox::read_png(b_file);
  if (a.width != b.width || a.height != b.height) return fail("sizes differ");
  long n = 0;
  for (size_t k = 0; k < a.rgba.size(); k += 4) {
    const int d = std::abs(a.rgba[k] - b.rgba[k]) + std::abs(a.rgba[k + 1] - b.rgba[k + 1]) +
                  std::abs(a.rgba[k + 2] - b.rgba[k + 2]);
    n += d > 24;
  }
  std::printf("%s vs %s: %ld pixels differ\n", a_file, b_file, n);
  return n >= min_pixels ? 0 : fail("the screenshots are (nearly) identical");
}

int exr(const char* file, int width, int height) {
  const sandbox::ExrFrame f = sandbox::read_exr(file);
  std::printf("%s: %dx%d\n", file, f.width, f.height);
  if (f.width != width || f.height != height) return fail("EXR size is not the window's");
  double depth_min = INFINITY, depth_max = 0;
  for (float v : f.rgba)
    if (!std::isfinite(v)) return fail("non-finite colour");
  for (float v : f.depth_m) {
    if (!std::isfinite(v) || v <= 0) return fail("non-finite or non-positive depth");
    depth_min = std::min(depth_min, double(v));
    depth_max = std::max(depth_max, double(v));
  }
  std::printf("depth %.3f .. %.3f m\n", depth_min, depth_max);
  // Something was drawn in front of the far plane, and the far plane shows (sky).
  if (!(depth_min < 10.0 && depth_max > depth_min)) return fail("the depth channel shows no scene");
  return 0;
}

struct StatusLine {
  std::string method;
  double clip_time = 0, linear_cm = 0;
};

// "frame F key K method M clip_time T ... linear_cm L" lines by frame.
std::map<long, StatusLine> read_status(const char* log) {
  std::ifstream in(log);
  if (!in) throw std::runtime_error(std::string("cannot read ") + log);
  std::map<long, StatusLine> lines;
  for (std::string line; std::getline(in, line);) {
    std::istringstream s(line);
    std::string first;
    long frame = 0;
    if (!(s >> first >> frame) || first != "frame") continue;
    StatusLine l;
    bool has_method = false;
    for (std::string name, value; s >> name >> value;) {
      if (name == "method") l.method = value, has_method = true;
      if (name == "clip_time") l.clip_time = std::stod(value);
      if (name == "linear_cm") l.linear_cm = std::stod(value);
    }
    if (has_method) lines[frame] = l;
  }
  return lines;
}

int pushed(const char* log, long before, long after) {
  const auto lines = read_status(log);
  if (!lines.count(before) || !lines.count(after)) return fail("no status lines for both frames");
  const double a = lines.at(before).linear_cm, b = lines.at(after).linear_cm;
  std::printf("linear error %.3f cm at frame %ld, %.3f cm at frame %ld\n", a, before, b, after);
  return b > a + 1.0 ? 0 : fail("the push did not move the character off the desired motion");
}

int status(const char* log, int argc, char** argv) {
  std::map<long, std::pair<std::string, double>> lines;  // frame -> method, clip time
  for (const auto& [frame, l] : read_status(log)) lines[frame] = {l.method, l.clip_time};
  double last_t = -1;
  for (int k = 0; k < argc; ++k) {
    const std::string e = argv[k];
    const auto colon = e.find(':');
    const long frame = std::stol(e.substr(0, colon));
    const std::string method = e.substr(colon + 1);
    const auto it = lines.find(frame);
    if (it == lines.end()) return fail("no status line for frame " + std::to_string(frame));
    std::printf("frame %ld: method %s clip_time %.2f\n", frame, it->second.first.c_str(), it->second.second);
    if (it->second.first != method) return fail("frame " + std::to_string(frame) + ": method is not " + method);
    // One 10 ms tick per frame in a bounded run: a switch must not restart the clip.
    if (std::abs(it->second.second - 0.01 * double(frame)) > 0.011)
      return fail("frame " + std::to_string(frame) + ": the clip time was reset");
    if (it->second.second <= last_t) return fail("the clip time went backwards");
    last_t = it->second.second;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string cmd = argc > 1 ? argv[1] : "";
    if (cmd == "colours" && argc == 5) return colours(argv[2], std::atol(argv[3]), std::atol(argv[4]));
    if (cmd == "colours-at-most" && argc == 5) return colours(argv[2], std::atol(argv[3]), std::atol(argv[4]), true);
    if (cmd == "differ" && argc == 5) return differ(argv[2], argv[3], std::atol(argv[4]));
    if (cmd == "exr" && argc == 5) return exr(argv[2], std::atoi(argv[3]), std::atoi(argv[4]));
    if (cmd == "status" && argc >= 4) return status(argv[2], argc - 3, argv + 3);
    if (cmd == "pushed" && argc == 5) return pushed(argv[2], std::atol(argv[3]), std::atol(argv[4]));
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  std::fprintf(stderr, "usage: see the comment at the top of check_capture.cpp\n");
  return 2;
}
