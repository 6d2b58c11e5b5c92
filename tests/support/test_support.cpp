#include "test_support.hpp"

#include <unistd.h>

#include <cstdio>

#include "pdtrack/human.hpp"
#include "math/rotation.hpp"

namespace pdtrack::test {

std::filesystem::path shared_dir() {
  const std::filesystem::path p(PDTRACK_SHARED_DIR);
  return std::filesystem::is_directory(p / "mocap") ? p : std::filesystem::path();
}

std::filesystem::path source_dir() { return std::filesystem::path(PDTRACK_SOURCE_DIR); }

std::filesystem::path scratch_dir(const std::string& name) {
  // The process's own folder, removed at exit (a static's destructor).
  struct ProcessFolder {
    std::filesystem::path path = std::filesystem::path(PDTRACK_BINARY_DIR) / "tests" / "scratch" /
                                 ("pid" + std::to_string(static_cast<long>(getpid())));
    ~ProcessFolder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const ProcessFolder process;
  const std::filesystem::path d = process.path / name;
  std::filesystem::create_directories(d);
  return d;
}

std::string run_command(const std::string& command_line, int& status) {
  FILE* p = popen((command_line + " 2>&1").c_str(), "r");
  std::string out;
  if (!p) {
    status = -1;
    return out;
  }
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  status = pclose(p);
  return out;
}

std::vector<double> random_vector(int n, std::mt19937_64& rng, double magnitude) {
  std::uniform_real_distribution<double> u(-magnitude, magnitude);
  std::vector<double> v(static_cast<size_t>(n));
  for (double& x : v) x = u(rng);
  return v;
}

State random_state(const Model& model, std::mt19937_64& rng, double max_angle, double max_rate) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s = State::zero(model);
  s.root_position_world_m = Vec3(u(rng), u(rng), 1.0 + u(rng));
  for (auto& q : s.rotation) {
    Vec3 axis(u(rng), u(rng), u(rng));
    if (glm::length(axis) < 1e-3) axis = Vec3(0, 0, 1);
    q = quat_from_rotation_vector(glm::normalize(axis) * (max_angle * std::abs(u(rng))));
  }
  s.rotation[0] = quat_from_rotation_vector(Vec3(u(rng), u(rng), u(rng)) * 3.0);
  s.velocity = random_vector(model.dof(), rng, max_rate);
  return s;
}

Model default_human(double scale) {
  const Subject s = default_subject();
  return build_human_model(s, default_skeleton(s), scale);
}

TrackedMotionOptions contact_options(double scale) {
  TrackedMotionOptions o;
  o.scale = scale;
  o.contact.enabled = true;
  return o;
}

}  // namespace pdtrack::test
