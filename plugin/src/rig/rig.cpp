// load_rig: the scene read (rig_scene), its skeleton and bind pose as a clip
// (rig_clip), the map and the mesh tips, the retargeting of the bind pose
// (the rig's Skeleton), the fit (rig_fit), the meshes and bones for drawing
// and posing (rig_mesh, rig_pose). docs/rigs.md.
#include "pdtrack/rig.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "motion/motion_pipeline.hpp"
#include "motion/retarget.hpp"
#include "motion/skeleton_map.hpp"
#include "rig/rig_clip.hpp"
#include "rig/rig_fit.hpp"
#include "rig/rig_mesh.hpp"
#include "rig/rig_scene.hpp"

namespace pdtrack {
namespace {

[[noreturn]] void fail(std::string_view source, const std::string& what) {
  throw std::runtime_error(std::string(source) + ": " + what);
}

// Bone limit: the render meshes index bones with 16 bits.
constexpr size_t max_bones = 65535;

std::string body_label(int b) { return "body '" + std::string(human_body_name(b)) + "'"; }

// The joint each body follows (its map's rotation joint), -1 if synthesised.
std::array<int, human_body_count> rotation_joints(const SourceClip& clip, const SkeletonMap& map) {
  std::array<int, human_body_count> j{};
  for (int b = 0; b < human_body_count; ++b) {
    const BodySource& s = map.bodies[static_cast<size_t>(b)];
    j[static_cast<size_t>(b)] = s.synthesize ? -1 : clip.find(s.rotation);
    if (!s.synthesize && j[static_cast<size_t>(b)] < 0)
      fail(clip.source_name, "skeleton map '" + map.name + "': " + body_label(b) + " rotation names bone '" + s.rotation +
                                 "', which the rig does not have");
  }
  return j;
}

struct Following {
  std::vector<int> body;    // per joint: the body it moves with
  std::vector<int> mapped;  // per joint: the body it drives, or -1
  std::vector<char> rigid;  // posed rigidly with `body`: a mapped joint, or one above every mapped joint
};

// A joint moves with the body of its nearest ancestor (itself included) that
// is a body's rotation joint; the joints above them all move with the pelvis.
Following following(const SourceClip& clip, const std::array<int, human_body_count>& rotation_joint) {
  const auto n = static_cast<size_t>(clip.joint_count());
  Following f{std::vector<int>(n, pelvis), std::vector<int>(n, -1), std::vector<char>(n, 0)};
  for (int b = 0; b < human_body_count; ++b)
    if (rotation_joint[static_cast<size_t>(b)] >= 0) f.mapped[static_cast<size_t>(rotation_joint[static_cast<size_t>(b)])] = b;
  std::vector<char> under_mapped(n, 0);
  for (size_t j = 0; j < n; ++j) {
    const int p = clip.joints[j].parent;
    const bool parent_under = p >= 0 && under_mapped[static_cast<size_t>(p)];
    under_mapped[j] = f.mapped[j] >= 0 || parent_under;
    if (f.mapped[j] >= 0)
      f.body[j] = f.mapped[j];
    else if (p >= 0)
      f.body[j] = f.body[static_cast<size_t>(p)];
    f.rigid[j] = f.mapped[j] >= 0 || !under_mapped[j];
  }
  return f;
}

// The mesh tips of the map (mesh_toward, mesh_up) as offsets: where the
// body's skin (vertices at least half skinned to it) ends along the ray.
void resolve_mesh_tips(SkeletonMap& map, const SourceClip& bind, const std::vector<SceneSample>& samples,
                       const Following& f) {
  std::vector<SourcePose> rest(static_cast<size_t>(bind.joint_count()));
  source_rest_pose(bind, rest);
  auto origin = [&](int b) {
    Vec3 s(0.0);
    const auto& names = map.bodies[static_cast<size_t>(b)].origin;
    for (const auto& n : names) {
      const int j = bind.find(n);
      if (j < 0)
        fail(bind.source_name, "skeleton map '" + map.name + "': " + body_label(b) + " origin names bone '" + n +
                                   "', which the rig does not have");
      s += rest[static_cast<size_t>(j)].origin;
    }
    return s / static_cast<double>(names.size());
  };
  for (int b : {head, left_hand, right_hand, left_foot, right_foot}) {
    MapTip& tip = map.bodies[static_cast<size_t>(b)].tip;
    if (tip.kind != MapTip::Kind::mesh_toward && tip.kind != MapTip::Kind::mesh_up) continue;
    const int jr = bind.find(map.bodies[static_cast<size_t>(b)].rotation);
    const Vec3 from = rest[static_cast<size_t>(jr)].origin;
    Vec3 d(0.0);
    if (tip.kind == MapTip::Kind::mesh_up) {
      d = origin(head) - origin(thorax);
    } else {
      const int jt = bind.find(tip.joint);
      if (jt < 0)
        fail(bind.source_name, "skeleton map '" + map.name + "': " + body_label(b) + " tip names bone '" + tip.joint +
                                   "', which the rig does not have");
      d = rest[static_cast<size_t>(jt)].origin - from;
    }
    const double n = glm::length(d);
    if (!(n > 0)) fail(bind.source_name, body_label(b) + ": its tip's direction has zero length (the bones coincide)");
    d /= n;
    double reach = -1;
    for (const SceneSample& s : samples) {
      double w = 0;
      for (const auto& [joint, weight] : s.weights)
        if (f.body[static_cast<size_t>(joint)] == b) w += weight;
      if (w >= 0.5) reach = std::max(reach, glm::dot(s.position - from, d));
    }
    if (!(reach > 0))
      fail(bind.source_name, body_label(b) + ": no vertex mostly skinned to it lies beyond its joint, so its tip (where the mesh ends) is unknown");
    tip.kind = MapTip::Kind::offset;
    tip.offset = reach * d;
    tip.joint.clear();
  }
}

Mat4 rigid_mat4(const Mat3& rotation_scale, const Vec3& translation) {
  Mat4 m(rotation_scale);
  m[3] = glm::dvec4(translation, 1.0);
  return m;
}

std::string label(const std::filesystem::path& file) { return file.filename().string(); }

Rig build_rig(const RigScene& scene, const RigOptions& o) {
  const std::string& source = scene.source_name;
  const RigSkeletonData sk = find_rig_skeleton(scene);
  if (sk.node.size() > max_bones) fail(source, "more than " + std::to_string(max_bones) + " bones");
  const SourceClip bind = rig_source_clip(scene, sk, -1);
  validate_source_clip(bind);
  SkeletonMap map = o.map_file.empty() ? select_skeleton_map(bind) : load_skeleton_map(o.map_file);
  const auto rotation_joint = rotation_joints(bind, map);
  const Following f = following(bind, rotation_joint);

  const std::vector<MeshSkin> skins = mesh_skins(scene, sk);
  const std::vector<SceneSample> samples = skin_samples(scene, skins);
  if (samples.empty()) fail(source, "no mesh is attached to the skeleton: nothing to fit a body to");
  resolve_mesh_tips(map, bind, samples, f);

  // The bind pose retargeted: the rig's 18-body skeleton, units and axes.
  RetargetOptions ro;
  ro.unit_m = o.unit_m;
  const Subject base = default_subject();
  const Retargeted r = retarget(bind, map, base, ro);
  const double u = r.unit_m;
  const Mat4 world_from_scene = rigid_mat4(u * r.world_from_source, r.rest_shift_world_m);
  const Quat world_from_scene_q = glm::normalize(glm::quat_cast(r.world_from_source));

  // The fit, from the samples in the world.
  std::vector<SkinSample> world_samples;
  world_samples.reserve(samples.size());
  for (const SceneSample& s : samples) {
    SkinSample w;
    w.position_world_m = Vec3(world_from_scene * glm::dvec4(s.position, 1.0));
    w.area_m2 = s.area * u * u;
    for (const auto& [joint, weight] : s.weights) w.body_weight[static_cast<size_t>(f.body[static_cast<size_t>(joint)])] += weight;
    world_samples.push_back(w);
  }
  BodyFit fit = fit_body(world_samples, r.skeleton, base, r.size_ratio, source);

  Rig rig;
  rig.subject = fit.subject;
  rig.skeleton = r.skeleton;
  rig.fit = fit.bodies;
  rig.world_from_file = world_from_scene;
  for (size_t j = 0; j < sk.node.size(); ++j) {
    RigBone b;
    b.name = bind.joints[j].name;
    b.parent = sk.parent[j];
    b.body = f.mapped[j];
    b.follows = f.body[j];
    b.rigid = f.rigid[j] != 0;
    b.rest_world.world_from_body = glm::normalize(world_from_scene_q * sk.bind_rotation[j]);
    b.rest_world.origin_world_m = Vec3(world_from_scene * glm::dvec4(sk.bind_origin[j], 1.0));
    rig.bones.push_back(std::move(b));
  }
  rig.meshes = render_meshes(scene, skins, world_from_scene);

  // The animations, and every bone's motion relative to its parent.
  auto anims = std::make_shared<RigAnimations>();
  (void)rig_source_clip(scene, sk, -1, &anims->bind_locals, u);
  for (size_t a = 0; a < scene.animations.size(); ++a) {
    RigAnimation an;
    an.name = scene.animations[a].name;
    an.clip = rig_source_clip(scene, sk, static_cast<int>(a), &an.locals, u);
    anims->animations.push_back(std::move(an));
  }
  anims->map = map;
  anims->unit_m = u;

  RigInfo& i = rig.info;
  i.source_file = source;
  i.format = scene.format;
  i.node_count = static_cast<int>(scene.nodes.size());
  for (const SourceJoint& j : bind.joints) {
    i.bone_names.push_back(j.name);
    i.bone_parents.push_back(j.parent);
  }
  for (char c : sk.skinning) i.skinning_bone_count += c;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    if (!skins[m].used) {
      i.ignored_meshes.push_back(scene.meshes[m].name);
      continue;
    }
    ++i.mesh_count;
    i.vertex_count += static_cast<int>(scene.meshes[m].positions.size());
    i.triangle_count += static_cast<int>(scene.meshes[m].triangles.size());
  }
  for (const RigAnimation& an : anims->animations) {
    i.animation_names.push_back(an.name);
    i.animation_duration_s.push_back(an.clip.times_s.back());
    i.animation_frames.push_back(an.clip.frame_count());
  }
  i.map_name = (o.map_file.empty() ? "" : "user map ") + map.name;
  i.unit_m = u;
  i.unit_name = r.unit_name;
  i.source_up = r.source_up;
  i.source_forward = r.source_forward;
  double lo = 1e300, hi = -1e300;
  for (const SkinSample& s : world_samples) lo = std::min(lo, s.position_world_m.z), hi = std::max(hi, s.position_world_m.z);
  i.height_m = hi - lo;
  for (int b = 0; b < human_body_count; ++b)
    i.body_source[static_cast<size_t>(b)] = describe_body_source(map.bodies[static_cast<size_t>(b)]);
  rig.animations = std::move(anims);

