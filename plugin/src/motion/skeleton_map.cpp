#include "motion/skeleton_map.hpp"

#include <cmath>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "model/human_topology.hpp"
#include "motion/text_file.hpp"

namespace pdtrack {
namespace {

using nlohmann::json;

[[noreturn]] void fail(std::string_view source, const std::string& what) {
  throw std::runtime_error(std::string(source) + ": " + what);
}

void check_keys(std::string_view source, const json& obj, const std::string& where, std::initializer_list<const char*> allowed) {
  for (const auto& [key, value] : obj.items()) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      fail(source, where + ": unknown field '" + key + "' (expected " + list + ")");
    }
  }
}

std::string get_string(std::string_view source, const json& v, const std::string& where) {
  if (!v.is_string() || v.get<std::string>().empty()) fail(source, where + ": expected a joint name (a non-empty string)");
  return v.get<std::string>();
}

std::vector<std::string> get_names(std::string_view source, const json& v, const std::string& where) {
  std::vector<std::string> out;
  if (v.is_string()) {
    out.push_back(get_string(source, v, where));
  } else if (v.is_array() && !v.empty() && v.size() <= 100) {
    for (size_t k = 0; k < v.size(); ++k) out.push_back(get_string(source, v[k], where + "[" + std::to_string(k) + "]"));
  } else {
    fail(source, where + ": expected a joint name or an array of 1 to 100 joint names");
  }
  return out;
}

MapTip parse_tip(std::string_view source, const json& v, const std::string& where) {
  if (!v.is_object() || v.size() != 1)
    fail(source, where + ": expected one of {\"joint\": name}, {\"end_site\": name}, {\"offset\": [x, y, z]}, "
                 "{\"mesh_toward\": name}, {\"mesh_up\": true}");
  MapTip tip;
  if (v.contains("joint")) {
    tip.kind = MapTip::Kind::joint;
    tip.joint = get_string(source, v["joint"], where + ".joint");
  } else if (v.contains("end_site")) {
    tip.kind = MapTip::Kind::end_site;
    tip.joint = get_string(source, v["end_site"], where + ".end_site");
  } else if (v.contains("offset")) {
    tip.kind = MapTip::Kind::offset;
    const auto& a = v["offset"];
    if (!a.is_array() || a.size() != 3) fail(source, where + ".offset: expected [x, y, z] in source units");
    for (int k = 0; k < 3; ++k) {
      if (!a[static_cast<size_t>(k)].is_number()) fail(source, where + ".offset: expected [x, y, z] in source units");
      tip.offset[k] = a[static_cast<size_t>(k)].get<double>();
    }
    if (!(glm::length(tip.offset) > 0)) fail(source, where + ".offset: expected a non-zero offset");
  } else if (v.contains("mesh_toward")) {
    tip.kind = MapTip::Kind::mesh_toward;
    tip.joint = get_string(source, v["mesh_toward"], where + ".mesh_toward");
  } else if (v.contains("mesh_up")) {
    tip.kind = MapTip::Kind::mesh_up;
    if (v["mesh_up"] != true) fail(source, where + ".mesh_up: expected true");
  } else {
    fail(source, where + ": expected one of {\"joint\": name}, {\"end_site\": name}, {\"offset\": [x, y, z]}, "
                 "{\"mesh_toward\": name}, {\"mesh_up\": true}");
  }
  return tip;
}

// data/maps/*.json, verbatim, embedded at build time (plugin/CMakeLists.txt;
// tests/test_motion_maps.cpp checks that they are equal).
constexpr BuiltinMap builtin_maps[] = {
#include "motion/builtin_maps.inc"
};

}  // namespace

