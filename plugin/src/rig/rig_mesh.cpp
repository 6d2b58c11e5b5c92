#include "rig/rig_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pdtrack {
namespace {

Vec3 transform_point(const Mat4& m, const Vec3& p) { return Vec3(m * glm::dvec4(p, 1.0)); }

bool lexicographic_less(const Vec3& a, const Vec3& b) {
  if (a.x != b.x) return a.x < b.x;
  if (a.y != b.y) return a.y < b.y;
  return a.z < b.z;
}

}  // namespace

std::vector<MeshSkin> mesh_skins(const RigScene& scene, const RigSkeletonData& sk) {
  std::vector<MeshSkin> skins(scene.meshes.size());
  const size_t nj = sk.node.size();
  std::vector<Mat4> scene_from_mesh_via(nj);  // per joint: scene_from_bone x offset, for this mesh
  std::vector<char> has_offset(nj);
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const SceneMesh& mesh = scene.meshes[m];
    MeshSkin& s = skins[m];
    const int own_joint = sk.joint_of_node[static_cast<size_t>(mesh.node)];
    s.used = !mesh.bone_offsets.empty() || own_joint >= 0;
    if (!s.used) continue;
    std::fill(has_offset.begin(), has_offset.end(), 0);
    for (const auto& [node, offset] : mesh.bone_offsets) {
      const auto j = static_cast<size_t>(sk.joint_of_node[static_cast<size_t>(node)]);
      scene_from_mesh_via[j] = sk.bind_global[j] * offset;
      has_offset[j] = 1;
    }
    const int rigid_joint = own_joint >= 0 ? own_joint : 0;  // unweighted vertices
    const size_t nv = mesh.positions.size();
    s.begin.reserve(nv + 1);
    s.begin.push_back(0);
    s.positions.resize(nv);
    if (!mesh.normals.empty()) s.normals.resize(nv);
    double heaviest = 0;
    for (size_t v = 0; v < nv; ++v) {
      double sum = 0;
      const size_t b0 = mesh.weight_begin.empty() ? 0 : mesh.weight_begin[v];
      const size_t b1 = mesh.weight_begin.empty() ? 0 : mesh.weight_begin[v + 1];
      for (size_t k = b0; k < b1; ++k) sum += mesh.weights[k].weight;
      Vec3 p(0.0), n(0.0);
      if (!(sum > 0)) {
        s.weights.emplace_back(rigid_joint, 1.0);
        const Mat4& M = sk.mesh_global[m];
        p = Vec3(M * glm::dvec4(mesh.positions[v], 1.0));
        if (!mesh.normals.empty()) n = glm::transpose(glm::inverse(Mat3(M))) * mesh.normals[v];
      } else {
        const size_t first = s.weights.size();
        for (size_t k = b0; k < b1; ++k) {
          const auto j = static_cast<size_t>(sk.joint_of_node[static_cast<size_t>(mesh.weights[k].node)]);
          const double w = mesh.weights[k].weight / sum;
          s.weights.emplace_back(static_cast<int>(j), w);
          const Mat4& M = scene_from_mesh_via[j];
          p += w * Vec3(M * glm::dvec4(mesh.positions[v], 1.0));
          if (!mesh.normals.empty()) n += w * (glm::transpose(glm::inverse(Mat3(M))) * mesh.normals[v]);
          if (w > heaviest) heaviest = w, s.flips = glm::determinant(Mat3(M)) < 0;
        }
        std::sort(s.weights.begin() + static_cast<std::ptrdiff_t>(first), s.weights.end());
      }
      if (!std::isfinite(p.x + p.y + p.z))
        throw std::runtime_error(scene.source_name + ": mesh '" + mesh.name + "': vertex " + std::to_string(v) +
                                 " is not finite in the bind pose");
      s.positions[v] = p;
      if (!mesh.normals.empty()) {
        const double len = glm::length(n);
        s.normals[v] = len > 0 && std::isfinite(len) ? n / len : Vec3(0, 0, 1);
      }
      s.begin.push_back(static_cast<std::uint32_t>(s.weights.size()));
    }
  }
  return skins;
}