  // The fitted character must give a valid model.
  try {
    (void)build_human_model(rig.subject, rig.skeleton, 1.0);
  } catch (const std::invalid_argument& e) {
    fail(source, std::string("the body fitted to the mesh gives no valid model: ") + e.what());
  }
  return rig;
}

}  // namespace

bool is_rig_file(const std::filesystem::path& file) {
  std::string e = file.extension().string();
  if (e.empty()) return false;
  e.erase(0, 1);
  for (char& c : e) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return is_rig_extension(e);
}

Rig load_rig(const std::filesystem::path& file, const RigOptions& options) {
  return build_rig(import_rig_scene(file), options);
}

Rig load_rig_from_memory(std::span<const std::byte> bytes, std::string_view extension, std::string_view source_name,
                         const RigOptions& options) {
  return build_rig(import_rig_scene_from_memory(bytes, extension, source_name), options);
}

int rig_animation_index(const Rig& rig, std::string_view name) {
  for (size_t a = 0; a < rig.info.animation_names.size(); ++a)
    if (rig.info.animation_names[a] == name) return static_cast<int>(a);
  return -1;
}

RetargetedMotion rig_motion(const Rig& rig, int animation, const MotionOptions& options) {
  const std::string source = rig.info.source_file.string();
  const auto& anims = rig.animations->animations;
  if (animation < 0 || animation >= static_cast<int>(anims.size()))
    fail(source, "no animation " + std::to_string(animation) + " (the rig has " + std::to_string(anims.size()) + ")");
  if (!options.subject_file.empty())
    fail(source, "a rig's subject is fitted to its mesh; a subject file applies to motion clips only");
  check_motion_options(source, options);
  const RigAnimation& an = anims[static_cast<size_t>(animation)];
  if (an.clip.frame_count() < 2)
    fail(source, "animation '" + an.name + "' holds a single pose (no key times apart): nothing to track");
  MotionOptions o = options;
  o.map_file.clear();
  o.unit_m = rig.animations->unit_m;
  RetargetedMotion m = retarget_source_clip(an.clip, source, o, default_subject(), rig.animations->map,
                                            rig.info.map_name.rfind("user map ", 0) == 0);
  // The same bind pose and map give the rig's skeleton; the subject is the fitted one.
  for (int b = 0; b < human_body_count; ++b)
    if (m.skeleton.length_m[static_cast<size_t>(b)] != rig.skeleton.length_m[static_cast<size_t>(b)])
      throw std::logic_error("rig_motion: the animation's rest skeleton is not the rig's");
  m.subject = rig.subject;
  // The animation in the rig's world (world_from_file): where its bind pose
  // stands on the floor over the origin, as the meshes and bones are. (A BVH
  // clip keeps its capture's positions; a rig's scene origin is often at
  // the hips, which would put the feet a metre under the floor.)
  const Vec3 shift(rig.world_from_file[3]);
  for (State& f : m.frames) f.root_position_world_m += shift;
  m.info.format = an.clip.format;
  m.info.skeleton_name = rig.info.map_name + ", animation '" + an.name + "'";
  finish_motion(m, source, o);
  return m;
}

