#pragma once
// The report of `rpr score` on absolute poses (eval/score.h; relative predictions get the
// eval report of eval/eval_report.h): metrics.json (kind "absolute"), metrics.csv (one row per
// threshold and entry: model, model_predicted, naive, closest_map_frame), auc.csv,
// predictions.npy (one record per query: overlap, truth, prediction, naive, closest map frame),
// report.md and plots/absolute_errors.png, written atomically (eval/report_writer.h).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/report_writer.h"
#include "eval/score.h"

namespace rpr {

struct ScoreReportInfo {
  std::string scene;
  std::string config;
  std::string predictions;            // the file scored
  nlohmann::json protocol;            // dataset, ground truth, overlap settings, thresholds
  std::vector<std::string> warnings;  // shown at the top of the report
  bool plots = true;
};

// Every metric of one entry.
nlohmann::json absolute_metrics_json(const AbsoluteMetrics& m,
                                     const std::vector<std::pair<double, double>>& within);

// predictions.npy: query (u4), overlap (f8), closest_map (u4), predicted (u1), then tx..qz of
// truth_, model_ (NaN when not predicted), naive_, closest_ (world_from_cam, pose codec layout).
void write_absolute_predictions_npy(const std::string& path, const AbsoluteScore& score);

ReportFiles write_absolute_score_report(const std::string& dir, const AbsoluteScore& score,
                                        const AbsoluteScoreOptions& options,
                                        const ScoreReportInfo& info);

}  // namespace rpr
