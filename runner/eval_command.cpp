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

int run(const Options& o) {
  EvaluationConfig c = evaluation_config(o.run);
  c.keep_errors = !o.csv_dir.empty() || !o.exr_dir.empty();
  if (!o.json_file.empty()) check_writable(o.json_file, o.run.force);

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Clip> clips = load_run_clips(o.run);
  std::vector<Run> runs;
  {
    Progress bar("pdtrack eval");
    runs = evaluate(clips, c, [&](size_t d, size_t n) { bar.update(d, n); });
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  long long steps = 0;
  for (const Run& r : runs) steps += r.steps;
  const auto aggs = aggregate(runs, c);

  std::printf("# pdtrack evaluation: %zu clip(s), kp = %g, kv = %.3f, beta = %g, %s differences\n\n", clips.size(),
              c.settings.gains.kp, c.settings.gains.kv, c.settings.error.beta, std::string(to_string(c.motion.differences)).c_str());
  std::printf("%s", markdown_tables(aggs, c, clips).c_str());
  int diverged = 0;
  for (const Run& r : runs) diverged += r.divergence_events;
  std::printf("Timing: %lld steps in %.2f s wall (%.0f steps/s, %d threads); divergence events: %d\n", steps, wall_s,
              steps / wall_s, c.threads, diverged);

  if (!o.json_file.empty()) {
    write_text_file(o.json_file, evaluation_json(clips, aggs, c, wall_s, steps).dump(2) + "\n");
  }
  for (const auto& [dir, exr] : {std::pair{o.csv_dir, false}, std::pair{o.exr_dir, true}}) {
    if (dir.empty()) continue;
    std::filesystem::create_directories(dir);
    for (const Run& r : runs) {
      const Clip& clip = clips[r.clip];
      const Model model = build_human_model(clip.motion.subject, clip.motion.skeleton, r.scale);
      const std::filesystem::path stem = std::filesystem::path(dir) / run_file_stem(clip, r);
      if (exr)
        write_error_exr(stem.string() + ".exr", model, r, o.run.force);
      else
        write_error_csv(stem.string() + ".csv", model, r, 1.0 / clip.motion.rate_hz, o.run.force);
    }
  }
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
