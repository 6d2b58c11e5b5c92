// libFuzzer target: the DeepMimic importer (parse_deepmimic, then the whole
// load_motion_text pipeline).
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "fuzz_support.hpp"
#include "motion/deepmimic.hpp"

using namespace pdtrack;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)looks_like_deepmimic(text);
  SourceClip clip;
  try {
    clip = parse_deepmimic(text, "fuzz.txt");
  } catch (const std::runtime_error&) {
    return 0;
  }
  PDTRACK_FUZZ_CHECK(clip.frame_count() >= 2);
  for (size_t f = 1; f < clip.times_s.size(); ++f) PDTRACK_FUZZ_CHECK(clip.times_s[f] > clip.times_s[f - 1]);
  for (const Quat& q : clip.local_rotation) PDTRACK_FUZZ_CHECK(fuzz::unit(q));
  for (const Vec3& t : clip.local_translation) PDTRACK_FUZZ_CHECK(fuzz::finite(t));
  fuzz::check_pipeline(text, "deepmimic");
  return 0;
}
