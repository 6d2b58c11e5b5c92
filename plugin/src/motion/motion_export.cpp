#include "motion/motion_export.hpp"

#include <array>
#include <charconv>
#include <vector>

#include "dynamics/kinematics.hpp"

namespace pdtrack {
namespace {

// Shortest round-trip text of a double: exports read back exactly.
void num(std::string& out, double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  out.append(buf.data(), r.ptr);
}

void quat(std::string& out, const Quat& q, const char* sep) {
  num(out, q.w);
  out += sep;
  num(out, q.x);
  out += sep;
  num(out, q.y);
  out += sep;
  num(out, q.z);
}

void vec(std::string& out, const Vec3& v, const char* sep) {
  num(out, v.x);
  out += sep;
  num(out, v.y);
  out += sep;
  num(out, v.z);
}

}  // namespace

std::string motion_csv(const RetargetedMotion& m) {
  const Model model = motion_model(m);
  std::vector<BodyPose> poses(static_cast<size_t>(model.body_count()));
  std::string out =
      "frame,time_s,body,parent,origin_x_m,origin_y_m,origin_z_m,world_qw,world_qx,world_qy,world_qz,"
      "local_qw,local_qx,local_qy,local_qz\n";
  for (size_t f = 0; f < m.frames.size(); ++f) {
    forward_kinematics(model, m.frames[f], poses);
    for (int b = 0; b < model.body_count(); ++b) {
      const auto u = static_cast<size_t>(b);
      out += std::to_string(f) + ",";
      num(out, static_cast<double>(f) / m.rate_hz);
      out += "," + model.body(b).name + "," + (b == 0 ? std::string() : model.body(model.parent(b)).name) + ",";
      vec(out, poses[u].origin_world_m, ",");
      out += ",";
      quat(out, poses[u].world_from_body, ",");
      out += ",";
      quat(out, m.frames[f].rotation[u], ",");
      out += "\n";
    }
  }
  return out;
}

std::string motion_json(const RetargetedMotion& m) {
  const Model model = motion_model(m);
  std::vector<BodyPose> poses(static_cast<size_t>(model.body_count()));
  std::string out = "{\"format\": \"pdtrack-body-transforms\", \"version\": 1, \"rate_hz\": ";
  num(out, m.rate_hz);
  out += ", \"bodies\": [";
  for (int b = 0; b < model.body_count(); ++b) out += std::string(b ? ", " : "") + "\"" + model.body(b).name + "\"";
  out += "],\n \"frames\": [";
  for (size_t f = 0; f < m.frames.size(); ++f) {
    forward_kinematics(model, m.frames[f], poses);
    out += f ? ",\n  {\"t_s\": " : "\n  {\"t_s\": ";
    num(out, static_cast<double>(f) / m.rate_hz);
    out += ", \"origin_m\": [";
    for (size_t b = 0; b < poses.size(); ++b) {
      out += b ? ", [" : "[";
      vec(out, poses[b].origin_world_m, ", ");
      out += "]";
    }
    out += "], \"world_wxyz\": [";
    for (size_t b = 0; b < poses.size(); ++b) {
      out += b ? ", [" : "[";
      quat(out, poses[b].world_from_body, ", ");
      out += "]";
    }
    out += "], \"local_wxyz\": [";
    for (size_t b = 0; b < poses.size(); ++b) {
      out += b ? ", [" : "[";
      quat(out, m.frames[f].rotation[b], ", ");
      out += "]";
    }
    out += "]}";
  }
  out += "\n ]}\n";
  return out;
}

}  // namespace pdtrack
