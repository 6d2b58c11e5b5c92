#pragma once
// Which source joints drive each of the 18 bodies (docs/motion.md, the map
// format). Maps for the CMU MotionBuilder, CMU Daz and DeepMimic skeletons
// and for the rigs' Mixamo and BCN (3ds Max Biped-style "B_") bone names
// are built in (the same text as data/maps/*.json); a user map file has the
// same format.
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "pdtrack/human.hpp"
#include "motion/source_clip.hpp"

namespace pdtrack {

// Where a leaf body's segment ends (its d_i).
struct MapTip {
  // mesh_toward, mesh_up: rigs only (docs/rigs.md): the tip lies on a ray
  // from the rotation joint's rest origin, where the body's skinned vertices
  // end along it; the rig importer resolves them to offsets before
  // retargeting. The ray points at `joint` (mesh_toward) or along the
  // thorax-to-head direction (mesh_up).
  enum class Kind { none, joint, end_site, offset, mesh_toward, mesh_up };
  Kind kind = Kind::none;   // none: the rotation joint's only End Site
  std::string joint;        // joint: that joint's rest origin; end_site: that joint's only End Site; mesh_toward: the ray's aim
  Vec3 offset = Vec3(0.0);  // offset: from the rotation joint's rest origin, source units and axes
};

struct BodySource {
  // Synthesised (abdomen, clavicles only): placed by rule, rigid to the parent.
  bool synthesize = false;
  std::vector<std::string> origin;  // the body's origin: one joint, or the mean of several
  std::string rotation;             // the joint whose world rotation the body follows
  std::vector<std::string> merged;  // other source joints folded into this body (checked, informative)
  MapTip tip;                       // leaves only
};

struct SkeletonMap {
  std::string name;
  std::string description;
  double unit_m = 0.0;                       // metres per source unit; 0: detect from the rest stature
  std::vector<std::string> skeleton_joints;  // the skeleton's joint names, for picking a map automatically
  std::array<BodySource, human_body_count> bodies;
};

// Errors name the source, the field and what was expected (std::runtime_error).
SkeletonMap parse_skeleton_map(std::string_view json_text, std::string_view source_name);
SkeletonMap load_skeleton_map(const std::filesystem::path& path);

// The built-in maps, each with the file name it ships as in data/maps/.
struct BuiltinMap {
  std::string_view file_name;  // e.g. "cmu_motionbuilder.json"
  std::string_view json_text;
};
std::vector<BuiltinMap> builtin_skeleton_map_texts();
std::vector<SkeletonMap> builtin_skeleton_maps();

// The built-in map whose joints the clip has: every joint the map names must
// exist; among those, the one sharing most joint names. Throws
// std::runtime_error naming the clip when none fits.
SkeletonMap select_skeleton_map(const SourceClip& clip);

// Whether any body's tip needs a rig's mesh (MapTip::Kind::mesh_toward, mesh_up).
bool map_needs_mesh(const SkeletonMap& map);

// What drives a body, for MotionInfo / RigInfo::body_source: "synthesised",
// or the rotation's joint, with its origin's joints when they differ and
// the joints merged into it ("Hips", "LeftUpLeg (origin A + B, mean), merges C").
std::string describe_body_source(const BodySource& source);

}  // namespace pdtrack
