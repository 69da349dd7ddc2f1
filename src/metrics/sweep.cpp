#include "metrics/sweep.h"

#include <cmath>
#include <cstdio>

#include "util/error.h"

namespace rpr {

MaseReference parse_mase_reference(const std::string& text) {
  if (text == "train") return MaseReference::kTrain;
  if (text == "evaluated") return MaseReference::kEvaluated;
  throw ConfigError(str_cat("mase_reference must be 'train' or 'evaluated' (got '", text, "')"));
}

std::string to_string(MaseReference reference) {
  return reference == MaseReference::kTrain ? "train" : "evaluated";
}

void SweepOptions::check() const {
  if (thresholds.empty()) throw ConfigError("thresholds must not be empty");
  for (size_t i = 0; i < thresholds.size(); ++i) {
    if (!(thresholds[i] >= 0.0 && thresholds[i] <= 1.0)) {
      throw ConfigError(str_cat("thresholds[", i, "] must be in [0, 1] (got ", thresholds[i], ")"));
    }
    if (i > 0 && !(thresholds[i] > thresholds[i - 1])) {
      throw ConfigError(str_cat("thresholds must be strictly increasing (got ", thresholds[i - 1],
                                " then ", thresholds[i], ")"));
    }
  }
  metrics.check();
}

std::string within_key(double metres, double degrees) {
  char buffer[64];
  if (metres >= 1.0) {
    std::snprintf(buffer, sizeof(buffer), "%gm_%gdeg", metres, degrees);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%gcm_%gdeg", metres * 100.0, degrees);
  }
  return buffer;
}

std::vector<MetricDefinition> metric_definitions(const MetricOptions& options) {
  std::vector<MetricDefinition> defs = {
      {"median_t", "median e_t", "m", true, [](const MetricReport& r) { return r.median_t; }},
      {"mean_t", "mean e_t", "m", true, [](const MetricReport& r) { return r.mean_t; }},
      {"median_r", "median e_R", "deg", true, [](const MetricReport& r) { return r.median_r; }},
      {"mean_r", "mean e_R", "deg", true, [](const MetricReport& r) { return r.mean_r; }},
  };
  for (size_t i = 0; i < options.thresholds.size(); ++i) {
    const auto [metres, degrees] = options.thresholds[i];
    char label[64];
    std::snprintf(label, sizeof(label), "within %g m, %g deg", metres, degrees);
    defs.push_back(
        {"within_" + within_key(metres, degrees), label, "fraction", false,
         [i](const MetricReport& r) { return i < r.within.size() ? r.within[i] : NAN; }});
  }
  const auto add_normalised = [&](const std::string& q, const std::string& name,
                                  const NormalisedMetrics MetricReport::*member) {
    defs.push_back({"mape_" + q + "_l1", "MAPE " + name + " (L1)", "", true,
                    [member](const MetricReport& r) { return (r.*member).mape_l1; }});
    defs.push_back({"mape_" + q + "_l2", "MAPE " + name + " (L2)", "", true,
                    [member](const MetricReport& r) { return (r.*member).mape_l2; }});
    defs.push_back({"mase_" + q + "_l1", "MASE " + name + " (L1)", "", true,
                    [member](const MetricReport& r) { return (r.*member).mase_l1; }});
    defs.push_back({"mase_" + q + "_l2", "MASE " + name + " (L2)", "", true,
                    [member](const MetricReport& r) { return (r.*member).mase_l2; }});
    defs.push_back({"mapse_" + q + "_l1", "MAPSE " + name + " (L1)", "", true,
                    [member](const MetricReport& r) { return (r.*member).mapse_l1; }});
    defs.push_back({"mapse_" + q + "_l2", "MAPSE " + name + " (L2)", "", true,
                    [member](const MetricReport& r) { return (r.*member).mapse_l2; }});
  };
  add_normalised("t", "t", &MetricReport::translation);
  add_normalised("r", "R", &MetricReport::rotation);
  return defs;
}

SweepResult sweep_thresholds(const std::vector<PairPrediction>& predictions,
                             const NaivePrediction& naive, const SweepOptions& options) {
  options.check();
  SweepResult result;
  std::vector<Rigid3> truth, model, naive_poses;
  for (double tau : options.thresholds) {
    truth.clear();
    model.clear();
    naive_poses.clear();
    for (const PairPrediction& p : predictions) {
      if (p.score < tau) continue;
      truth.push_back(p.truth);
      model.push_back(p.model);
      naive_poses.push_back(p.naive);
    }
    ThresholdRow row;
    row.threshold = tau;
    row.pairs = truth.size();
    row.reference =
        options.mase_reference == MaseReference::kTrain || truth.empty() ? naive : fit_naive(truth);
    row.model = compute_metrics(truth, model, row.reference, options.metrics);
    row.naive = compute_metrics(truth, naive_poses, row.reference, options.metrics);
    row.subspace_diameter = row.model.subspace_diameter;
    if (truth.empty()) row.subspace_diameter = NAN;
    result.rows.push_back(std::move(row));
  }
  for (const MetricDefinition& def : metric_definitions(options.metrics)) {
    std::vector<double> model_values, naive_values;
    MetricAuc auc;
    auc.key = def.key;
    for (const ThresholdRow& row : result.rows) {
      model_values.push_back(row.pairs ? def.value(row.model) : NAN);
      naive_values.push_back(row.pairs ? def.value(row.naive) : NAN);
      auc.points += std::isfinite(model_values.back()) ? 1 : 0;
    }
    if (auc.points >= 2) {
      auc.model = area_under_curve(options.thresholds, model_values);
      auc.naive = area_under_curve(options.thresholds, naive_values);
    }
    result.auc.push_back(auc);
  }
  return result;
}

}  // namespace rpr
