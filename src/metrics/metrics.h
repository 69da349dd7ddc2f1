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

// Every metric over the pairs (truth[i], predicted[i]); `naive` is the naive model's prediction
// used for MASE and MAPSE. Throws InputError if the sizes differ; an empty set gives count 0
// and NaN metrics.
MetricReport compute_metrics(const std::vector<Rigid3>& truth, const std::vector<Rigid3>& predicted,
                             const NaivePrediction& naive, const MetricOptions& options = {});

// Trapezoid rule: integral of values over thresholds (strictly increasing); NaN values
// (thresholds without pairs) are skipped.
double area_under_curve(const std::vector<double>& thresholds, const std::vector<double>& values);

// Euler-angle difference with each component wrapped to (-180, 180].
Eigen::Vector3d euler_difference_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace rpr
