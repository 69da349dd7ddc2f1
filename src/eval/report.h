#pragma once
// Reports of rpr eval, reloc and generalize (SPEC section 7): JSON and CSV for machines, a
// Markdown report for people (report.md, with the figures beside it in plots/), the figures
// drawn by gnuplot (util/gnuplot.h; each with its .dat and .gp so it can be restyled). Every
// writer writes atomically into `dir` and returns what it wrote; a figure that cannot be drawn
// (no gnuplot) is listed in ReportFiles::warnings and left out of the report, the numbers are
// still written.
//
// Numbers without a value (a threshold with no pairs) are "n/a" in Markdown, empty in CSV and
// null in JSON.

#include <string>
#include <vector>

#include "eval/generalize.h"
#include "eval/relocalization.h"
#include "eval/sweep.h"

namespace rpr {

struct ReportFiles {
  std::vector<std::string> files;     // every file written (paths)
  std::vector<std::string> warnings;  // figures that could not be drawn, and why
  std::string markdown;               // the report.md path
};

// What an eval report says about its inputs.
struct EvalReportInfo {
  std::string scene;         // dataset name
  std::string config;        // config file ("" for defaults)
  std::string checkpoint;    // model checkpoint
  std::string model;         // the model's architecture (JSON)
  std::string naive_source;  // where the naive model came from
  std::string pairs_source;  // pair file or "mined (test x train)"
  size_t total_pairs = 0;    // pairs before skipping
  size_t skipped_pairs = 0;  // pairs dropped for missing images
  std::vector<std::string> missing_images;
  size_t images = 0;  // images through the backbone
  double descriptor_seconds = 0.0;
  double decode_seconds = 0.0;
  bool plots = true;  // draw the figures
};

// "0.123" style for a metric (4 significant digits), "n/a" for NaN.
std::string format_metric(double value);

// The overview table of a sweep (one row per threshold: pairs, subspace diameter, median e_t,
// median e_R, MASE t and R (L1) for model and naive) as Markdown.
std::string sweep_overview_markdown(const SweepResult& sweep);
// A table per threshold with every metric, model and naive side by side, as Markdown.
std::string sweep_tables_markdown(const SweepResult& sweep, const SweepOptions& options);
// The AUC table (metric, model, naive, model - naive) as Markdown.
std::string auc_markdown(const SweepResult& sweep, const SweepOptions& options);

// Writes metrics.json, metrics.csv (one row per threshold and model), auc.csv, report.md and
// plots/{errors_translation, errors_rotation, auc, translation_scatter, pair_histogram,
// subspace_diameter}.png.
ReportFiles write_eval_report(const std::string& dir, const SweepResult& sweep,
                              const SweepOptions& options,
                              const std::vector<PairPrediction>& predictions,
                              const NaivePrediction& naive, const EvalReportInfo& info);

struct RelocReportInfo {
  std::string scene;
  std::string config;
  std::string checkpoint;
  std::string naive_source;                 // "" when no naive model was evaluated
  std::string fusion;                       // fusion method of k > 1
  std::string retrieval_method;             // exact | faiss_ivf
  std::vector<std::string> missing_images;  // skipped frames
  bool plots = true;
};

// The summary table (one row per estimate: retrieval only, top-1, fused, naive) as Markdown.
std::string reloc_summary_markdown(const RelocResult& result,
                                   const std::vector<std::pair<double, double>>& thresholds);

// Writes reloc.json, reloc_summary.csv, queries.csv (one row per query), report.md and
// plots/{reloc_errors, reloc_overlap}.png. map_names / query_names: the frames' names.
ReportFiles write_reloc_report(const std::string& dir, const RelocResult& result,
                               const RelocOptions& options,
                               const std::vector<std::string>& map_names,
                               const std::vector<std::string>& query_names,
                               const RelocReportInfo& info);

// The scene x scene tables (median e_t, median e_R, MASE t (L1), MASE R (L1) at the chosen
// threshold, AUC of median e_t) and the similarity matrix, as Markdown.
std::string generalize_markdown(const GeneralizeResult& result);

// Writes generalize.json, generalize.csv (one row per train scene, eval scene, threshold),
// similarity.csv, report.md and plots/{generalize_heatmap, similarity}.png.
ReportFiles write_generalize_report(const std::string& dir, const GeneralizeResult& result,
                                    const std::string& config, bool plots = true);

}  // namespace rpr
