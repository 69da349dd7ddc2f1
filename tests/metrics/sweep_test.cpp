#include "metrics/sweep.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

Rigid3 translation(double x, double y, double z) {
  return Rigid3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(x, y, z));
}

PairPrediction pair(double score, const Rigid3& truth, const Rigid3& model, const Rigid3& naive) {
  PairPrediction p;
  p.score = score;
  p.truth = truth;
  p.model = model;
  p.naive = naive;
  return p;
}

TEST(Sweep, RowsSelectPairsByScoreAndEmptyRowsAreNaN) {
  NaivePrediction naive;
  naive.translation = Eigen::Vector3d(1, 0, 0);
  const Rigid3 n = naive.as_pose();
  // Scores 0.15, 0.35, 0.55: thresholds 0.1 .. 0.9 keep 3, 2, 2, 1, 1, 0, 0, 0, 0 pairs.
  const std::vector<PairPrediction> predictions = {
      pair(0.15, translation(2, 0, 0), translation(2, 0, 0), n),
      pair(0.35, translation(1, 1, 0), translation(1, 0, 0), n),
      pair(0.55, translation(0, 0, 1), translation(0, 0, 0), n)};
  SweepOptions options;
  const SweepResult r = sweep_thresholds(predictions, naive, options);
  ASSERT_EQ(r.rows.size(), 9u);
  const std::vector<size_t> expected = {3, 2, 2, 1, 1, 0, 0, 0, 0};
  for (size_t i = 0; i < 9; ++i) EXPECT_EQ(r.rows[i].pairs, expected[i]) << "threshold " << i;
  // tau = 0.5: only the third pair: e_t = 1, naive error |(0,0,1) - (1,0,0)| = sqrt 2.
  EXPECT_DOUBLE_EQ(r.rows[4].model.median_t, 1.0);
  EXPECT_NEAR(r.rows[4].model.translation.mase_l2, 1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(r.rows[4].subspace_diameter, 1.0);
  EXPECT_EQ(r.rows[5].pairs, 0u);
  EXPECT_TRUE(std::isnan(r.rows[5].model.median_t));
  EXPECT_TRUE(std::isnan(r.rows[5].subspace_diameter));
  // The naive model predicts t_bar itself: MASE and MAPSE are exactly 1 wherever defined.
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_DOUBLE_EQ(r.rows[i].naive.translation.mase_l1, 1.0);
    EXPECT_DOUBLE_EQ(r.rows[i].naive.translation.mapse_l2, 1.0);
  }
}

TEST(Sweep, AucIsTheTrapezoidOverThresholdsWithPairs) {
  NaivePrediction naive;
  const Rigid3 n = naive.as_pose();
  // One pair at score 0.45 with e_t = 0.5: thresholds 0.1 .. 0.4 have it, 0.5 .. 0.9 do not.
  const std::vector<PairPrediction> predictions = {
      pair(0.45, translation(1, 0, 0), translation(0.5, 0, 0), n)};
  SweepOptions options;
  const SweepResult r = sweep_thresholds(predictions, naive, options);
  size_t index = 0;
  while (r.auc[index].key != "median_t") ++index;
  EXPECT_EQ(r.auc[index].points, 4);
  EXPECT_NEAR(r.auc[index].model, 0.5 * 0.3, 1e-12);  // constant 0.5 over [0.1, 0.4]
  EXPECT_NEAR(r.auc[index].naive, 1.0 * 0.3, 1e-12);
  // A single threshold with pairs has no area: n/a.
  SweepOptions one;
  one.thresholds = {0.4, 0.5};
  const SweepResult single = sweep_thresholds(predictions, naive, one);
  EXPECT_TRUE(std::isnan(single.auc[index].model));
}

TEST(Sweep, EvaluatedReferenceMakesTheMeanScoreMaseOne) {
  // The naive model fit on exactly the evaluated pairs is the reference itself.
  std::vector<Rigid3> labels;
  for (int i = 0; i < 50; ++i) labels.push_back(test::random_pose(1.0));
  const NaivePrediction fit = fit_naive(labels);
  std::vector<PairPrediction> predictions;
  for (const Rigid3& l : labels) predictions.push_back(pair(0.5, l, l, fit.as_pose()));
  SweepOptions options;
  options.thresholds = {0.2, 0.4};
  options.mase_reference = MaseReference::kEvaluated;
  NaivePrediction other;
  other.translation = Eigen::Vector3d(5, 5, 5);  // ignored with the evaluated reference
  const SweepResult r = sweep_thresholds(predictions, other, options);
  for (const ThresholdRow& row : r.rows) {
    EXPECT_NEAR(row.naive.translation.mase_l1, 1.0, 1e-9);
    EXPECT_NEAR(row.naive.translation.mase_l2, 1.0, 1e-9);
    EXPECT_NEAR(row.naive.rotation.mase_l1, 1.0, 1e-9);
    EXPECT_DOUBLE_EQ(row.model.translation.mase_l1, 0.0);  // a perfect model
    EXPECT_DOUBLE_EQ(row.model.median_r, 0.0);
  }
}

TEST(Sweep, MetricDefinitionsCoverEveryReportedNumber) {
  const std::vector<MetricDefinition> defs = metric_definitions(MetricOptions());
  // 4 standard + 5 within + 6 translation + 6 rotation.
  EXPECT_EQ(defs.size(), 21u);
  EXPECT_EQ(defs[4].key, "within_5cm_5deg");
  EXPECT_EQ(defs[8].key, "within_1m_10deg");
  EXPECT_FALSE(defs[4].lower_is_better);
  EXPECT_EQ(defs.back().key, "mapse_r_l2");
}

TEST(Sweep, BadThresholdsAreConfigErrors) {
  SweepOptions options;
  options.thresholds = {0.3, 0.2};
  EXPECT_THROW(options.check(), ConfigError);
  options.thresholds = {};
  EXPECT_THROW(options.check(), ConfigError);
  options.thresholds = {0.5, 1.5};
  EXPECT_THROW(options.check(), ConfigError);
  EXPECT_THROW(parse_mase_reference("test"), ConfigError);
}

}  // namespace
}  // namespace rpr