std::vector<SceneSample> skin_samples(const RigScene& scene, const std::vector<MeshSkin>& skins) {
  std::vector<SceneSample> all;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    if (!skins[m].used) continue;
    const SceneMesh& mesh = scene.meshes[m];
    const MeshSkin& skin = skins[m];
    const size_t first = all.size();
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      SceneSample s;
      s.position = skin.positions[v];
      s.weights.assign(skin.weights.begin() + skin.begin[v], skin.weights.begin() + skin.begin[v + 1]);
      all.push_back(std::move(s));
    }
    for (const auto& t : mesh.triangles) {
      // The area from the corners in a canonical order (the file's winding
      // or first corner must not change the rounding).
      std::array<Vec3, 3> p = {all[first + t[0]].position, all[first + t[1]].position, all[first + t[2]].position};
      std::sort(p.begin(), p.end(), lexicographic_less);
      const double third = glm::length(glm::cross(p[1] - p[0], p[2] - p[0])) / 6.0;
      for (auto i : t) all[first + i].area += third;
    }
  }
  // Coinciding vertices skinned alike are one point of the surface.
  auto less = [](const SceneSample& a, const SceneSample& b) {
    if (a.position != b.position) return lexicographic_less(a.position, b.position);
    return a.weights < b.weights;
  };
  std::sort(all.begin(), all.end(), less);
  std::vector<SceneSample> out;
  for (SceneSample& s : all) {
    if (!out.empty() && out.back().position == s.position && out.back().weights == s.weights)
      out.back().area += s.area;
    else
      out.push_back(std::move(s));
  }
  return out;
}

std::vector<RigMesh> render_meshes(const RigScene& scene, const std::vector<MeshSkin>& skins,
                                   const Mat4& world_from_scene) {
  std::vector<RigMesh> out;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    if (!skins[m].used) continue;
    const SceneMesh& mesh = scene.meshes[m];
    const MeshSkin& skin = skins[m];
    const Mat3 rotation = Mat3(world_from_scene) / glm::length(Vec3(world_from_scene[0]));  // C (unit_m divided out)
    const bool flips = skin.flips;  // a mirrored bone turns the winding
    RigMesh r;
    r.name = mesh.name;
    const size_t nv = mesh.positions.size();
    r.positions_world_m.reserve(nv);
    for (const Vec3& p : skin.positions) r.positions_world_m.emplace_back(transform_point(world_from_scene, p));
    for (const auto& t : mesh.triangles) {
      r.triangles.push_back(t[0]);
      r.triangles.push_back(flips ? t[2] : t[1]);
      r.triangles.push_back(flips ? t[1] : t[2]);
    }
    if (!skin.normals.empty()) {
      for (const Vec3& n : skin.normals) r.normals_world.emplace_back(rotation * n);
    } else {
      // Smooth normals from the faces, weighted by their area.
      std::vector<Vec3> acc(nv, Vec3(0.0));
      for (size_t k = 0; k + 2 < r.triangles.size(); k += 3) {
        const Vec3 a(r.positions_world_m[r.triangles[k]]), b(r.positions_world_m[r.triangles[k + 1]]),
            c(r.positions_world_m[r.triangles[k + 2]]);
        const Vec3 n = glm::cross(b - a, c - a);
        for (int i = 0; i < 3; ++i) acc[r.triangles[k + static_cast<size_t>(i)]] += n;
      }
      for (const Vec3& n : acc) {
        const double len = glm::length(n);
        r.normals_world.emplace_back(len > 0 ? n / len : Vec3(0, 0, 1));
      }
    }
    // The four largest weights, renormalised.
    r.bones.resize(nv, glm::u16vec4(0));
    r.weights.resize(nv, glm::vec4(0.0f));
    std::vector<std::pair<double, int>> w;
    for (size_t v = 0; v < nv; ++v) {
      w.clear();
      for (auto k = skin.begin[v]; k < skin.begin[v + 1]; ++k) w.emplace_back(skin.weights[k].second, skin.weights[k].first);
      std::sort(w.begin(), w.end(), [](const auto& x, const auto& y) { return x.first != y.first ? x.first > y.first : x.second < y.second; });
      double sum = 0;
      for (size_t k = 0; k < std::min<size_t>(4, w.size()); ++k) sum += w[k].first;
      for (size_t k = 0; k < std::min<size_t>(4, w.size()); ++k) {
        r.bones[v][static_cast<int>(k)] = static_cast<std::uint16_t>(w[k].second);
        r.weights[v][static_cast<int>(k)] = static_cast<float>(w[k].first / sum);
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace pdtrack
