#include "metrics/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

Rigid3 translation(double x, double y, double z) {
  return Rigid3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(x, y, z));
}

Rigid3 yaw(double degrees) {
  return Rigid3(
      Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitZ())),
      Eigen::Vector3d::Zero());
}

TEST(Metrics, HandWorkedTranslation) {
  // truth (1,0,0), (0,2,0); model (1,1,0), (0,0,0); naive (0.5,1,0).
  const std::vector<Rigid3> truth = {translation(1, 0, 0), translation(0, 2, 0)};
  const std::vector<Rigid3> model = {translation(1, 1, 0), translation(0, 0, 0)};
  NaivePrediction naive;
  naive.translation = Eigen::Vector3d(0.5, 1, 0);
  const MetricReport r = compute_metrics(truth, model, naive);
  EXPECT_EQ(r.count, 2u);
  EXPECT_DOUBLE_EQ(r.median_t, 1.5);
  EXPECT_DOUBLE_EQ(r.mean_t, 1.5);
  EXPECT_DOUBLE_EQ(r.translation.mape_l2, 1.0);  // mean(1/1, 2/2)
  EXPECT_NEAR(r.translation.mase_l2, 3.0 / (2 * std::sqrt(1.25)), 1e-12);
  EXPECT_DOUBLE_EQ(r.translation.mase_l1, 1.0);          // (1 + 2) / (1.5 + 1.5)
  EXPECT_DOUBLE_EQ(r.translation.naive_mape_l1, 1.125);  // mean(1.5/1, 1.5/2)
  EXPECT_NEAR(r.translation.mapse_l1, 1.0 / 1.125, 1e-12);
  // |t| = {1, 2}: mean 1.5 + 2 * 0.5.
  EXPECT_DOUBLE_EQ(r.subspace_diameter, 2.5);
  EXPECT_DOUBLE_EQ(r.median_r, 0.0);
}

TEST(Metrics, PerfectModelScoresZero) {
  std::vector<Rigid3> truth;
  truth.reserve(50);
  for (int i = 0; i < 50; ++i) truth.push_back(test::random_pose());
  const MetricReport r = compute_metrics(truth, truth, fit_naive(truth));
  EXPECT_NEAR(r.median_t, 0.0, 1e-12);
  EXPECT_NEAR(r.median_r, 0.0, 1e-5);
  EXPECT_NEAR(r.translation.mase_l1, 0.0, 1e-12);
  EXPECT_NEAR(r.translation.mape_l2, 0.0, 1e-12);
  EXPECT_NEAR(r.rotation.mase_l1, 0.0, 1e-9);
  for (double w : r.within) EXPECT_DOUBLE_EQ(w, 1.0);
}

TEST(Metrics, NaiveModelOnItsOwnTrainingPairsHasMaseOne) {
  std::vector<Rigid3> labels;
  labels.reserve(200);
  for (int i = 0; i < 200; ++i) {
    labels.push_back(test::random_pose(1.0) * yaw(0));
  }
  const NaivePrediction naive = fit_naive(labels);
  const std::vector<Rigid3> predictions(labels.size(), naive.as_pose());
  const MetricReport r = compute_metrics(labels, predictions, naive);
  EXPECT_DOUBLE_EQ(r.translation.mase_l1, 1.0);
  EXPECT_DOUBLE_EQ(r.translation.mase_l2, 1.0);
  EXPECT_DOUBLE_EQ(r.translation.mapse_l2, 1.0);
  EXPECT_DOUBLE_EQ(r.rotation.mase_l1, 1.0);
  // The mean translation is exactly the average.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Rigid3& l : labels) sum += l.translation;
  EXPECT_LT((naive.translation - sum / 200.0).norm(), 1e-12);
}

TEST(Metrics, NormalisedMetricsAreScaleInvariant) {
  std::vector<Rigid3> truth, model, truth_scaled, model_scaled;
  for (int i = 0; i < 100; ++i) {
    const Rigid3 t = test::random_pose();
    const Rigid3 p = Rigid3(t.rotation, t.translation + 0.3 * Eigen::Vector3d::Random());
    truth.push_back(t);
    model.push_back(p);
    truth_scaled.push_back(Rigid3(t.rotation, 7.0 * t.translation));
    model_scaled.push_back(Rigid3(p.rotation, 7.0 * p.translation));
  }
  NaivePrediction naive = fit_naive(truth);
  const MetricReport a = compute_metrics(truth, model, naive);
  naive.translation *= 7.0;
  const MetricReport b = compute_metrics(truth_scaled, model_scaled, naive);
  EXPECT_NEAR(a.translation.mase_l1, b.translation.mase_l1, 1e-12);
  EXPECT_NEAR(a.translation.mape_l2, b.translation.mape_l2, 1e-12);
  EXPECT_NEAR(a.translation.mapse_l1, b.translation.mapse_l1, 1e-12);
  EXPECT_NEAR(b.median_t, 7.0 * a.median_t, 1e-12);
  EXPECT_NEAR(b.subspace_diameter, 7.0 * a.subspace_diameter, 1e-12);
}

