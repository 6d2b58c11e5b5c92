// `pdtrack eval`: the paper's evaluation, Tables 1-4 (docs/runner.md).
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "commands.hpp"
#include "error_maps.hpp"
#include "evaluation.hpp"
#include "motion_inputs.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "report.hpp"

namespace pdtrack::cli {
namespace {

struct Options {
  std::vector<std::string> inputs;
  std::string methods = "local,world,lincomp";
  std::string scales = "1.0,1.1";
  double beta = 1.0, kp = 200.0, rate_hz = 100.0, model_error_pct = 0.0;
  std::string reference = "world", differences = "paper", velocity = "backward_difference", start, end;
  bool lowpass = false, force = false;
  std::string json_file, csv_dir, exr_dir, map_file, subject_file;
  int threads = 0;
};

int run(const Options& o) {
  EvaluationConfig c;
  c.methods = parse_methods(o.methods);
  c.scales.clear();
  for (const auto& s : split_commas(o.scales)) {
    const double v = std::stod(s);
    if (!(v > 0.1 && v < 10)) throw std::invalid_argument("--scales: '" + s + "' is not a scale in (0.1, 10)");
    c.scales.push_back(v);
  }
  if (c.methods.empty() || c.scales.empty()) throw std::invalid_argument("--methods and --scales must not be empty");
  c.settings.error.beta = o.beta;
  c.settings.gains = Gains::critically_damped(o.kp);
  c.settings.error.reference = parse_reference_frame(o.reference);
  c.settings.velocity = parse_velocity_source(o.velocity);
  c.motion.differences = parse_differences(o.differences);
  c.motion.model_error_fraction = o.model_error_pct / 100.0;
  c.threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  c.keep_errors = !o.csv_dir.empty() || !o.exr_dir.empty();

  InputOptions in;
  in.motion.rate_hz = o.rate_hz;
  in.motion.lowpass = o.lowpass;
  in.motion.map_file = o.map_file;
  in.motion.subject_file = o.subject_file;
  in.start = parse_time_point(o.start);
  in.end = parse_time_point(o.end);
  if (!o.json_file.empty()) check_writable(o.json_file, o.force);

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Clip> clips = load_clips(expand_inputs(o.inputs), in);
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
              c.settings.gains.kp, c.settings.gains.kv, c.settings.error.beta, o.differences.c_str());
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
        write_error_exr(stem.string() + ".exr", model, r, o.force);
      else
        write_error_csv(stem.string() + ".csv", model, r, 1.0 / clip.motion.rate_hz, o.force);
    }
  }
  return 0;
}

}  // namespace

Action add_eval_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("eval", "Reproduce the paper's evaluation (Tables 1-4) on motion files");
  sub->add_option("motion", o->inputs, "Motion files or folders (default: the project's default motion)");
  sub->add_option("--methods", o->methods, "Comma-separated: local,world,lincomp")->capture_default_str();
  sub->add_option("--scales", o->scales, "Comma-separated scale factors of the simulated model")->capture_default_str();
  sub->add_option("--beta", o->beta, "Linear Compensation weight")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  sub->add_option("--kp", o->kp, "Proportional gain (kv = 2 sqrt(kp))")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--reference", o->reference, "World method's reference frame: world or root")->capture_default_str();
  sub->add_option("--rate", o->rate_hz, "Simulation and resampling rate (Hz)")->check(CLI::Range(10.0, 10000.0))->capture_default_str();
  sub->add_option("--differences", o->differences, "Desired-motion differences: paper (forward) or aligned")->capture_default_str();
  sub->add_option("--velocity", o->velocity, "Measured velocities: backward_difference (the paper's) or simulator")->capture_default_str();
  sub->add_option("--model-error", o->model_error_pct, "Controller's masses/inertias off by +-PCT per body (seeded)")
      ->check(CLI::Range(0.0, 90.0));
  sub->add_flag("--lowpass", o->lowpass, "Low-pass the capture at 6 Hz before resampling (the paper's processing)");
  sub->add_option("--start", o->start, "Trim: start (seconds, or frames with an f suffix; BVH default 0.1 s)");
  sub->add_option("--end", o->end, "Trim: end (seconds, or frames with an f suffix)");
  sub->add_option("--map", o->map_file, "Skeleton map file (default: chosen by joint names)");
  sub->add_option("--subject", o->subject_file, "Subject file for girths and widths (default: the built-in subject)");
  sub->add_option("--json", o->json_file, "Write the results as JSON");
  sub->add_option("--csv", o->csv_dir, "Write per-step, per-body errors as CSV files into this folder");
  sub->add_option("--exr", o->exr_dir, "Write per-run error maps as OpenEXR images into this folder");
  sub->add_flag("--force", o->force, "Overwrite existing output files");
  sub->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 256));
  return [o] { return run(*o); };
}

}  // namespace pdtrack::cli
