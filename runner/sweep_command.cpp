// `pdtrack sweep`: the paper's future work (sec. 7.1), the same measurements
// over a range of one configuration parameter: the scale factor, beta, or kp
// (with kv = 2 sqrt(kp)).
#include <cmath>
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "evaluation.hpp"
#include "motion_inputs.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "run_options.hpp"

namespace pdtrack::cli {
namespace {

struct Options {
  RunOptions run;  // eval's: the clips, the methods, the tracker's settings, one scale, the threads
  std::string param = "scale", values;
  std::string json_file, csv_file;
};

// "a,b,c" or "from:to:step" (inclusive, to within half a step).
std::vector<double> parse_values(const std::string& s) {
  std::vector<double> v;
  const size_t c1 = s.find(':');
  if (c1 != std::string::npos) {
    const size_t c2 = s.find(':', c1 + 1);
    if (c2 == std::string::npos) throw std::invalid_argument("--values: expected from:to:step");
    const double a = parse_number(s.substr(0, c1), "--values"), b = parse_number(s.substr(c1 + 1, c2 - c1 - 1), "--values"),
                 step = parse_number(s.substr(c2 + 1), "--values");
    if (!(step > 0) || b < a || (b - a) / step > 1000) throw std::invalid_argument("--values: bad range " + s);
    for (int k = 0; a + k * step <= b + 0.5 * step; ++k) v.push_back(a + k * step);
    return v;
  }
  for (const auto& item : split_commas(s)) v.push_back(parse_number(item, "--values"));
  if (v.empty()) throw std::invalid_argument("--values: empty");
  return v;
}

// Every value checked as the swept parameter's option would be.
void check_values(const std::string& param, const std::vector<double>& values) {
  for (double v : values) {
    if (param == "scale") check_scale(v, "--values");
    if (param == "beta" && !(v >= 0 && v <= 1)) throw std::invalid_argument("--values: beta must be in [0, 1]");
    if (param == "kp" && !(v > 0)) throw std::invalid_argument("--values: kp must be positive");
  }
}

// The configuration at one value of the swept parameter.
EvaluationConfig at_value(const EvaluationConfig& base, const std::string& param, double v) {
  EvaluationConfig c = base;
  if (param == "scale") c.scales = {v};
  if (param == "beta") c.settings.error.beta = v;
  if (param == "kp") c.settings.gains = Gains::critically_damped(v);
  return c;
}

int run(const Options& o, const CLI::App& sub) {
  if (o.param != "scale" && o.param != "beta" && o.param != "kp")
    throw std::invalid_argument("--param: expected scale, beta or kp");
  // The swept parameter's own option would be ignored: refuse it.
  const std::string swept = o.param == "scale" ? "--scales" : "--" + o.param;
  if (sub.count(swept) > 0)
    throw std::invalid_argument(swept + ": not with --param " + o.param + " (its values come from --values)");
  const std::vector<double> values = parse_values(o.values);
  check_values(o.param, values);
  const EvaluationConfig base = evaluation_config(o.run);
  if (base.scales.size() != 1)
    throw std::invalid_argument("--scales: sweep runs one scale (sweep the scale with --param scale)");
  if (!o.json_file.empty()) check_writable(o.json_file, o.run.force);
  if (!o.csv_file.empty()) check_writable(o.csv_file, o.run.force);
  const std::vector<Clip> clips = load_run_clips(o.run);

  nlohmann::json points = nlohmann::json::array();
  std::string csv = "param,value,method,block,n,mean_angular_deg,mean_linear_cm,max_angular_deg,max_linear_cm\n";
  std::printf("# pdtrack sweep over %s: %zu clip(s)\n\n| %s | method | mean angular (all) | mean linear (all) | mean angular (leaf) | mean linear (leaf) |\n|---|---|---|---|---|---|\n",
              o.param.c_str(), clips.size(), o.param.c_str());
  Progress bar("pdtrack sweep");
  for (size_t k = 0; k < values.size(); ++k) {
    const double v = values[k];
    const EvaluationConfig c = at_value(base, o.param, v);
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
  o->run.scales = "1.0";
  CLI::App* sub = app.add_subcommand("sweep", "Measure the methods over a range of scale, beta or kp");
  add_run_options(*sub, o->run);
  sub->add_option("--param", o->param, "The swept parameter: scale, beta or kp")->capture_default_str();
  sub->add_option("--values", o->values, "Values: a,b,c or from:to:step")->required();
  sub->add_option("--json", o->json_file, "Write the sweep as JSON");
  sub->add_option("--csv", o->csv_file, "Write the sweep as CSV");
  return [o, sub] { return run(*o, *sub); };
}

}  // namespace pdtrack::cli