RetargetedMotion retarget_to_rig(const RetargetedMotion& motion, const Rig& rig) {
  RetargetedMotion out = motion;
  const Subject base = default_subject();
  const double s = size_ratio(rig.skeleton, base) / size_ratio(motion.skeleton, base);
  for (State& f : out.frames) f.root_position_world_m *= s;
  out.subject = rig.subject;
  out.skeleton = rig.skeleton;
  out.info.skeleton_name = motion.info.skeleton_name + ", on the character of " + label(rig.info.source_file);
  out.info.size_ratio = size_ratio(rig.skeleton, base);
  try {
    (void)motion_model(out);
  } catch (const std::invalid_argument& e) {
    fail(rig.info.source_file.string(), std::string("the rig's character gives no valid model: ") + e.what());
  }
  return out;
}

RetargetedMotion rig_file_motion(const std::filesystem::path& file, const MotionOptions& options) {
  RigOptions ro;
  ro.map_file = options.map_file;
  ro.unit_m = options.unit_m;
  const Rig rig = load_rig(file, ro);
  if (rig.info.animation_names.empty())
    fail(file.string(), "the rig has no animation to track (another clip can drive its character: retarget_to_rig, docs/rigs.md)");
  int index = 0;
  if (!options.animation.empty()) {
    index = rig_animation_index(rig, options.animation);
    if (index < 0) {
      std::string list;
      for (const auto& n : rig.info.animation_names) list += (list.empty() ? "'" : ", '") + n + "'";
      fail(file.string(), "no animation '" + options.animation + "' (the rig has " + list + ")");
    }
  }
  RetargetedMotion m = rig_motion(rig, index, options);
  m.info.source_file = file;
  return m;
}

}  // namespace pdtrack
