// `pdtrack model`: print the 18-body model built from a subject.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "model/solid.hpp"
#include "pdtrack/human.hpp"

namespace pdtrack::cli {
namespace {

struct Options {
  std::string subject_file;
  double scale = 1.0;
  bool json = false;
};

nlohmann::json vec(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

int run(const Options& o) {
  const Subject subject = o.subject_file.empty() ? default_subject() : load_subject(o.subject_file);
  const Model model = build_human_model(subject, default_skeleton(subject), o.scale);
  if (o.json) {
    nlohmann::json bodies = nlohmann::json::array();
    for (int i = 0; i < model.body_count(); ++i) {
      const Body& b = model.body(i);
      bodies.push_back({{"index", i},
                        {"name", b.name},
                        {"parent", b.parent < 0 ? nlohmann::json(nullptr) : nlohmann::json(model.body(b.parent).name)},
                        {"mass_kg", b.mass_kg},
                        {"com_m", vec(b.com_m)},
                        {"principal_inertia_kgm2", vec(b.inertia_com_kgm2)},
                        {"origin_in_parent_m", vec(b.origin_in_parent_m)},
                        {"length_m", b.length_m},
                        {"leaf", model.is_leaf(i)},
                        {"solid", std::string(to_string(b.solid.kind))}});
    }
    const nlohmann::json out = {{"subject", subject.name},     {"scale", o.scale},
                                {"bodies", bodies},            {"total_mass_kg", model.total_mass_kg()},
                                {"dof", model.dof()},          {"leaves", model.leaves().size()}};
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("Model of '%s', scale %.3f: %d bodies, %d degrees of freedom, %.3f kg\n\n", subject.name.c_str(),
              o.scale, model.body_count(), model.dof(), model.total_mass_kg());
  std::printf("| # | body | parent | mass kg | COM (m, body frame) | principal inertia (kg m^2) | length m | leaf |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (int i = 0; i < model.body_count(); ++i) {
    const Body& b = model.body(i);
    std::printf("| %d | %s | %s | %.3f | (%.4f, %.4f, %.4f) | (%.5f, %.5f, %.5f) | %.4f | %s |\n", i, b.name.c_str(),
                b.parent < 0 ? "-" : model.body(b.parent).name.c_str(), b.mass_kg, b.com_m.x, b.com_m.y, b.com_m.z,
                b.inertia_com_kgm2.x, b.inertia_com_kgm2.y, b.inertia_com_kgm2.z, b.length_m,
                model.is_leaf(i) ? "yes" : "no");
  }
  return 0;
}

}  // namespace

Action add_model_command(CLI::App& app) {
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("model", "Print the 18-body model (masses, centres of mass, inertias, lengths)");
  sub->add_option("--subject", options->subject_file, "Subject file (JSON; default: the built-in default subject)");
  sub->add_option("--scale", options->scale, "Scale factor of the kinematic dimensions (the paper's 1.1)")
      ->check(CLI::Range(0.1, 10.0));
  sub->add_flag("--json", options->json, "Print one JSON object");
  return [options] { return run(*options); };
}

}  // namespace pdtrack::cli
