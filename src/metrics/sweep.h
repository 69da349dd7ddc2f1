#pragma once
// The overlap-threshold sweep of SPEC section 6: per-pair predictions of a model and of the
// naive model on ground-truth pairs, evaluated on the pairs with overlap >= tau for every tau
// of a grid, and the area under each metric's curve (trapezoid rule). Torch-free: the
// predictions come from inference/evaluate.h or from a per-pair file (eval/predictions.h).
//
// MASE and MAPSE need the naive prediction t_bar: by default the naive model's own prediction
// (fit on the training pairs), so the naive model scores MASE = MAPSE = 1 by construction; with
// MaseReference::kEvaluated t_bar is the mean label of the pairs evaluated at each threshold.

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "geometry/rigid3.h"
#include "metrics/metrics.h"

namespace rpr {

// One evaluated pair: its frames (indices into the pair set's anchor and query lists), its
// overlap score, and the true and predicted anchor_from_query of the model and the naive model.
struct PairPrediction {
  uint32_t anchor = 0;
  uint32_t query = 0;
  double score = 0.0;
  Rigid3 truth;
  Rigid3 model;
  Rigid3 naive;
};

enum class MaseReference {
  kTrain,      // "train": t_bar is the naive model's prediction (its training-pair mean)
  kEvaluated,  // "evaluated": t_bar is the mean label of the pairs at each threshold
};
// "train" / "evaluated"; parse throws ConfigError naming the accepted values.
MaseReference parse_mase_reference(const std::string& text);
std::string to_string(MaseReference reference);

struct SweepOptions {
  std::vector<double> thresholds = {
      0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};      // tau,
                                                         // strictly increasing, each in [0, 1]
  MetricOptions metrics;                                 // "within" thresholds and the MAPE epsilon
  MaseReference mase_reference = MaseReference::kTrain;  // where t_bar comes from

  // Throws ConfigError naming the field ("thresholds must be strictly increasing ...").
  void check() const;
};

// The metrics of one threshold. With no pair at or above it, pairs == 0 and every metric is NaN
// (reports print "n/a").
struct ThresholdRow {
  double threshold = 0.0;
  size_t pairs = 0;                // pairs with score >= threshold
  double subspace_diameter = NAN;  // of their true translations (metres)
  NaivePrediction reference;       // the t_bar (and mean rotation) used for MASE / MAPSE
  MetricReport model;
  MetricReport naive;
};

// A scalar metric of a MetricReport, with what a report needs to label it.
struct MetricDefinition {
  std::string key;    // machine name: "median_t", "mase_t_l1", "within_5cm_5deg", ...
  std::string label;  // for people: "median e_t", "MASE t (L1)", ...
  std::string unit;   // "m", "deg", "" (ratios), "fraction"
  bool lower_is_better = true;
  std::function<double(const MetricReport&)> value;
};

// Every reported metric, in table order: median/mean e_t and e_R, the fractions within each
// MetricOptions threshold, MAPE, MASE, MAPSE (L1, L2) of translation and of rotation (Euler).
std::vector<MetricDefinition> metric_definitions(const MetricOptions& options);

// Area under the curve of one metric over the thresholds, for both models. NaN thresholds
// (no pairs) are skipped by the trapezoid rule; `points` counts the thresholds used.
struct MetricAuc {
  std::string key;
  double model = NAN;
  double naive = NAN;
  int points = 0;
};

struct SweepResult {
  std::vector<ThresholdRow> rows;  // one per threshold, in order
  std::vector<MetricAuc> auc;      // one per metric_definitions() entry, same order
};

// Evaluates every threshold. `naive` is the naive model's prediction (the t_bar of
// MaseReference::kTrain). The predictions' scores select the pairs of each row.
SweepResult sweep_thresholds(const std::vector<PairPrediction>& predictions,
                             const NaivePrediction& naive, const SweepOptions& options);

// "5cm_5deg" for (0.05, 5), "25cm_2deg" for (0.25, 2), "1m_10deg" for (1, 10).
std::string within_key(double metres, double degrees);

}  // namespace rpr
