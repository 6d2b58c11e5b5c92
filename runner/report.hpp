#pragma once
// The paper's tables (1-4) as Markdown, and the evaluation as JSON.
#include <nlohmann/json.hpp>
#include <string>

#include "evaluation.hpp"
#include "tracker/capture_residual.hpp"

namespace pdtrack::cli {

// Tables 1/2 (normalised to Local Space Error; needs the local method) and
// 3/4 (numerical), one pair per scale, in the paper's layout.
std::string markdown_tables(const std::vector<Aggregate>& aggregates, const EvaluationConfig& config,
                            const std::vector<Clip>& clips);

// Contact mode's measures per scale and method (pdtrack eval --contact).
std::string markdown_contact_table(const std::vector<Aggregate>& aggregates, const EvaluationConfig& config);
nlohmann::json contact_json(const ContactTotals& totals);
// Each clip's fitted floor and self-collision verdicts, for every scale:
// `prepared` holds one motion per clip and scale, scale-major (evaluate()).
// As text: the pairs off because they overlap in the rest pose and those
// the clip's own motion penetrates; as JSON: the floor and every pair that
// does not collide, with its rule.
std::string contact_models_text(const std::vector<Clip>& clips,
                                const std::vector<std::shared_ptr<const TrackedMotion>>& prepared,
                                const std::vector<double>& scales);
nlohmann::json contact_models_json(const std::vector<Clip>& clips,
                                   const std::vector<std::shared_ptr<const TrackedMotion>>& prepared,
                                   const std::vector<double>& scales);

// What each clip's desired motion asks of the root with forces at its own
// soles' corners within `within_m` of the floor (tracker/capture_residual.hpp),
// one per clip; `prepared` as above, its first scale's motions (the
// capture's dynamics do not depend on the simulated model's scale). As text
// and JSON, each clip's and all clips' together.
std::vector<CaptureResidual> capture_residuals(const std::vector<Clip>& clips,
                                               const std::vector<std::shared_ptr<const TrackedMotion>>& prepared,
                                               double within_m);
std::string capture_residual_text(const std::vector<Clip>& clips, const std::vector<CaptureResidual>& each,
                                  double within_m);
nlohmann::json capture_residual_json(const std::vector<Clip>& clips, const std::vector<CaptureResidual>& each,
                                     double within_m);

nlohmann::json config_json(const EvaluationConfig& config);
nlohmann::json stats_json(const ErrorStats& stats);
// {"config", "clips", "results", "timing"} as issue 5 specifies.
nlohmann::json evaluation_json(const std::vector<Clip>& clips, const std::vector<Aggregate>& aggregates,
                               const EvaluationConfig& config, double wall_s, long long steps_simulated);

}  // namespace pdtrack::cli
