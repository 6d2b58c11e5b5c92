#include "bench_support.hpp"

#include <algorithm>
#include <cstdlib>
#include <random>

#include "pdtrack/human.hpp"
#include "math/rotation.hpp"

namespace pdtrack::bench {

Model default_human() {
  const Subject subject = default_subject();
  return build_human_model(subject, default_skeleton(subject), 1.0);
}

std::vector<DynamicsInput> realistic_inputs(const Model& model, int count, std::uint64_t seed) {
  const Subject subject = default_subject();
  const State rest = rest_state(model, default_skeleton(subject), 1.0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto random_vec = [&](double magnitude) { return magnitude * Vec3(u(rng), u(rng), u(rng)); };
  // A rotation of up to max_angle about a uniformly random axis.
  auto random_rotation = [&](double max_angle_rad) {
    Vec3 axis = random_vec(1.0);
    if (glm::length(axis) < 1e-3) axis = Vec3(0, 0, 1);
    return quat_from_rotation_vector(glm::normalize(axis) * (max_angle_rad * std::abs(u(rng))));
  };

  const auto dof = static_cast<size_t>(model.dof());
  std::vector<DynamicsInput> inputs(static_cast<size_t>(count));
  for (DynamicsInput& in : inputs) {
    in.state = rest;
    in.state.root_position_world_m += random_vec(0.5);
    in.state.rotation[0] = glm::normalize(random_rotation(3.14) * rest.rotation[0]);
    for (size_t i = 1; i < in.state.rotation.size(); ++i)
      in.state.rotation[i] = glm::normalize(rest.rotation[i] * random_rotation(0.8));
    in.state.velocity.assign(dof, 0.0);
    for (size_t k = 0; k < dof; ++k) in.state.velocity[k] = (k < 6 ? 2.0 : 4.0) * u(rng);
    in.qddot.assign(dof, 0.0);
    for (double& a : in.qddot) a = 20.0 * u(rng);
  }
  return inputs;
}

std::vector<std::filesystem::path> cmu_clips() {
  std::vector<std::filesystem::path> clips;
  // $PDTRACK_SHARED_DIR overrides the ../shared beside the source tree.
  const char* env = std::getenv("PDTRACK_SHARED_DIR");
  const std::filesystem::path dir = std::filesystem::path(env ? env : PDTRACK_SHARED_DIR) / "mocap" / "cmu";
  if (!std::filesystem::is_directory(dir)) return clips;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".bvh") clips.push_back(entry.path());
  std::sort(clips.begin(), clips.end());
  return clips;
}

RetargetedMotion load_clip(const std::filesystem::path& file, double max_seconds) {
  MotionOptions options;
  options.rate_hz = 100.0;
  options.end_s = max_seconds;
  return load_motion(file, options);
}

}  // namespace pdtrack::bench