TEST(Metrics, RotationErrorAndEulerWrap) {
  EXPECT_NEAR(rotation_error_deg(yaw(0), yaw(90)), 90.0, 1e-9);
  EXPECT_NEAR(rotation_error_deg(yaw(179), yaw(-179)), 2.0, 1e-9);
  // Euler components differ by 2 deg across the +-180 seam, not 358.
  const Eigen::Vector3d d =
      euler_difference_deg(Eigen::Vector3d(0, 0, 179), Eigen::Vector3d(0, 0, -179));
  EXPECT_NEAR(d[2], -2.0, 1e-12);
  const std::vector<Rigid3> truth = {yaw(10), yaw(20)};
  const std::vector<Rigid3> model = {yaw(12), yaw(20)};
  NaivePrediction naive;  // identity
  const MetricReport r = compute_metrics(truth, model, naive);
  EXPECT_NEAR(r.mean_r, 1.0, 1e-9);
  EXPECT_NEAR(r.rotation.mase_l1, 2.0 / 30.0, 1e-9);
  EXPECT_NEAR(r.rotation.mape_l1, 0.5 * (2.0 / 10.0), 1e-9);
}

TEST(Metrics, WithinThresholdsAndExclusion) {
  const std::vector<Rigid3> truth = {translation(0, 0, 0), translation(1, 0, 0)};
  const std::vector<Rigid3> model = {translation(0.04, 0, 0), translation(1.2, 0, 0)};
  MetricOptions options;
  options.thresholds = {{0.05, 5.0}, {0.25, 2.0}};
  const MetricReport r = compute_metrics(truth, model, NaivePrediction{}, options);
  EXPECT_DOUBLE_EQ(r.within[0], 0.5);
  EXPECT_DOUBLE_EQ(r.within[1], 1.0);
  EXPECT_EQ(r.translation.excluded, 1u);  // |t| = 0 cannot enter MAPE
  EXPECT_NEAR(r.translation.mape_l2, 0.2, 1e-12);
  EXPECT_THROW(compute_metrics(truth, {translation(0, 0, 0)}, NaivePrediction{}), InputError);
  const MetricReport empty = compute_metrics({}, {}, NaivePrediction{});
  EXPECT_EQ(empty.count, 0u);
  EXPECT_TRUE(std::isnan(empty.median_t));
}

TEST(Metrics, AreaUnderCurveTrapezoid) {
  EXPECT_NEAR(area_under_curve({0.1, 0.2, 0.3}, {1, 2, 3}), 0.4, 1e-12);
  EXPECT_NEAR(area_under_curve({0.1, 0.2, 0.3}, {1, 2, NAN}), 0.15, 1e-12);
  EXPECT_DOUBLE_EQ(area_under_curve({0.5}, {1}), 0.0);
  EXPECT_NEAR(median({3, 1, 2, 10}), 2.5, 1e-15);
}

TEST(Metrics, MedianAndMeanWithInfinitiesEqualThoseOfTheListedInfinities) {
  // The failures of missing pairs are counted, not stored: the statistics must equal those of the
  // list with every +inf written out, for odd and even counts, and with the middle on either side.
  const double inf = std::numeric_limits<double>::infinity();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(0.0, 10.0);
  for (size_t finite = 0; finite <= 7; ++finite) {
    for (size_t infinities = 0; infinities <= 9; ++infinities) {
      std::vector<double> values;
      for (size_t i = 0; i < finite; ++i) values.push_back(value(rng));
      std::vector<double> listed = values;
      listed.insert(listed.end(), infinities, inf);
      const double m = median_with_infinities(values, infinities);
      const double expected = median(listed);
      if (std::isnan(expected)) {
        EXPECT_TRUE(std::isnan(m)) << finite << " " << infinities;
      } else {
        EXPECT_EQ(m, expected) << finite << " " << infinities;
      }
      const double mu = mean_with_infinities(values, infinities);
      const double expected_mean = mean(listed);
      if (std::isnan(expected_mean)) {
        EXPECT_TRUE(std::isnan(mu)) << finite << " " << infinities;
      } else {
        EXPECT_EQ(mu, expected_mean) << finite << " " << infinities;
      }
    }
  }
  // A NaN error keeps the mean NaN with failures, as in the listed sum.
  EXPECT_TRUE(std::isnan(mean_with_infinities({1.0, NAN}, 2)));
  // Hand-worked: {1, 2, 3} and two failures: the middle of 5 is 3; with three, (3 + inf) / 2.
  EXPECT_EQ(median_with_infinities({3.0, 1.0, 2.0}, 2), 3.0);
  EXPECT_EQ(median_with_infinities({3.0, 1.0, 2.0}, 3), inf);
  EXPECT_EQ(median_with_infinities({3.0, 1.0, 2.0}, 1), 2.5);
}

}  // namespace
}  // namespace rpr
