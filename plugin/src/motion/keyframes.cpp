#include "motion/keyframes.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "motion/text_file.hpp"
#include "math/rotation.hpp"

namespace pdtrack {
namespace {

using nlohmann::json;
constexpr int components = 3 + 3 * human_body_count;  // root offset, then a rotation vector per body

[[noreturn]] void fail(std::string_view source, const std::string& what) {
  throw std::runtime_error(std::string(source) + ": " + what);
}

Vec3 vec3(std::string_view source, const json& v, const std::string& where, double limit, const char* unit) {
  if (!v.is_array() || v.size() != 3) fail(source, where + ": expected [x, y, z] in " + unit);
  Vec3 r;
  for (int k = 0; k < 3; ++k) {
    const auto& x = v[static_cast<size_t>(k)];
    if (!x.is_number()) fail(source, where + ": expected [x, y, z] in " + unit);
    r[k] = x.get<double>();
    if (!(std::abs(r[k]) <= limit)) fail(source, where + ": expected values within +-" + std::to_string(static_cast<int>(limit)) + " " + unit);
  }
  return r;
}

KeyPose parse_pose(std::string_view source, const json& p, const std::string& where) {
  if (!p.is_object()) fail(source, where + ": expected a pose object");
  KeyPose pose;
  for (const auto& [key, value] : p.items()) {
    if (key == "t" || key == "pose" || key == "comment") continue;
    if (key == "root_offset_m") {
      pose.root_offset_m = vec3(source, value, where + ".root_offset_m", 1000.0, "metres");
    } else if (key == "rotations_deg") {
      if (!value.is_object()) fail(source, where + ".rotations_deg: expected an object of body name: [x, y, z] degrees");
      for (const auto& [body, r] : value.items()) {
        const int b = human_body_index(body);
        if (b < 0) fail(source, where + ".rotations_deg: unknown body '" + body + "' (expected one of the 18 body names)");
        // Rotation vectors are interpolated component-wise: keep them off the pi wrap.
        pose.rotation_deg[static_cast<size_t>(b)] = vec3(source, r, where + ".rotations_deg." + body, 179.0, "degrees");
        if (glm::length(pose.rotation_deg[static_cast<size_t>(b)]) > 179.0)
          fail(source, where + ".rotations_deg." + body + ": expected a rotation of at most 179 degrees");
      }
    } else {
      fail(source, where + ": unknown field '" + key + "' (expected root_offset_m, rotations_deg)");
    }
  }
  return pose;
}

std::array<double, components> flatten(const KeyPose& p) {
  std::array<double, components> v{};
  for (int k = 0; k < 3; ++k) v[static_cast<size_t>(k)] = p.root_offset_m[k];
  for (int b = 0; b < human_body_count; ++b)
    for (int k = 0; k < 3; ++k) v[static_cast<size_t>(3 + 3 * b + k)] = p.rotation_deg[static_cast<size_t>(b)][k];
  return v;
}

// PCHIP slopes (Fritsch-Carlson with Fritsch-Butland weights), zero at the ends.
std::vector<std::array<double, components>> pchip_slopes(const KeyframeMotion& m) {
  const size_t n = m.keys.size();
  std::vector<std::array<double, components>> y(n), d(n);
  for (size_t k = 0; k < n; ++k) y[k] = flatten(m.keys[k].pose);
  for (size_t k = 0; k < n; ++k) d[k].fill(0.0);
  for (size_t k = 1; k + 1 < n; ++k) {
    const double h0 = m.keys[k].t_s - m.keys[k - 1].t_s, h1 = m.keys[k + 1].t_s - m.keys[k].t_s;
    for (size_t c = 0; c < static_cast<size_t>(components); ++c) {
      const double s0 = (y[k][c] - y[k - 1][c]) / h0, s1 = (y[k + 1][c] - y[k][c]) / h1;
      if (s0 * s1 <= 0) continue;  // an extreme or a flat side: stop there
      const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
      d[k][c] = (w0 + w1) / (w0 / s0 + w1 / s1);
    }
  }
  return d;
}

State state_from(const std::array<double, components>& v, const Skeleton& k) {
  State s;
  s.rotation.resize(human_body_count);
  s.velocity.assign(static_cast<size_t>(6 + 3 * (human_body_count - 1)), 0.0);
  s.root_position_world_m = k.rest_origin_world_m[pelvis] + Vec3(v[0], v[1], v[2]);
  const double deg = std::numbers::pi / 180.0;
  for (int b = 0; b < human_body_count; ++b) {
    const auto u = static_cast<size_t>(b);
    const Quat r = quat_from_rotation_vector(deg * Vec3(v[3 + 3 * u], v[4 + 3 * u], v[5 + 3 * u]));
    const Quat rest = b == 0 ? k.rest_world_from_body[0]
                             : glm::conjugate(k.rest_world_from_body[static_cast<size_t>(human_body_parent(b))]) * k.rest_world_from_body[u];
    s.rotation[u] = glm::normalize(rest * r);
  }
  return s;
}

}  // namespace

bool looks_like_keyframes(std::string_view text) {
  return text.find("\"pdtrack-keyframes\"") != std::string_view::npos;
}

KeyframeMotion parse_keyframes(std::string_view text, std::string_view source) {
  if (text.size() > (size_t{1} << 28)) fail(source, "larger than the 256 MiB this importer accepts");
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    fail(source, std::string("invalid JSON (") + e.what() + ")");
  }
  if (!j.is_object()) fail(source, "expected a JSON object (pdtrack keyframes)");
  for (const auto& [key, value] : j.items())
    if (key != "format" && key != "version" && key != "name" && key != "description" && key != "poses" && key != "keys")
      fail(source, "unknown field '" + key + "' (expected format, version, name, description, poses, keys)");
  if (!j.contains("format") || j["format"] != "pdtrack-keyframes") fail(source, "field 'format': expected \"pdtrack-keyframes\"");
  if (!j.contains("version") || j["version"] != 1) fail(source, "field 'version': expected 1");
  KeyframeMotion m;
  if (j.contains("name") && j["name"].is_string()) m.name = j["name"].get<std::string>();
  if (j.contains("description") && j["description"].is_string()) m.description = j["description"].get<std::string>();
  std::map<std::string, KeyPose> poses;
  if (j.contains("poses")) {
    if (!j["poses"].is_object()) fail(source, "field 'poses': expected an object of named poses");
    for (const auto& [name, p] : j["poses"].items()) poses[name] = parse_pose(source, p, "pose '" + name + "'");
  }
  if (!j.contains("keys") || !j["keys"].is_array()) fail(source, "field 'keys': expected an array of keys");
  const auto& keys = j["keys"];
  if (keys.size() < 2 || keys.size() > static_cast<size_t>(keyframes_max_keys))
    fail(source, "field 'keys': expected 2 to " + std::to_string(keyframes_max_keys) + " keys, got " + std::to_string(keys.size()));
  for (size_t k = 0; k < keys.size(); ++k) {
    const std::string where = "key " + std::to_string(k);
    const auto& e = keys[k];
    if (!e.is_object()) fail(source, where + ": expected an object with 't' and a pose");
    if (!e.contains("t") || !e["t"].is_number()) fail(source, where + ", field 't': expected a time in seconds");
    Keyframe key;
    key.t_s = e["t"].get<double>();
    if (!std::isfinite(key.t_s) || std::abs(key.t_s) > 1e6) fail(source, where + ", field 't': expected a finite time in seconds");
    if (k > 0 && !(key.t_s > m.keys.back().t_s)) fail(source, where + ", field 't': times must increase");
    if (e.contains("pose")) {
      if (!e["pose"].is_string()) fail(source, where + ", field 'pose': expected the name of a pose");
      key.pose_name = e["pose"].get<std::string>();
      const auto it = poses.find(key.pose_name);
      if (it == poses.end()) fail(source, where + ", field 'pose': no pose named '" + key.pose_name + "'");
      for (const auto& [f, v] : e.items())
        if (f != "t" && f != "pose" && f != "comment") fail(source, where + ": a key with a named pose has only 't' and 'pose', not '" + f + "'");
      key.pose = it->second;
    } else {
      key.pose = parse_pose(source, e, where);
    }
    m.keys.push_back(std::move(key));
  }
  return m;
}

