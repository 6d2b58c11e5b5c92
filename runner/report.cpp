#include "report.hpp"

#include <cstdio>
#include <span>

#include "tracker/contact_model.hpp"

namespace pdtrack::cli {
namespace {

std::string method_row_name(ErrorMethod m, bool numeric) {
  switch (m) {
    case ErrorMethod::local: return numeric ? "Local Error" : "Local Space";
    case ErrorMethod::world: return numeric ? "World Error" : "World Space";
    case ErrorMethod::linear_compensation: return "Linear Comp";
    case ErrorMethod::feedforward_compensation: return "Feed-fwd Comp";
  }
  return "?";
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// A ratio to the Local baseline; where Local tracks exactly (aligned
// differences, exact model) there is nothing to normalise by.
std::string ratio(double value, double local) {
  return local > 1e-6 ? fmt("%.3f", value / local) : std::string("n/a (Local ~ 0)");
}

const Aggregate* find(const std::vector<Aggregate>& a, ErrorMethod m, double scale) {
  for (const auto& x : a)
    if (x.method == m && x.scale == scale) return &x;
  return nullptr;
}

}  // namespace

std::string markdown_tables(const std::vector<Aggregate>& aggs, const EvaluationConfig& c,
                            const std::vector<Clip>& clips) {
  std::string out;
  for (double scale : c.scales) {
    const std::string dims = scale == 1.0 ? "Original Dimensions" : "Scaled Dimensions (x" + fmt("%.3g", scale) + ")";
    const Aggregate* local = find(aggs, ErrorMethod::local, scale);
    const Aggregate* any = find(aggs, c.methods.front(), scale);
    const std::string n_line = "n_all = " + std::to_string(any->stats.all.n) +
                               ", n_leaf = " + std::to_string(any->stats.leaf.n) + "\n\n";
    const std::string header =
        "| | mean Angular | mean Linear | max Angular | max Linear |\n|---|---|---|---|---|\n";
    if (local) {
      out += "### Normalised Results: " + dims + " (Local Space = 1)\n\n" + n_line + header;
      for (int block = 0; block < 2; ++block) {
        out += block == 0 ? "| **All** | | | | |\n" : "| **Leaf** | | | | |\n";
        const ErrorStats& base = block == 0 ? local->stats.all : local->stats.leaf;
        for (ErrorMethod m : c.methods) {
          if (m == ErrorMethod::local) continue;
          const ErrorStats& s = block == 0 ? find(aggs, m, scale)->stats.all : find(aggs, m, scale)->stats.leaf;
          out += "| " + method_row_name(m, false) + " | " + ratio(s.mean_angular_deg(), base.mean_angular_deg()) +
                 " | " + ratio(s.mean_linear_cm(), base.mean_linear_cm()) + " | " +
                 ratio(s.max_angular_deg, base.max_angular_deg) + " | " + ratio(s.max_linear_cm, base.max_linear_cm) +
                 " |\n";
        }
      }
      out += "\n";
    }
    out += "### Tracking Results: " + dims + " Numerical\n\n" + n_line + header;
    for (int block = 0; block < 2; ++block) {
      out += block == 0 ? "| **All** | | | | |\n" : "| **Leaf** | | | | |\n";
      for (ErrorMethod m : c.methods) {
        const ErrorStats& s = block == 0 ? find(aggs, m, scale)->stats.all : find(aggs, m, scale)->stats.leaf;
        out += "| " + method_row_name(m, true) + " | " + fmt("%.2f°", s.mean_angular_deg()) + " | " +
               fmt("%.2fcm", s.mean_linear_cm()) + " | " + fmt("%.2f°", s.max_angular_deg) + " | " +
               fmt("%.2fcm", s.max_linear_cm) + " |\n";
      }
    }
    out += "\nWhere the maxima (all bodies) were seen:\n\n";
    for (ErrorMethod m : c.methods) {
      const Aggregate* a = find(aggs, m, scale);
      auto where = [&](const MaxLocation& w) {
        const Clip& clip = clips[w.clip];
        return clip.name + ", " + std::string(human_body_name(w.body)) + ", t = " +
               fmt("%.2f s", w.step / clip.motion.rate_hz) + " of the trimmed clip";
      };
      out += "- " + method_row_name(m, true) + ": angular " + fmt("%.2f°", a->stats.all.max_angular_deg) + " at " +
             where(a->max_angular_at) + "; linear " + fmt("%.2fcm", a->stats.all.max_linear_cm) + " at " +
             where(a->max_linear_at) + "\n";
    }
    out += "\n";
  }
  return out;
}

std::string markdown_contact_table(const std::vector<Aggregate>& aggs, const EvaluationConfig& c) {
  std::string out;
  for (double scale : c.scales) {
    out += "#### Contact mode, scale " + fmt("%.1f", scale) + "\n\n";
    out += "| method | foot penetration mean / max | foot skating (clip's own) | self contacts | "
           "residual root force mean / p95 / max | residual root moment mean / max | ground force planned / "
           "produced |\n";
    out += "|---|---|---|---|---|---|---|\n";
    for (ErrorMethod m : c.methods) {
      const Aggregate* a = find(aggs, m, scale);
      if (!a) continue;
      const ContactTotals& t = a->contact;
      out += "| " + method_row_name(m, false) + " | " + fmt("%.2f", 100 * t.mean_penetration_m()) + " / " +
             fmt("%.2f cm", 100 * t.penetration_max_m) + " | " + fmt("%.1f", 100 * t.mean_skating_m_s()) + " (" +
             fmt("%.1f) cm/s", 100 * t.mean_desired_skating_m_s()) + " | " + fmt("%.1f /s", t.self_points_per_s()) +
             " | " + fmt("%.1f", 100 * t.mean_root_force()) + " / " + fmt("%.0f", 100 * t.root_force_percentile(0.95)) +
             " / " + fmt("%.0f%% BW", 100 * t.root_force_max) + " | " + fmt("%.0f", t.mean_root_moment_nm()) + " / " +
             fmt("%.0f N m", t.root_moment_max_nm) + " | " + fmt("%.0f", t.mean_planned_force_n()) + " / " +
             fmt("%.0f N", t.mean_produced_force_n()) + " |\n";
    }
    out += "\n";
  }
  return out;
}

nlohmann::json contact_json(const ContactTotals& t) {
  return {{"ticks", t.ticks},
          {"foot_contact_ticks", t.foot_contact_ticks},
          {"foot_penetration_mean_cm", 100 * t.mean_penetration_m()},
          {"foot_penetration_max_cm", 100 * t.penetration_max_m},
          {"foot_skating_mean_cm_s", 100 * t.mean_skating_m_s()},
          {"clip_foot_skating_mean_cm_s", 100 * t.mean_desired_skating_m_s()},
          {"self_contact_points_per_s", t.self_points_per_s()},
          {"residual_root_force_mean_pct_bw", 100 * t.mean_root_force()},
          {"residual_root_force_p95_pct_bw", 100 * t.root_force_percentile(0.95)},
          {"residual_root_force_max_pct_bw", 100 * t.root_force_max},
          {"ground_force_planned_mean_n", t.mean_planned_force_n()},
          {"ground_force_produced_mean_n", t.mean_produced_force_n()},
          {"planned_ticks", t.planned_ticks},
          {"residual_root_moment_mean_nm", t.mean_root_moment_nm()},
          {"residual_root_moment_max_nm", t.root_moment_max_nm}};
}

namespace {

std::string pair_name(const PairVerdict& v) {
  return std::string(human_body_name(v.body_a)) + "-" + std::string(human_body_name(v.body_b));
}

// The pairs of one rule, "a-b, c-d" (with the scan's frames and depth for
// the desired motion's), or "none".
std::string pairs_of_rule(std::span<const PairVerdict> verdicts, PairRule rule) {
  std::string out;
  for (const PairVerdict& v : verdicts) {
    if (v.rule != rule) continue;
    out += (out.empty() ? "" : ", ") + pair_name(v);
    if (rule == PairRule::desired_motion)
      out += " (" + std::to_string(v.frames_penetrating) + " frames, " + fmt("%.1f cm)", 100 * v.max_depth_m);
  }
  return out.empty() ? "none" : out;
}

const char* rule_key(PairRule rule) {
  switch (rule) {
    case PairRule::enabled: return "enabled";
    case PairRule::parent_child: return "parent_child";
    case PairRule::rest_overlap: return "rest_overlap";
    case PairRule::desired_motion: return "desired_motion";
    case PairRule::disabled_by_user: return "disabled_by_user";
    case PairRule::enabled_by_user: return "enabled_by_user";
    case PairRule::off: return "off";
  }
  return "?";
}

nlohmann::json floor_json(const FloorFit& f) {
  return {{"fitted", f.fitted},
          {"normal_world", {f.normal_world.x, f.normal_world.y, f.normal_world.z}},
          {"offset_m", f.offset_m},
          {"height_at_origin_m", f.height_at_origin_m},
          {"tilt_deg", f.tilt_deg},
          {"rms_cm", 100 * f.rms_m},
          {"samples", f.samples},
          {"planted_frames", {f.planted_frames[0], f.planted_frames[1]}},
          {"sole_extension_cm", {100 * f.sole_extension_m[0], 100 * f.sole_extension_m[1]}},
          {"lowest_sole_cm", 100 * f.lowest_sole_m}};
}

}  // namespace

std::string contact_models_text(const std::vector<Clip>& clips,
                                const std::vector<std::shared_ptr<const TrackedMotion>>& prepared,
                                const std::vector<double>& scales) {
  std::string out;
  for (size_t s = 0; s < scales.size(); ++s) {
    out += "Floors and self-collision (contact mode, scale " + fmt("%.1f", scales[s]) + "):\n";
    for (size_t k = 0; k < clips.size(); ++k) {
      const TrackedMotion& m = *prepared[s * clips.size() + k];
      const std::span<const PairVerdict> verdicts = m.self_collision_pairs();
      int enabled = 0;
      for (const PairVerdict& v : verdicts) enabled += v.collides() ? 1 : 0;
      out += "- " + clips[k].name + ": " + m.floor().describe() + "; " + std::to_string(enabled) +
             " pairs collide; off in the rest pose: " + pairs_of_rule(verdicts, PairRule::rest_overlap) +
             "; off for its own motion: " + pairs_of_rule(verdicts, PairRule::desired_motion) + "\n";
      if (m.options().contact.plant_feet) out += "  feet planted: " + m.contact_model()->plants.describe() + "\n";
    }
    out += "\n";
  }
  return out;
}

namespace {

std::string capture_row(const std::string& name, const CaptureResidual& r) {
  return "| " + name + " | " + std::to_string(r.frames()) + " | " +
         fmt("%.1f", 100 * r.force_mean()) + " / " + fmt("%.0f", 100 * r.force_percentile(0.95)) + " / " +
         fmt("%.0f", 100 * r.force_max()) + " | " +
         fmt("%.1f", r.moment_mean_nm()) + " | " + fmt("%.1f", 100.0 * r.frames_without_contact / std::max(1, r.frames())) +
         " |\n";
}

nlohmann::json capture_json(const CaptureResidual& r) {
  return {{"frames", r.frames()},
          {"residual_root_force_mean_pct_bw", 100 * r.force_mean()},
          {"residual_root_force_p95_pct_bw", 100 * r.force_percentile(0.95)},
          {"residual_root_force_max_pct_bw", 100 * r.force_max()},
          {"residual_root_moment_mean_nm", r.moment_mean_nm()},
          {"frames_without_contact", r.frames_without_contact}};
}

CaptureResidual all_of(const std::vector<CaptureResidual>& each) {
  CaptureResidual all;
  for (const CaptureResidual& r : each) all.add(r);
  return all;
}

}  // namespace

std::vector<CaptureResidual> capture_residuals(const std::vector<Clip>& clips,
                                               const std::vector<std::shared_ptr<const TrackedMotion>>& prepared,
                                               double within_m) {
  std::vector<CaptureResidual> out;
  for (size_t k = 0; k < clips.size(); ++k) out.push_back(capture_residual(*prepared[k], within_m));
  return out;
}

std::string capture_residual_text(const std::vector<Clip>& clips, const std::vector<CaptureResidual>& each,
                                  double within_m) {
  std::string out = "The capture's own residual: what its desired motion asks of the root with forces at its own soles' "
                    "corners within " + fmt("%g", 100 * within_m) +
                    " cm of the floor (no controller: what one that tracked it exactly, the ground pushing at those corners only, would "
                    "still leave to the root):\n\n"
                    "| clip | frames | residual force mean / p95 / max, % BW | residual moment mean, N m | frames without a "
                    "corner that near, % |\n|---|---|---|---|---|\n";
  for (size_t k = 0; k < clips.size(); ++k) out += capture_row(clips[k].name, each[k]);
  if (clips.size() > 1) out += capture_row("all", all_of(each));
  return out + "\n";
}

nlohmann::json capture_residual_json(const std::vector<Clip>& clips, const std::vector<CaptureResidual>& each,
                                     double within_m) {
  nlohmann::json per_clip = nlohmann::json::array();
  for (size_t k = 0; k < clips.size(); ++k) {
    nlohmann::json j = capture_json(each[k]);
    j["file"] = clips[k].motion.info.source_file.string();
    per_clip.push_back(j);
  }
  nlohmann::json out = capture_json(all_of(each));
  out["within_m"] = within_m;
  out["clips"] = per_clip;
  return out;
}

namespace {

nlohmann::json plants_json(const FootPlantReport& r) {
  return {{"stances", {r.stances[0], r.stances[1]}},
          {"frames_changed", r.frames_changed},
          {"max_ankle_shift_cm", 100 * r.max_ankle_shift_m},
          {"max_miss_cm", 100 * r.max_miss_m},
          {"mean_leg_change_deg", r.mean_leg_change_deg},
          {"max_leg_change_deg", r.max_leg_change_deg},
          {"mean_change_deg", r.mean_change_deg},
          {"mean_change_cm", r.mean_change_cm}};
}

}  // namespace

nlohmann::json contact_models_json(const std::vector<Clip>& clips,
                                   const std::vector<std::shared_ptr<const TrackedMotion>>& prepared,
                                   const std::vector<double>& scales) {
  nlohmann::json out = nlohmann::json::array();
  for (size_t s = 0; s < scales.size(); ++s)
    for (size_t k = 0; k < clips.size(); ++k) {
      const TrackedMotion& m = *prepared[s * clips.size() + k];
      nlohmann::json off = nlohmann::json::array();
      int enabled = 0;
      for (const PairVerdict& v : m.self_collision_pairs()) {
        if (v.collides()) {
          ++enabled;
          continue;
        }
        off.push_back({{"body_a", std::string(human_body_name(v.body_a))},
                       {"body_b", std::string(human_body_name(v.body_b))},
                       {"rule", rule_key(v.rule)},
                       {"frames_penetrating", v.frames_penetrating},
                       {"first_frame", v.first_frame},
                       {"max_depth_cm", 100 * v.max_depth_m}});
      }
      out.push_back({{"file", clips[k].motion.info.source_file.string()},
                     {"scale", scales[s]},
                     {"floor", floor_json(m.floor())},
                     {"colliding_pairs", enabled},
                     {"pairs_not_colliding", off}});
      if (m.options().contact.plant_feet) out.back()["feet_planted"] = plants_json(m.contact_model()->plants);
    }
  return out;
}

nlohmann::json config_json(const EvaluationConfig& c) {
  nlohmann::json methods = nlohmann::json::array();
  for (auto m : c.methods) methods.push_back(std::string(to_string(m)));
  return {{"methods", methods},
          {"scales", c.scales},
          {"beta", c.settings.error.beta},
          {"kp", c.settings.gains.kp},
          {"kv", c.settings.gains.kv},
          {"reference", std::string(to_string(c.settings.error.reference))},
          {"differences", std::string(to_string(c.motion.differences))},
          {"velocity", std::string(to_string(c.settings.velocity))},
          {"model_error_fraction", c.motion.model_error_fraction},
          {"contact", c.motion.contact.enabled},
          {"contact_aware", c.settings.contact.aware},
          {"plant_feet", c.motion.contact.plant_feet},
          {"solver_iterations", c.solver.iterations},
          {"solver_warm_start", c.solver.warm_start},
          {"max_angular_speed_rad_s", c.settings.max_angular_speed_rad_s},
          {"max_sole_tilt_deg", c.settings.contact.max_sole_tilt_deg},
          {"still_m_s", c.settings.contact.still_m_s},
          {"min_sink_fraction", c.settings.contact.min_sink_fraction}};
}

nlohmann::json stats_json(const ErrorStats& s) {
  return {{"n", s.n},
          {"mean_angular_deg", s.mean_angular_deg()},
          {"mean_linear_cm", s.mean_linear_cm()},
          {"max_angular_deg", s.max_angular_deg},
          {"max_linear_cm", s.max_linear_cm}};
}

nlohmann::json evaluation_json(const std::vector<Clip>& clips, const std::vector<Aggregate>& aggs,
                               const EvaluationConfig& c, double wall_s, long long steps) {
  nlohmann::json jc = nlohmann::json::array();
  for (const Clip& clip : clips)
    jc.push_back({{"file", clip.motion.info.source_file.string()},
                  {"frames", clip.motion.frames.size()},
                  {"steps", clip.motion.frames.size() - 1},
                  {"rate_hz", clip.motion.rate_hz},
                  {"source_frames", clip.motion.info.source_frames},
                  {"source_rate_hz", clip.motion.info.source_rate_hz},
                  {"warnings", clip.motion.info.warnings}});
  auto where = [&](const MaxLocation& w) {
    return nlohmann::json{{"file", clips[w.clip].motion.info.source_file.string()},
                          {"body", std::string(human_body_name(w.body))},
                          {"time_s", w.step / clips[w.clip].motion.rate_hz}};
  };
  nlohmann::json results = nlohmann::json::array();
  for (const Aggregate& a : aggs) {
    results.push_back({{"method", std::string(to_string(a.method))},
                       {"scale", a.scale},
                       {"beta", c.settings.error.beta},
                       {"steps", a.steps},
                       {"all", stats_json(a.stats.all)},
                       {"leaf", stats_json(a.stats.leaf)},
                       {"max_angular_at", where(a.max_angular_at)},
                       {"max_linear_at", where(a.max_linear_at)}});
    if (c.motion.contact.enabled) results.back()["contact"] = contact_json(a.contact);
  }
  return {{"config", config_json(c)},
          {"clips", jc},
          {"results", results},
          {"timing", {{"wall_s", wall_s}, {"steps", steps}, {"steps_per_s", wall_s > 0 ? steps / wall_s : 0.0}}}};
}

}  // namespace pdtrack::cli
