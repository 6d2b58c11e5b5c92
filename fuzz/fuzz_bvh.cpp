// libFuzzer target: the BVH importer (parse_bvh, format_bvh round trip,
// source_clip_from_bvh, then the whole load_motion_text pipeline).
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string_view>

#include "fuzz_support.hpp"
#include "motion/bvh.hpp"

using namespace pdtrack;

namespace {

void check_document(const BvhDocument& doc) {
  PDTRACK_FUZZ_CHECK(!doc.joints.empty() && doc.frame_count >= 1);
  PDTRACK_FUZZ_CHECK(doc.values.size() == static_cast<size_t>(doc.frame_count) * static_cast<size_t>(doc.channel_count()));
  for (size_t j = 1; j < doc.joints.size(); ++j)
    PDTRACK_FUZZ_CHECK(doc.joints[j].parent >= 0 && static_cast<size_t>(doc.joints[j].parent) < j);
  for (double v : doc.values) PDTRACK_FUZZ_CHECK(std::isfinite(v));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  // Read from the data (BvhReadOptions::frames_from_data): the same
  // invariants, at most one warning, none when the Frames: line is right.
  BvhReadOptions from_data;
  from_data.frames_from_data = true;
  BvhDocument lenient;
  bool lenient_ok = true;
  try {
    lenient = parse_bvh(text, "fuzz.bvh", from_data);
    check_document(lenient);
    PDTRACK_FUZZ_CHECK(lenient.warnings.size() <= 1);
  } catch (const std::runtime_error&) {
    lenient_ok = false;
  }
  BvhDocument doc;
  try {
    doc = parse_bvh(text, "fuzz.bvh");
  } catch (const std::runtime_error&) {
    return 0;  // rejected with a message: fine
  }
  check_document(doc);
  PDTRACK_FUZZ_CHECK(doc.warnings.empty());
  // What the strict read accepts, the lenient one reads the same, silently.
  PDTRACK_FUZZ_CHECK(lenient_ok && lenient.warnings.empty() && lenient.frame_count == doc.frame_count &&
                     lenient.values.size() == doc.values.size() &&
                     std::memcmp(lenient.values.data(), doc.values.data(), doc.values.size() * sizeof(double)) == 0);

  // What format_bvh writes, parse_bvh reads back to the same document.
  const std::string again_text = format_bvh(doc);
  BvhDocument again;
  try {
    again = parse_bvh(again_text, "fuzz.bvh (formatted)");
  } catch (const std::runtime_error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    PDTRACK_FUZZ_CHECK(!"format_bvh wrote a file parse_bvh rejects");
  }
  PDTRACK_FUZZ_CHECK(again.joints.size() == doc.joints.size());
  for (size_t j = 0; j < doc.joints.size(); ++j) {
    PDTRACK_FUZZ_CHECK(again.joints[j].name == doc.joints[j].name);
    PDTRACK_FUZZ_CHECK(again.joints[j].parent == doc.joints[j].parent);
    PDTRACK_FUZZ_CHECK(again.joints[j].channels == doc.joints[j].channels);
    PDTRACK_FUZZ_CHECK(again.joints[j].offset == doc.joints[j].offset);
    PDTRACK_FUZZ_CHECK(again.joints[j].end_sites == doc.joints[j].end_sites);
  }
  PDTRACK_FUZZ_CHECK(again.frame_count == doc.frame_count && again.frame_time_s == doc.frame_time_s);
  PDTRACK_FUZZ_CHECK(again.values.size() == doc.values.size() &&
                     std::memcmp(again.values.data(), doc.values.data(), doc.values.size() * sizeof(double)) == 0);

  try {
    const SourceClip clip = source_clip_from_bvh(doc, "fuzz.bvh");
    for (const Quat& q : clip.local_rotation) PDTRACK_FUZZ_CHECK(fuzz::unit(q));
    for (const Vec3& t : clip.local_translation) PDTRACK_FUZZ_CHECK(fuzz::finite(t));
  } catch (const std::runtime_error&) {
    return 0;
  }
  fuzz::check_pipeline(text, "bvh");
  return 0;
}