KeyframeMotion load_keyframes(const std::filesystem::path& path) {
  return parse_keyframes(detail::read_text_file(path, size_t{1} << 28, "keyframe file"), path.string());
}

std::vector<State> sample_keyframes(const KeyframeMotion& m, const Skeleton& skeleton, std::span<const double> times) {
  if (m.keys.size() < 2) throw std::invalid_argument("keyframes: at least 2 keys needed");
  const auto slopes = pchip_slopes(m);
  std::vector<State> out;
  out.reserve(times.size());
  size_t k = 0;
  for (double t : times) {
    t = std::clamp(t, m.keys.front().t_s, m.keys.back().t_s);
    while (k + 2 < m.keys.size() && m.keys[k + 1].t_s <= t) ++k;
    const double t0 = m.keys[k].t_s, h = m.keys[k + 1].t_s - t0;
    const double s = (t - t0) / h;
    // Cubic Hermite basis.
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
    const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    const auto y0 = flatten(m.keys[k].pose), y1 = flatten(m.keys[k + 1].pose);
    std::array<double, components> v{};
    for (size_t c = 0; c < v.size(); ++c)
      v[c] = h00 * y0[c] + h10 * h * slopes[k][c] + h01 * y1[c] + h11 * h * slopes[k + 1][c];
    out.push_back(state_from(v, skeleton));
  }
  return out;
}

State keyframe_state(const KeyframeMotion& m, const Skeleton& skeleton, double t) {
  const double times[1] = {t};
  return sample_keyframes(m, skeleton, times).front();
}

}  // namespace pdtrack
