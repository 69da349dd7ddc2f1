#pragma once
// The parts of a report about a threshold sweep (metrics/sweep.h), shared by the eval report, each
// cell of the generalize report and `rpr score`: the Markdown tables, the JSON rows, the CSV rows
// and the error-vs-threshold figures (model vs naive).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "metrics/sweep.h"
#include "report/report_writer.h"

namespace rpr {

// The overview table of a sweep (one row per threshold: pairs, subspace diameter, median e_t,
// median e_R, MASE t and R (L1) for model and naive) as Markdown.
std::string sweep_overview_markdown(const SweepResult& sweep);
// A table per threshold with every metric, model and naive side by side, as Markdown.
std::string sweep_tables_markdown(const SweepResult& sweep, const SweepOptions& options);
// The AUC table (metric, model, naive, model - naive) as Markdown.
std::string auc_markdown(const SweepResult& sweep, const SweepOptions& options);

// Every metric of one model at one threshold (null values when the threshold has no pairs).
nlohmann::json metrics_json(const std::vector<MetricDefinition>& defs, const MetricReport& report,
                            bool has_pairs);
// {"translation": [x, y, z], "rotation_wxyz": [w, x, y, z]}.
nlohmann::json pose_json(const Eigen::Vector3d& t, const Eigen::Quaterniond& q);
// {metric: {"model", "naive", "points"}} of the sweep's AUCs.
nlohmann::json auc_json(const SweepResult& sweep);

// "threshold,model,pairs,subspace_diameter,<metric keys>" and its rows, two per threshold
// (model, naive); `lead` is prepended to every row (e.g. "scene_a,scene_b,").
std::string sweep_csv_header(const std::vector<MetricDefinition>& defs);
std::string sweep_csv_rows(const SweepResult& sweep, const std::vector<MetricDefinition>& defs,
                           const std::string& lead = "");
// "metric,model,naive,points" and one row per metric.
std::string auc_csv(const SweepResult& sweep);

// The figures of a sweep, as paths relative to the report ("" when not drawn).
struct SweepFigures {
  std::string errors_translation;  // standard vs normalised translation metrics vs tau
  std::string errors_rotation;     // the same for rotation
  std::string auc;                 // AUC of ten metrics, model vs naive
  std::string subspace_diameter;   // subspace diameter and pairs vs tau
};
// Writes plots/sweep.dat and draws the figures (nothing when the writer has no plots).
SweepFigures draw_sweep_figures(ReportWriter& writer, const SweepResult& sweep,
                                const std::vector<MetricDefinition>& defs);

}  // namespace rpr
