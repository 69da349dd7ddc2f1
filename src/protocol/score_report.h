#pragma once
// The reports of `rpr score` (protocol/score.h), written atomically (report/report_writer.h).
// Absolute poses: metrics.json (kind "absolute"), metrics.csv (one row per threshold and entry:
// model, model_predicted, naive, closest_map_frame), auc.csv, predictions.npy (one record per
// query: overlap, truth, prediction, naive, closest map frame), report.md and
// plots/absolute_errors.png.
// Relative pairs: metrics.json (kind "relative", rpr eval's layout with the rows' entries model,
// model_predicted, naive, and "translation" / "translation_unit"), metrics.csv (rpr eval's
// columns, three rows per threshold: model, model_predicted, naive; in direction mode the
// columns median_t_deg, mean_t_deg and within_<d>deg_<d>deg), auc.csv (metric, model,
// model_predicted, naive, points), report.md and, in metric mode, rpr eval's sweep figures of
// the predicted pairs (eval/sweep_report.h).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "protocol/score.h"
#include "report/report_writer.h"

namespace rpr {

struct ScoreReportInfo {
  std::string scene;
  std::string config;
  std::string predictions;            // the file scored
  nlohmann::json protocol;            // dataset, ground truth, overlap settings, thresholds
  std::vector<std::string> warnings;  // shown at the top of the report
  bool plots = true;
  // Relative files only:
  std::string convention;    // anchor_from_query / query_from_anchor
  std::string naive_source;  // where the naive model came from
  std::string pairs_source;  // the ground-truth pairs and how many were predicted
};

// score.json of a relative score: the file, its convention and translation mode, how many lines
// were read, matched, outside the protocol, missing and invalid (with the invalid lines), the
// ground-truth pair count, the warnings and the coverage per threshold.
nlohmann::json relative_score_summary_json(const std::string& predictions,
                                           RelativeConvention convention, TranslationMode mode,
                                           const ResolvedPredictions& resolved,
                                           const RelativeJoin& join, size_t ground_truth_pairs,
                                           const RelativeScore& score,
                                           const std::vector<std::string>& warnings);
// score.json of an absolute score: the file, the query count, matched, missing, invalid.
nlohmann::json absolute_score_summary_json(const std::string& predictions, size_t queries,
                                           const ResolvedPredictions& resolved,
                                           const std::vector<std::string>& warnings);
// Writes dir/score.json atomically.
void write_score_summary(const std::string& dir, const nlohmann::json& summary);

// Every metric of one entry.
nlohmann::json absolute_metrics_json(const AbsoluteMetrics& m,
                                     const std::vector<std::pair<double, double>>& within);

// predictions.npy: query (u4), overlap (f8), closest_map (u4), predicted (u1), then tx..qz of
// truth_, model_ (NaN when not predicted), naive_, closest_ (world_from_cam, pose codec layout).
void write_absolute_predictions_npy(const std::string& path, const AbsoluteScore& score);

ReportFiles write_absolute_score_report(const std::string& dir, const AbsoluteScore& score,
                                        const AbsoluteScoreOptions& options,
                                        const ScoreReportInfo& info);

// The overview table of a relative score (one row per threshold: pairs, predicted, median e_t
// and e_R and MASE t / R (L1) of model, model_predicted and naive), as Markdown; the e_t unit
// is the score's translation unit.
std::string relative_overview_markdown(const RelativeScore& score);

// `predictions` (the predicted pairs) and `naive` draw the sweep figures of the predicted pairs.
ReportFiles write_relative_score_report(const std::string& dir, const RelativeScore& score,
                                        const RelativeScoreOptions& options,
                                        const std::vector<PairPrediction>& predictions,
                                        const NaivePrediction& naive, const ScoreReportInfo& info);

}  // namespace rpr
