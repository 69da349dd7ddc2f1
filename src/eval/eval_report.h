#pragma once
// The report of `rpr eval` (SPEC section 7): metrics.json, metrics.csv (one row per threshold
// and model), auc.csv, report.md and plots/{errors_translation, errors_rotation, auc,
// translation_scatter, pair_histogram, subspace_diameter}.png, written atomically into a
// directory (report/report_writer.h).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/predictions.h"
#include "metrics/sweep.h"
#include "report/report_writer.h"

namespace rpr {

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
  bool plots = true;        // draw the figures
  nlohmann::json protocol;  // dataset, ground truth, overlap settings, thresholds (rpr compare)
};

ReportFiles write_eval_report(const std::string& dir, const SweepResult& sweep,
                              const SweepOptions& options,
                              const std::vector<PairPrediction>& predictions,
                              const NaivePrediction& naive, const EvalReportInfo& info);

}  // namespace rpr
