#include "metrics/metrics.h"

#include <algorithm>
#include <cmath>

#include "data/pair_stats.h"
#include "geometry/rotation.h"
#include "util/error.h"

namespace rpr {

NaivePrediction fit_naive(const std::vector<Rigid3>& labels) {
  NaivePrediction naive;
  if (labels.empty()) return naive;
  Eigen::Vector3d t_sum = Eigen::Vector3d::Zero();
  std::vector<Eigen::Quaterniond> rotations;
  rotations.reserve(labels.size());
  for (const Rigid3& label : labels) {
    t_sum += label.translation;
    rotations.push_back(label.rotation);
  }
  naive.translation = t_sum / static_cast<double>(labels.size());
  naive.rotation = chordal_mean(rotations);
  return naive;
}

void MetricOptions::check() const {
  if (!(epsilon > 0)) throw ConfigError("epsilon must be > 0");
  for (const auto& [metres, degrees] : thresholds) {
    if (!(metres > 0 && degrees > 0)) {
      throw ConfigError(
          str_cat("thresholds must be positive (got ", metres, " m, ", degrees, " deg)"));
    }
  }
}

double translation_error(const Rigid3& truth, const Rigid3& predicted) {
  return (truth.translation - predicted.translation).norm();
}

double rotation_error_deg(const Rigid3& truth, const Rigid3& predicted) {
  return rotation_distance_deg(truth.rotation, predicted.rotation);
}

double median(std::vector<double> values) {
  if (values.empty()) return NAN;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + mid);
  return 0.5 * (lower + upper);
}

double mean(const std::vector<double>& values) {
  if (values.empty()) return NAN;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / values.size();
}

Eigen::Vector3d euler_difference_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Vector3d d = a - b;
  for (int k = 0; k < 3; ++k) {
    d[k] = std::remainder(d[k], 360.0);  // in [-180, 180]
    if (d[k] == -180.0) d[k] = 180.0;
  }
  return d;
}

namespace {

// MAPE / MASE / MAPSE for vectors x_i (truth), x_hat_i (model), x_bar (naive), with
// difference(a, b) the error vector.
template <typename Difference>
NormalisedMetrics normalised(const std::vector<Eigen::Vector3d>& truth,
                             const std::vector<Eigen::Vector3d>& predicted,
                             const Eigen::Vector3d& naive, double epsilon, Difference difference) {
  NormalisedMetrics m;
  double model_sum_l1 = 0, model_sum_l2 = 0, naive_sum_l1 = 0, naive_sum_l2 = 0;
  double model_ape_l1 = 0, model_ape_l2 = 0, naive_ape_l1 = 0, naive_ape_l2 = 0;
  size_t ape_count_l1 = 0, ape_count_l2 = 0;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Vector3d e_model = difference(truth[i], predicted[i]);
    const Eigen::Vector3d e_naive = difference(truth[i], naive);
    const Eigen::Vector3d magnitude = difference(truth[i], zero);
    model_sum_l1 += e_model.lpNorm<1>();
    model_sum_l2 += e_model.norm();
    naive_sum_l1 += e_naive.lpNorm<1>();
    naive_sum_l2 += e_naive.norm();
    const double n1 = magnitude.lpNorm<1>();
    const double n2 = magnitude.norm();
    if (n1 >= epsilon) {
      model_ape_l1 += e_model.lpNorm<1>() / n1;
      naive_ape_l1 += e_naive.lpNorm<1>() / n1;
      ++ape_count_l1;
    }
    if (n2 >= epsilon) {
      model_ape_l2 += e_model.norm() / n2;
      naive_ape_l2 += e_naive.norm() / n2;
      ++ape_count_l2;
    } else {
      ++m.excluded;
    }
  }
  m.mape_l1 = ape_count_l1 ? model_ape_l1 / ape_count_l1 : NAN;
  m.mape_l2 = ape_count_l2 ? model_ape_l2 / ape_count_l2 : NAN;
  m.naive_mape_l1 = ape_count_l1 ? naive_ape_l1 / ape_count_l1 : NAN;
  m.naive_mape_l2 = ape_count_l2 ? naive_ape_l2 / ape_count_l2 : NAN;
  m.mase_l1 = naive_sum_l1 > 0 ? model_sum_l1 / naive_sum_l1 : NAN;
  m.mase_l2 = naive_sum_l2 > 0 ? model_sum_l2 / naive_sum_l2 : NAN;
  m.mapse_l1 = m.naive_mape_l1 > 0 ? m.mape_l1 / m.naive_mape_l1 : NAN;
  m.mapse_l2 = m.naive_mape_l2 > 0 ? m.mape_l2 / m.naive_mape_l2 : NAN;
  return m;
}

}  // namespace

MetricReport compute_metrics(const std::vector<Rigid3>& truth, const std::vector<Rigid3>& predicted,
                             const NaivePrediction& naive, const MetricOptions& options) {
  options.check();
  if (truth.size() != predicted.size()) {
    throw InputError(
        str_cat("metrics: ", truth.size(), " true poses but ", predicted.size(), " predictions"));
  }
  MetricReport report;
  report.count = truth.size();
  std::vector<double> e_t(truth.size()), e_r(truth.size()), norms(truth.size());
  std::vector<Eigen::Vector3d> t(truth.size()), t_hat(truth.size()), r(truth.size()),
      r_hat(truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    e_t[i] = translation_error(truth[i], predicted[i]);
    e_r[i] = rotation_error_deg(truth[i], predicted[i]);
    norms[i] = truth[i].translation.norm();
    t[i] = truth[i].translation;
    t_hat[i] = predicted[i].translation;
    r[i] = euler_angles_deg(truth[i].rotation_matrix());
    r_hat[i] = euler_angles_deg(predicted[i].rotation_matrix());
  }
  report.median_t = median(e_t);
  report.mean_t = mean(e_t);
  report.median_r = median(e_r);
  report.mean_r = mean(e_r);
  for (const auto& [metres, degrees] : options.thresholds) {
    size_t inside = 0;
    for (size_t i = 0; i < truth.size(); ++i) inside += e_t[i] <= metres && e_r[i] <= degrees;
    report.within.push_back(truth.empty() ? NAN : static_cast<double>(inside) / truth.size());
  }
  report.translation = normalised(
      t, t_hat, naive.translation, options.epsilon,
      [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) -> Eigen::Vector3d { return a - b; });
  report.rotation = normalised(r, r_hat, euler_angles_deg(naive.rotation.toRotationMatrix()),
                               options.epsilon, euler_difference_deg);
  report.subspace_diameter = rpr::subspace_diameter(norms);
  return report;
}

double area_under_curve(const std::vector<double>& thresholds, const std::vector<double>& values) {
  if (thresholds.size() != values.size()) {
    throw InputError("area_under_curve: thresholds and values differ in length");
  }
  double area = 0.0;
  int previous = -1;
  for (size_t i = 0; i < thresholds.size(); ++i) {
    if (!std::isfinite(values[i])) continue;
    if (previous >= 0) {
      area += 0.5 * (values[i] + values[previous]) * (thresholds[i] - thresholds[previous]);
    }
    previous = static_cast<int>(i);
  }
  return area;
}

}  // namespace rpr