SkeletonMap parse_skeleton_map(std::string_view text, std::string_view source) {
  if (text.size() > (size_t{1} << 20)) fail(source, "larger than 1 MiB; a skeleton map is a few kilobytes");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    fail(source, std::string("invalid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) fail(source, "expected a JSON object (a skeleton map)");
  check_keys(source, j, "skeleton map", {"format", "version", "name", "description", "unit_m", "skeleton_joints", "bodies"});
  if (!j.contains("format") || j["format"] != "pdtrack-skeleton-map")
    fail(source, "field 'format': expected \"pdtrack-skeleton-map\"");
  if (!j.contains("version") || j["version"] != 1) fail(source, "field 'version': expected 1");
  SkeletonMap m;
  if (!j.contains("name") || !j["name"].is_string()) fail(source, "field 'name': expected a string");
  m.name = j["name"].get<std::string>();
  if (j.contains("description")) {
    if (!j["description"].is_string()) fail(source, "field 'description': expected a string");
    m.description = j["description"].get<std::string>();
  }
  if (j.contains("unit_m")) {
    if (!j["unit_m"].is_number()) fail(source, "field 'unit_m': expected metres per source unit");
    m.unit_m = j["unit_m"].get<double>();
    if (!(m.unit_m > 1e-6 && m.unit_m < 1e3)) fail(source, "field 'unit_m': expected metres per source unit in (1e-6, 1000)");
  }
  if (j.contains("skeleton_joints")) m.skeleton_joints = get_names(source, j["skeleton_joints"], "field 'skeleton_joints'");
  if (!j.contains("bodies") || !j["bodies"].is_object())
    fail(source, "field 'bodies': expected an object with an entry for each of the 18 bodies");
  const auto& bodies = j["bodies"];
  for (const auto& [key, value] : bodies.items()) {
    if (human_body_index(key) < 0) fail(source, "field 'bodies': unknown body '" + key + "' (expected the 18 body names, pelvis to right_foot)");
  }
  for (int b = 0; b < human_body_count; ++b) {
    const std::string name(human_body_name(b));
    const std::string where = "body '" + name + "'";
    if (!bodies.contains(name)) fail(source, where + ": missing (every one of the 18 bodies needs an entry)");
    const auto& e = bodies[name];
    if (!e.is_object()) fail(source, where + ": expected an object");
    BodySource& s = m.bodies[static_cast<size_t>(b)];
    if (e.contains("synthesize")) {
      check_keys(source, e, where, {"synthesize"});
      if (e["synthesize"] != true) fail(source, where + ".synthesize: expected true");
      if (b != abdomen && b != left_clavicle && b != right_clavicle)
        fail(source, where + ": only the abdomen and the clavicles can be synthesised");
      s.synthesize = true;
      continue;
    }
    check_keys(source, e, where, {"origin", "rotation", "merged", "tip"});
    if (!e.contains("origin")) fail(source, where + ": missing field 'origin' (the joint at the body's origin)");
    s.origin = get_names(source, e["origin"], where + ".origin");
    s.rotation = e.contains("rotation") ? get_string(source, e["rotation"], where + ".rotation") : s.origin.front();
    if (e.contains("merged")) s.merged = get_names(source, e["merged"], where + ".merged");
    if (e.contains("tip")) {
      if (!is_human_leaf(b)) fail(source, where + ".tip: only the leaves (head, hands, feet) have a tip; the others end at their child");
      s.tip = parse_tip(source, e["tip"], where + ".tip");
    }
  }
  return m;
}

SkeletonMap load_skeleton_map(const std::filesystem::path& path) {
  return parse_skeleton_map(detail::read_text_file(path, size_t{1} << 20, "skeleton map"), path.string());
}

std::vector<BuiltinMap> builtin_skeleton_map_texts() { return {std::begin(builtin_maps), std::end(builtin_maps)}; }

std::vector<SkeletonMap> builtin_skeleton_maps() {
  std::vector<SkeletonMap> maps;
  for (const auto& b : builtin_skeleton_map_texts())
    maps.push_back(parse_skeleton_map(b.json_text, "built-in map " + std::string(b.file_name)));
  return maps;
}

SkeletonMap select_skeleton_map(const SourceClip& clip) {
  std::set<std::string_view> have;
  for (const auto& j : clip.joints) have.insert(j.name);
  int best = -1;
  size_t best_score = 0;
  auto maps = builtin_skeleton_maps();
  for (size_t k = 0; k < maps.size(); ++k) {
    const SkeletonMap& m = maps[k];
    bool complete = true;
    for (const BodySource& b : m.bodies) {
      for (const auto& n : b.origin) complete = complete && have.count(n);
      if (!b.synthesize) complete = complete && have.count(b.rotation);
    }
    if (!complete) continue;
    size_t score = 0;
    for (const auto& n : m.skeleton_joints) score += have.count(n);
    if (best < 0 || score > best_score) {
      best = static_cast<int>(k);
      best_score = score;
    }
  }
  if (best < 0)
    fail(clip.source_name, "no built-in skeleton map fits this skeleton (root '" + clip.joints.front().name + "', " +
                               std::to_string(clip.joint_count()) +
                               " joints); the built-in maps are CMU MotionBuilder, CMU Daz, DeepMimic, Mixamo and "
                               "BCN biped; pass a map file (docs/motion.md)");
  return maps[static_cast<size_t>(best)];
}

bool map_needs_mesh(const SkeletonMap& map) {
  for (const BodySource& b : map.bodies)
    if (b.tip.kind == MapTip::Kind::mesh_toward || b.tip.kind == MapTip::Kind::mesh_up) return true;
  return false;
}

std::string describe_body_source(const BodySource& s) {
  std::string d = s.synthesize ? "synthesised" : s.rotation;
  if (!s.synthesize && (s.origin.size() != 1 || s.origin.front() != s.rotation)) {
    d += " (origin ";
    for (size_t k = 0; k < s.origin.size(); ++k) d += (k ? " + " : "") + s.origin[k];
    d += s.origin.size() > 1 ? ", mean)" : ")";
  }
  for (const auto& x : s.merged) d += ", merges " + x;
  return d;
}

}  // namespace pdtrack
