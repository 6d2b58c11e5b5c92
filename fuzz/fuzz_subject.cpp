// libFuzzer target: the subject (anthropometry) file, parse_subject, then
// the model built from it on its default skeleton.
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "fuzz_support.hpp"
#include "pdtrack/human.hpp"
#include "pdtrack/human.hpp"

using namespace pdtrack;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Subject s;
  try {
    s = parse_subject(text, "fuzz.json");
  } catch (const std::runtime_error&) {
    return 0;
  }
  PDTRACK_FUZZ_CHECK(std::isfinite(s.mass_kg) && s.mass_kg >= 1 && s.mass_kg <= 500);
  for (double v : s.inputs_cm) PDTRACK_FUZZ_CHECK(std::isfinite(v) && v > 0 && v <= 500);
  const Skeleton sk = default_skeleton(s);
  for (int b = 0; b < human_body_count; ++b) {
    PDTRACK_FUZZ_CHECK(fuzz::finite(sk.rest_origin_world_m[static_cast<size_t>(b)]));
    PDTRACK_FUZZ_CHECK(fuzz::unit(sk.rest_world_from_body[static_cast<size_t>(b)]));
  }
  try {
    const Model m = build_human_model(s, sk, 1.0);
    PDTRACK_FUZZ_CHECK(std::isfinite(m.total_mass_kg()) && m.total_mass_kg() > 0);
  } catch (const std::invalid_argument&) {
    // The model rejected the subject's solids (a body with no volume): a clear error.
  }
  return 0;
}
