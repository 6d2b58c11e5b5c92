// `pdtrack eval`: the paper's evaluation, Tables 1-4 (docs/runner.md).
#include <chrono>
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "error_maps.hpp"
#include "evaluation.hpp"
#include "motion_inputs.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "run_options.hpp"

namespace pdtrack::cli {
namespace {

struct Options {
  RunOptions run;  // the clips, the methods and scales, the tracker's settings, the threads
  std::string json_file, csv_dir, exr_dir;
};

// One evaluation (isolated or in contact mode): its runs, aggregates and timing.
struct Evaluated {
  std::vector<Run> runs;
  std::vector<Aggregate> aggregates;
  std::vector<std::shared_ptr<const TrackedMotion>> prepared;
  double wall_s = 0;
  long long steps = 0;
  int divergence_events = 0;
  long long angular_speed_clamped_ticks = 0;
};

Evaluated evaluate_timed(const std::vector<Clip>& clips, const EvaluationConfig& c, const char* label) {
  Evaluated e;
  const auto t0 = std::chrono::steady_clock::now();
  {
    Progress bar(label);
    e.runs = evaluate(clips, c, [&](size_t d, size_t n) { bar.update(d, n); }, &e.prepared);
  }
  e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const Run& r : e.runs) {
    e.steps += r.steps;
    e.divergence_events += r.divergence_events;
    e.angular_speed_clamped_ticks += r.angular_speed_clamped_ticks;
  }
  e.aggregates = aggregate(e.runs, c);
  return e;
}

void print_timing(const Evaluated& e, int threads) {
  std::printf(
      "Timing: %lld steps in %.2f s wall (%.0f steps/s, %d threads); divergence events: %d; ticks at the angular "
      "speed limit: %lld\n",
      e.steps, e.wall_s, e.steps / e.wall_s, threads, e.divergence_events, e.angular_speed_clamped_ticks);
}

void write_error_files(const Options& o, const std::vector<Clip>& clips, const Evaluated& e, const char* suffix) {
  for (const auto& [dir, exr] : {std::pair{o.csv_dir, false}, std::pair{o.exr_dir, true}}) {
    if (dir.empty()) continue;
    std::filesystem::create_directories(dir);
    for (const Run& r : e.runs) {
      const Clip& clip = clips[r.clip];
      const Model model = build_human_model(clip.motion.subject, clip.motion.skeleton, r.scale);
      const std::filesystem::path stem = std::filesystem::path(dir) / (run_file_stem(clip, r) + suffix);
      if (exr)
        write_error_exr(stem.string() + ".exr", model, r, o.run.force);
      else
        write_error_csv(stem.string() + ".csv", model, r, 1.0 / clip.motion.rate_hz, o.run.force);
    }
  }
}

int run(const Options& o) {
  EvaluationConfig contact = evaluation_config(o.run);
  contact.keep_errors = !o.csv_dir.empty() || !o.exr_dir.empty();
  // The paper's isolated character always; contact mode beside it when asked.
  EvaluationConfig c = contact;
  c.motion.contact.enabled = false;
  if (!o.json_file.empty()) check_writable(o.json_file, o.run.force);

  const std::vector<Clip> clips = load_run_clips(o.run);
  const Evaluated isolated = evaluate_timed(clips, c, "pdtrack eval");
  std::printf("# pdtrack evaluation: %zu clip(s), kp = %g, kv = %.3f, beta = %g, %s differences\n\n", clips.size(),
              c.settings.gains.kp, c.settings.gains.kv, c.settings.error.beta, std::string(to_string(c.motion.differences)).c_str());
  std::printf("%s", markdown_tables(isolated.aggregates, c, clips).c_str());
  print_timing(isolated, c.threads);
  nlohmann::json json = evaluation_json(clips, isolated.aggregates, c, isolated.wall_s, isolated.steps);
  write_error_files(o, clips, isolated, "");

  if (contact.motion.contact.enabled) {
    const Evaluated touching = evaluate_timed(clips, contact, "pdtrack eval --contact");
    std::printf("\n## Contact mode: the same clips on the ground, with self-collision\n\n");
    std::printf("%s", contact_models_text(clips, touching.prepared, contact.scales).c_str());
    std::printf("%s", markdown_tables(touching.aggregates, contact, clips).c_str());
    std::printf("%s", markdown_contact_table(touching.aggregates, contact).c_str());
    print_timing(touching, contact.threads);
    json["contact_mode"] = evaluation_json(clips, touching.aggregates, contact, touching.wall_s, touching.steps);
    json["contact_mode"]["contact_models"] = contact_models_json(clips, touching.prepared, contact.scales);
    write_error_files(o, clips, touching, "_contact");
  }
  if (o.run.contact_aware) {
    EvaluationConfig aware = contact;
    aware.settings.contact.aware = true;
    const Evaluated carried = evaluate_timed(clips, aware, "pdtrack eval --contact-aware");
    std::printf("\n## Contact mode, the contact-aware controller: the ground carries the body, the root the residual\n\n");
    std::printf("%s", markdown_tables(carried.aggregates, aware, clips).c_str());
    std::printf("%s", markdown_contact_table(carried.aggregates, aware).c_str());
    print_timing(carried, aware.threads);
    // The capture's own residual, at the plan's rule for a planted desired sole.
    const double within_m = aware.settings.contact.desired_contact_m;
    const std::vector<CaptureResidual> capture = capture_residuals(clips, carried.prepared, within_m);
    std::printf("\n%s", capture_residual_text(clips, capture, within_m).c_str());
    json["contact_aware"] = evaluation_json(clips, carried.aggregates, aware, carried.wall_s, carried.steps);
    json["contact_aware"]["capture_residual"] = capture_residual_json(clips, capture, within_m);
    write_error_files(o, clips, carried, "_contact_aware");
  }
  if (!o.json_file.empty()) write_text_file(o.json_file, json.dump(2) + "\n");
  return 0;
}

}  // namespace

Action add_eval_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("eval", "Reproduce the paper's evaluation (Tables 1-4) on motion files");
  add_run_options(*sub, o->run);
  sub->add_option("--json", o->json_file, "Write the results as JSON");
  sub->add_option("--csv", o->csv_dir, "Write per-step, per-body errors as CSV files into this folder");
  sub->add_option("--exr", o->exr_dir, "Write per-run error maps as OpenEXR images into this folder");
  return [o] { return run(*o); };
}

}  // namespace pdtrack::cli
