#pragma once
// Relative-pose metrics of SPEC section 6, as free functions over plain pose types.
//
// For N pairs with true relative poses (t_i, R_i) and predictions (t_hat_i, R_hat_i):
//   e_t = ||t_i - t_hat_i||_2 (m),  e_R = angle of R_i^T R_hat_i (deg; geometry/rotation.h's
//   rotation_distance_deg, the stable form of 2 acos |<q_i, q_hat_i>|)
//   MAPE_p  = mean_i ||t_i - t_hat_i||_p / ||t_i||_p     (pairs with ||t_i||_p < epsilon excluded)
//   MASE_p  = sum_i ||t_i - t_hat_i||_p / sum_i ||t_i - t_bar||_p   (t_bar: the naive prediction)
//   MAPSE_p = MAPE_p(model) / MAPE_p(naive)
// and the same three for rotation on Euler-angle vectors r = euler_angles_deg(R) (degrees),
// with each component difference wrapped to (-180, 180]. p = 1 and p = 2 are both reported.
// Subspace diameter: mean ||t_i|| + 2 std ||t_i|| (population std). AUC: trapezoid rule over an
// overlap-threshold grid.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "geometry/rigid3.h"

namespace rpr {

// The naive model's prediction (SPEC 6): the mean training translation and mean rotation.
struct NaivePrediction {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();

  Rigid3 as_pose() const { return Rigid3(rotation, translation); }
};

// The mean translation, and the chordal L2 mean rotation (geometry/rotation.h's chordal_mean).
NaivePrediction fit_naive(const std::vector<Rigid3>& labels);

struct MetricOptions {
  // (metres, degrees) pairs for the "fraction within" rates.
  std::vector<std::pair<double, double>> thresholds = {
      {0.05, 5.0}, {0.10, 10.0}, {0.25, 2.0}, {0.50, 5.0}, {1.0, 10.0}};
  double epsilon = 1e-6;  // MAPE excludes pairs with ||t||_p (or ||r||_p) below this

  void check() const;  // throws ConfigError
};

// Normalised metrics for one quantity (translation in metres or Euler angles in degrees).
struct NormalisedMetrics {
  double mape_l1 = 0, mape_l2 = 0;  // of the model
  double mase_l1 = 0, mase_l2 = 0;
  double mapse_l1 = 0, mapse_l2 = 0;
  double naive_mape_l1 = 0, naive_mape_l2 = 0;
  size_t excluded = 0;  // pairs left out of MAPE (norm below epsilon)
};

struct MetricReport {
  size_t count = 0;
  double median_t = 0, mean_t = 0;  // metres
  double median_r = 0, mean_r = 0;  // degrees
  std::vector<double> within;       // fraction within each MetricOptions::thresholds entry
  NormalisedMetrics translation;
  NormalisedMetrics rotation;    // on Euler angles
  double subspace_diameter = 0;  // of the true translations
};

double translation_error(const Rigid3& truth, const Rigid3& predicted);   // metres
double rotation_error_deg(const Rigid3& truth, const Rigid3& predicted);  // degrees, [0, 180]

// Median (mean of the two middle values for an even count); NaN for an empty set.
double median(std::vector<double> values);
double mean(const std::vector<double>& values);
// The same of `values` followed by `infinities` copies of +inf, without storing them (the
// failures of missing pairs): +inf when the middle reaches them, or for the mean when there are
// any (NaN when a value is NaN).
double median_with_infinities(std::vector<double> values, size_t infinities);
double mean_with_infinities(const std::vector<double>& values, size_t infinities);

// Every metric over the pairs (truth[i], predicted[i]); `naive` is the naive model's prediction
// used for MASE and MAPSE. Throws InputError if the sizes differ; an empty set gives count 0
// and NaN metrics.
MetricReport compute_metrics(const std::vector<Rigid3>& truth, const std::vector<Rigid3>& predicted,
                             const NaivePrediction& naive, const MetricOptions& options = {});

// compute_metrics in parts, for callers that aggregate many subsets of one pair set (rpr score's
// overlap thresholds) without recomputing each pair: the terms of one pair are computed once,
// a MetricAccumulator sums them in the order given (so the bits follow that order, and
// compute_metrics, which is an accumulator over its pairs in index order, gives the same).

// What MAPE divides by: ||t||_1, ||t||_2 (m) and ||r||_1, ||r||_2 of the Euler-angle vector (deg).
struct TruthTerms {
  double t_l1 = 0, t_l2 = 0;
  double r_l1 = 0, r_l2 = 0;
};

// One prediction's errors against one truth: e_t = ||t - t_hat||_2 (m, also the L2 of the
// translation error vector), e_R (deg), ||t - t_hat||_1, and the L1 and L2 of the wrapped
// Euler-angle error (deg).
struct PoseErrorTerms {
  double e_t = 0, e_r = 0;
  double t_l1 = 0;
  double r_l1 = 0, r_l2 = 0;
};

// The Euler-angle vector (degrees) of a pose's rotation, as the metrics use it.
Eigen::Vector3d pose_euler_deg(const Rigid3& pose);
TruthTerms truth_terms(const Rigid3& truth, const Eigen::Vector3d& truth_euler_deg);
PoseErrorTerms pose_error_terms(const Rigid3& truth, const Eigen::Vector3d& truth_euler_deg,
                                const Rigid3& predicted,
                                const Eigen::Vector3d& predicted_euler_deg);

// Sums compute_metrics' quantities over pairs added one at a time: add(truth, model errors,
// errors of the naive prediction that MASE / MAPSE divide by), then report() once.
class MetricAccumulator {
 public:
  explicit MetricAccumulator(const MetricOptions& options, size_t expected_pairs = 0);
  void add(const TruthTerms& truth, const PoseErrorTerms& model, const PoseErrorTerms& naive);
  MetricReport report() const;

 private:
  struct Sums {  // one quantity's sums (translation or rotation)
    double model_l1 = 0, model_l2 = 0, naive_l1 = 0, naive_l2 = 0;
    double model_ape_l1 = 0, model_ape_l2 = 0, naive_ape_l1 = 0, naive_ape_l2 = 0;
    size_t ape_count_l1 = 0, ape_count_l2 = 0, excluded = 0;

    void add(double model_l1, double model_l2, double naive_l1, double naive_l2, double norm_l1,
             double norm_l2, double epsilon);
    NormalisedMetrics metrics() const;
  };

  MetricOptions options_;
  size_t count_ = 0;
  // The finite (and NaN) errors; the +inf ones (failures) are only counted.
  std::vector<double> e_t_, e_r_, norms_;
  size_t infinite_t_ = 0, infinite_r_ = 0;
  std::vector<size_t> inside_;  // per options_.thresholds entry
  Sums translation_, rotation_;
};

// Trapezoid rule: integral of values over thresholds (strictly increasing); NaN values
// (thresholds without pairs) are skipped.
double area_under_curve(const std::vector<double>& thresholds, const std::vector<double>& values);

// Euler-angle difference with each component wrapped to (-180, 180].
Eigen::Vector3d euler_difference_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace rpr
