#include "metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "data/pair_stats.h"
#include "geometry/rotation.h"
#include "util/error.h"

namespace rpr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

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

double median(std::vector<double> values) { return median_with_infinities(std::move(values), 0); }

double mean(const std::vector<double>& values) {
  if (values.empty()) return NAN;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / values.size();
}

double median_with_infinities(std::vector<double> values, size_t infinities) {
  const size_t n = values.size() + infinities;
  if (n == 0) return NAN;
  const size_t mid = n / 2;
  if (mid >= values.size()) return kInf;  // the upper middle is +inf, so is the mean of two
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (n % 2 == 1) return upper;
  const double lower = *std::max_element(values.begin(), values.begin() + mid);
  return 0.5 * (lower + upper);
}

double mean_with_infinities(const std::vector<double>& values, size_t infinities) {
  if (infinities == 0) return mean(values);
  for (const double v : values) {
    if (std::isnan(v)) return NAN;
  }
  return kInf;
}

Eigen::Vector3d euler_difference_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Vector3d d = a - b;
  for (int k = 0; k < 3; ++k) {
    d[k] = std::remainder(d[k], 360.0);  // in [-180, 180]
    if (d[k] == -180.0) d[k] = 180.0;
  }
  return d;
}

Eigen::Vector3d pose_euler_deg(const Rigid3& pose) {
  return euler_angles_deg(pose.rotation_matrix());
}

TruthTerms truth_terms(const Rigid3& truth, const Eigen::Vector3d& truth_euler_deg) {
  TruthTerms terms;
  terms.t_l1 = truth.translation.lpNorm<1>();
  terms.t_l2 = truth.translation.norm();
  const Eigen::Vector3d r = euler_difference_deg(truth_euler_deg, Eigen::Vector3d::Zero());
  terms.r_l1 = r.lpNorm<1>();
  terms.r_l2 = r.norm();
  return terms;
}

PoseErrorTerms pose_error_terms(const Rigid3& truth, const Eigen::Vector3d& truth_euler_deg,
                                const Rigid3& predicted,
                                const Eigen::Vector3d& predicted_euler_deg) {
  PoseErrorTerms terms;
  const Eigen::Vector3d dt = truth.translation - predicted.translation;
  terms.e_t = dt.norm();
  terms.e_r = rotation_error_deg(truth, predicted);
  terms.t_l1 = dt.lpNorm<1>();
  const Eigen::Vector3d dr = euler_difference_deg(truth_euler_deg, predicted_euler_deg);
  terms.r_l1 = dr.lpNorm<1>();
  terms.r_l2 = dr.norm();
  return terms;
}

MetricAccumulator::MetricAccumulator(const MetricOptions& options, size_t expected_pairs)
    : options_(options), inside_(options.thresholds.size(), 0) {
  options_.check();
  e_t_.reserve(expected_pairs);
  e_r_.reserve(expected_pairs);
  norms_.reserve(expected_pairs);
}

void MetricAccumulator::Sums::add(double m_l1, double m_l2, double n_l1, double n_l2,
                                  double norm_l1, double norm_l2, double epsilon) {
  model_l1 += m_l1;
  model_l2 += m_l2;
  naive_l1 += n_l1;
  naive_l2 += n_l2;
  if (norm_l1 >= epsilon) {
    model_ape_l1 += m_l1 / norm_l1;
    naive_ape_l1 += n_l1 / norm_l1;
    ++ape_count_l1;
  }
  if (norm_l2 >= epsilon) {
    model_ape_l2 += m_l2 / norm_l2;
    naive_ape_l2 += n_l2 / norm_l2;
    ++ape_count_l2;
  } else {
    ++excluded;
  }
}

NormalisedMetrics MetricAccumulator::Sums::metrics() const {
  NormalisedMetrics m;
  m.excluded = excluded;
  m.mape_l1 = ape_count_l1 ? model_ape_l1 / ape_count_l1 : NAN;
  m.mape_l2 = ape_count_l2 ? model_ape_l2 / ape_count_l2 : NAN;
  m.naive_mape_l1 = ape_count_l1 ? naive_ape_l1 / ape_count_l1 : NAN;
  m.naive_mape_l2 = ape_count_l2 ? naive_ape_l2 / ape_count_l2 : NAN;
  m.mase_l1 = naive_l1 > 0 ? model_l1 / naive_l1 : NAN;
  m.mase_l2 = naive_l2 > 0 ? model_l2 / naive_l2 : NAN;
  m.mapse_l1 = m.naive_mape_l1 > 0 ? m.mape_l1 / m.naive_mape_l1 : NAN;
  m.mapse_l2 = m.naive_mape_l2 > 0 ? m.mape_l2 / m.naive_mape_l2 : NAN;
  return m;
}

void MetricAccumulator::add(const TruthTerms& truth, const PoseErrorTerms& model,
                            const PoseErrorTerms& naive) {
  ++count_;
  if (model.e_t == kInf) {
    ++infinite_t_;
  } else {
    e_t_.push_back(model.e_t);
  }
  if (model.e_r == kInf) {
    ++infinite_r_;
  } else {
    e_r_.push_back(model.e_r);
  }
  norms_.push_back(truth.t_l2);
  for (size_t k = 0; k < options_.thresholds.size(); ++k) {
    const auto& [metres, degrees] = options_.thresholds[k];
    inside_[k] += model.e_t <= metres && model.e_r <= degrees;
  }
  translation_.add(model.t_l1, model.e_t, naive.t_l1, naive.e_t, truth.t_l1, truth.t_l2,
                   options_.epsilon);
  rotation_.add(model.r_l1, model.r_l2, naive.r_l1, naive.r_l2, truth.r_l1, truth.r_l2,
                options_.epsilon);
}

MetricReport MetricAccumulator::report() const {
  MetricReport report;
  report.count = count_;
  report.median_t = median_with_infinities(e_t_, infinite_t_);
  report.mean_t = mean_with_infinities(e_t_, infinite_t_);
  report.median_r = median_with_infinities(e_r_, infinite_r_);
  report.mean_r = mean_with_infinities(e_r_, infinite_r_);
  for (const size_t inside : inside_) {
    report.within.push_back(count_ == 0 ? NAN : static_cast<double>(inside) / count_);
  }
  report.translation = translation_.metrics();
  report.rotation = rotation_.metrics();
  report.subspace_diameter = rpr::subspace_diameter(norms_);
  return report;
}

MetricReport compute_metrics(const std::vector<Rigid3>& truth, const std::vector<Rigid3>& predicted,
                             const NaivePrediction& naive, const MetricOptions& options) {
  options.check();
  if (truth.size() != predicted.size()) {
    throw InputError(
        str_cat("metrics: ", truth.size(), " true poses but ", predicted.size(), " predictions"));
  }
  MetricAccumulator sums(options, truth.size());
  Rigid3 naive_pose;  // as given, not renormalised (Rigid3's constructor normalises)
  naive_pose.rotation = naive.rotation;
  naive_pose.translation = naive.translation;
  const Eigen::Vector3d naive_euler = pose_euler_deg(naive_pose);
  for (size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Vector3d r = pose_euler_deg(truth[i]);
    sums.add(truth_terms(truth[i], r),
             pose_error_terms(truth[i], r, predicted[i], pose_euler_deg(predicted[i])),
             pose_error_terms(truth[i], r, naive_pose, naive_euler));
  }
  return sums.report();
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
