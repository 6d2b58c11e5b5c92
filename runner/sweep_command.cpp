// `pdtrack sweep`: the paper's future work (sec. 7.1), the same measurements
// over a range of one configuration parameter: the scale factor, beta, or kp
// (with kv = 2 sqrt(kp)).
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "commands.hpp"
#include "evaluation.hpp"
#include "motion_inputs.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "report.hpp"

namespace pdtrack::cli {
namespace {

struct Options {
  std::vector<std::string> inputs;
  std::string param = "scale", values, methods = "local,world,lincomp", start, end;
  double scale = 1.0, beta = 1.0, kp = 200.0;
  std::string json_file, csv_file;
  bool force = false;
  int threads = 0;
};

// "a,b,c" or "from:to:step" (inclusive, to within half a step).
std::vector<double> parse_values(const std::string& s) {
  std::vector<double> v;
  const size_t c1 = s.find(':');
  if (c1 != std::string::npos) {
    const size_t c2 = s.find(':', c1 + 1);
    if (c2 == std::string::npos) throw std::invalid_argument("--values: expected from:to:step");
    const double a = std::stod(s.substr(0, c1)), b = std::stod(s.substr(c1 + 1, c2 - c1 - 1)),
                 step = std::stod(s.substr(c2 + 1));
    if (!(step > 0) || b < a || (b - a) / step > 1000) throw std::invalid_argument("--values: bad range " + s);
    for (int k = 0; a + k * step <= b + 0.5 * step; ++k) v.push_back(a + k * step);
    return v;
  }
  for (const auto& item : split_commas(s)) v.push_back(std::stod(item));
  if (v.empty()) throw std::invalid_argument("--values: empty");
  return v;
}

int run(const Options& o) {
  if (o.param != "scale" && o.param != "beta" && o.param != "kp")
    throw std::invalid_argument("--param: expected scale, beta or kp");
  const std::vector<double> values = parse_values(o.values);
  EvaluationConfig base;
  base.methods = parse_methods(o.methods);
  base.scales = {o.scale};
  base.settings.error.beta = o.beta;
  base.settings.gains = Gains::critically_damped(o.kp);
  base.threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  InputOptions in;
  in.start = parse_time_point(o.start);
  in.end = parse_time_point(o.end);
  if (!o.json_file.empty()) check_writable(o.json_file, o.force);
  if (!o.csv_file.empty()) check_writable(o.csv_file, o.force);
  const std::vector<Clip> clips = load_clips(expand_inputs(o.inputs), in);

  nlohmann::json points = nlohmann::json::array();
  std::string csv = "param,value,method,block,n,mean_angular_deg,mean_linear_cm,max_angular_deg,max_linear_cm\n";
  std::printf("# pdtrack sweep over %s: %zu clip(s)\n\n| %s | method | mean angular (all) | mean linear (all) | mean angular (leaf) | mean linear (leaf) |\n|---|---|---|---|---|---|\n",
              o.param.c_str(), clips.size(), o.param.c_str());
  Progress bar("pdtrack sweep");
  for (size_t k = 0; k < values.size(); ++k) {
    EvaluationConfig c = base;
    const double v = values[k];
    if (o.param == "scale") c.scales = {v};
    if (o.param == "beta") {
      if (!(v >= 0 && v <= 1)) throw std::invalid_argument("--values: beta must be in [0, 1]");
      c.settings.error.beta = v;
    }
    if (o.param == "kp") {
      if (!(v > 0)) throw std::invalid_argument("--values: kp must be positive");
      c.settings.gains = Gains::critically_damped(v);
    }
    const auto aggs = aggregate(evaluate(clips, c), c);
    bar.update(k + 1, values.size());
    nlohmann::json results = nlohmann::json::array();
    for (const Aggregate& a : aggs) {
      results.push_back({{"method", std::string(to_string(a.method))},
                         {"all", stats_json(a.stats.all)},
                         {"leaf", stats_json(a.stats.leaf)}});
      for (const auto& [name, s] : {std::pair{"all", &a.stats.all}, std::pair{"leaf", &a.stats.leaf}}) {
        char row[256];
        std::snprintf(row, sizeof row, "%s,%.9g,%s,%s,%lld,%.9g,%.9g,%.9g,%.9g\n", o.param.c_str(), v,
                      std::string(to_string(a.method)).c_str(), name, s->n, s->mean_angular_deg(), s->mean_linear_cm(),
                      s->max_angular_deg, s->max_linear_cm);
        csv += row;
      }
      std::printf("| %g | %s | %.3f° | %.3fcm | %.3f° | %.3fcm |\n", v, std::string(to_string(a.method)).c_str(),
                  a.stats.all.mean_angular_deg(), a.stats.all.mean_linear_cm(), a.stats.leaf.mean_angular_deg(),
                  a.stats.leaf.mean_linear_cm());
    }
    points.push_back({{"value", v}, {"results", results}});
  }
  if (!o.json_file.empty()) {
    nlohmann::json clips_json = nlohmann::json::array();
    for (const Clip& clip : clips) clips_json.push_back(clip.motion.info.source_file.string());
    write_text_file(o.json_file, nlohmann::json{{"param", o.param}, {"config", config_json(base)}, {"clips", clips_json},
                                                {"points", points}}
                                         .dump(2) +
                                     "\n");
  }
  if (!o.csv_file.empty()) write_text_file(o.csv_file, csv);
  return 0;
}

}  // namespace

Action add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("sweep", "Measure the methods over a range of scale, beta or kp");
  sub->add_option("motion", o->inputs, "Motion files or folders (default: the project's default motion)");
  sub->add_option("--param", o->param, "The swept parameter: scale, beta or kp")->capture_default_str();
  sub->add_option("--values", o->values, "Values: a,b,c or from:to:step")->required();
  sub->add_option("--methods", o->methods, "Comma-separated: local,world,lincomp")->capture_default_str();
  sub->add_option("--scale", o->scale, "Scale when not swept")->capture_default_str();
  sub->add_option("--beta", o->beta, "beta when not swept")->capture_default_str();
  sub->add_option("--kp", o->kp, "kp when not swept")->capture_default_str();
  sub->add_option("--start", o->start, "Trim: start (seconds, or frames with an f suffix)");
  sub->add_option("--end", o->end, "Trim: end (seconds, or frames with an f suffix)");
  sub->add_option("--json", o->json_file, "Write the sweep as JSON");
  sub->add_option("--csv", o->csv_file, "Write the sweep as CSV");
  sub->add_flag("--force", o->force, "Overwrite existing output files");
  sub->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 256));
  return [o] { return run(*o); };
}

}  // namespace pdtrack::cli
