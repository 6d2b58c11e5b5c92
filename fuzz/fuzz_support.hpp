#pragma once
// Shared by the libFuzzer targets (fuzz/README.md): invariants that abort,
// so that libFuzzer records the input as a crash.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string_view>

#include "pdtrack/motion.hpp"
#include "math/rotation.hpp"

namespace pdtrack::fuzz {

[[noreturn]] inline void violated(const char* what, const char* file, int line) {
  std::fprintf(stderr, "fuzz invariant violated at %s:%d: %s\n", file, line, what);
  std::abort();
}
#define PDTRACK_FUZZ_CHECK(cond) \
  do {                           \
    if (!(cond)) ::pdtrack::fuzz::violated(#cond, __FILE__, __LINE__); \
  } while (0)

inline bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
inline bool unit(const Quat& q) {
  const double n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  return std::isfinite(n) && std::abs(n - 1.0) < 1e-6;
}

// What load_motion_text promises for a motion it returns: finite unit
// configurations at the rate asked, a skeleton and subject a model can be
// built from (the model validates masses and inertias itself).
inline void check_motion(const RetargetedMotion& m) {
  PDTRACK_FUZZ_CHECK(m.frames.size() >= 3);
  PDTRACK_FUZZ_CHECK(m.info.frame_count == static_cast<int>(m.frames.size()));
  for (const State& s : m.frames) {
    PDTRACK_FUZZ_CHECK(finite(s.root_position_world_m));
    PDTRACK_FUZZ_CHECK(s.rotation.size() == static_cast<size_t>(human_body_count));
    for (const Quat& q : s.rotation) PDTRACK_FUZZ_CHECK(unit(q));
  }
  for (int b = 0; b < human_body_count; ++b) {
    PDTRACK_FUZZ_CHECK(finite(m.skeleton.rest_origin_world_m[static_cast<size_t>(b)]));
    PDTRACK_FUZZ_CHECK(unit(m.skeleton.rest_world_from_body[static_cast<size_t>(b)]));
    PDTRACK_FUZZ_CHECK(std::isfinite(m.skeleton.length_m[static_cast<size_t>(b)]));
  }
  PDTRACK_FUZZ_CHECK(std::isfinite(m.subject.mass_kg) && m.subject.mass_kg > 0);
}

// Runs the whole importer (format detection, map, retargeting, resampling)
// on text the format parser accepted. Errors must be std::runtime_error
// naming the source; anything else (another exception type, a crash, a
// sanitizer report, a non-finite frame) is a bug.
inline void check_pipeline(std::string_view text, const char* format) {
  MotionOptions o;
  o.format = format;
  RetargetedMotion m;
  try {
    m = load_motion_text(text, "fuzz", o);
  } catch (const std::runtime_error&) {
    return;
  }
  check_motion(m);
  try {
    (void)motion_model(m);
  } catch (const std::invalid_argument&) {
    // The model's own validation (masses, inertias): a clear error, not a crash.
  }
}

}  // namespace pdtrack::fuzz
