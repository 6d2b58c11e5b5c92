#pragma once
// A rig's skin: which skeleton joints move each vertex, the canonical set
// of surface samples the fit reads, and the meshes as the renderer wants
// them (docs/rigs.md).
#include <string>
#include <utility>
#include <vector>

#include "pdtrack/rig.hpp"
#include "rig/rig_clip.hpp"
#include "rig/rig_scene.hpp"

namespace pdtrack {

// Per scene mesh, each vertex's weights on skeleton joints, normalised to
// sum 1, and where it is in the bind pose: skinned there, sum_j w_j
// scene_from_bone_j offset_j v (Assimp's skinning at the default pose). A
// mesh without bones whose node is in the skeleton moves rigidly with that
// joint; a vertex without weights moves with its mesh's node's joint (or
// the root), at scene_from_mesh v. Meshes outside the skeleton are not part
// of the character (`used` false).
struct MeshSkin {
  bool used = false;
  std::vector<std::uint32_t> begin;                // size vertices + 1
  std::vector<std::pair<int, double>> weights;     // (joint, weight), by joint
  std::vector<Vec3> positions;                     // bind pose, scene
  std::vector<Vec3> normals;                       // bind pose, scene, unit; empty when the mesh has none
  bool flips = false;                              // its bones' frames mirror (the winding turns)
};
std::vector<MeshSkin> mesh_skins(const RigScene& scene, const RigSkeletonData& skeleton);

// A point of the skin in the bind pose, in the scene (file units): every
// vertex once, vertices that coincide and are skinned alike merged, with a
// third of the area of each triangle around it. Sorted, so that the fit's
// sums run in one order whatever the file's vertex order or splitting.
struct SceneSample {
  Vec3 position = Vec3(0.0);
  double area = 0;
  std::vector<std::pair<int, double>> weights;  // (joint, weight)
};
std::vector<SceneSample> skin_samples(const RigScene& scene, const std::vector<MeshSkin>& skins);

// The used meshes for drawing: bind pose in the world, four weights a vertex.
// `world_from_scene` maps the file's scene to pdtrack's world.
std::vector<RigMesh> render_meshes(const RigScene& scene, const std::vector<MeshSkin>& skins,
                                   const Mat4& world_from_scene);

}  // namespace pdtrack
