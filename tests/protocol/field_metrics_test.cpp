// The field's own metrics (protocol/field_metrics.h) against hand-worked cases and against an
// independent numpy implementation of the published definitions
// (tests/protocol/field_metrics_reference.py): map-free's set with ties in confidence, all
// queries failing, one scene without any estimate, estimates without confidences; the pose AUC
// with failures and pairs without a true direction.
#include "protocol/field_metrics.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "metrics/metrics.h"
#include "protocol/field_metrics_reference.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using nlohmann::json;

constexpr double kTolerance = 1e-9;

TEST(FieldMetrics, ConfidenceAucWithTiesIsTheHandWorkedAveragePrecision) {
  // Confidences 0.9, 0.9, 0.5, 0.1 (a tie at the top), correct 1 0 1 1, one missing query:
  // groups end at 2, 3, 4 accepted of 5 queries: 2/5 * 1/2 + 1/5 * 2/3 + 1/5 * 3/4.
  const double expected = 0.4 * 0.5 + 0.2 * 2.0 / 3.0 + 0.2 * 0.75;
  EXPECT_NEAR(confidence_auc({0.9, 0.5, 0.9, 0.1}, {true, true, false, true}, 1), expected, 1e-15);
  // The order within a tie does not matter.
  EXPECT_NEAR(confidence_auc({0.9, 0.9, 0.5, 0.1}, {false, true, true, true}, 1), expected, 1e-15);
  // All correct, nothing missing: 1; nothing estimated: 0; a missing confidence: unavailable.
  EXPECT_DOUBLE_EQ(confidence_auc({3, 2, 1}, {true, true, true}, 0), 1.0);
  EXPECT_EQ(confidence_auc({}, {}, 4), 0.0);
  EXPECT_TRUE(std::isnan(confidence_auc({0.5, NAN}, {true, true}, 0)));
}

TEST(FieldMetrics, PoseAucIsTheHandWorkedTrapezoid) {
  // Errors 1, 3 and a failure: recall 1/3 at 1, 2/3 at 3; over [0, 5]:
  // 1/2 * 1/3 * 1 + 1/2 * (1/3 + 2/3) * 2 + 2/3 * 2 = 2.5, divided by 5.
  const std::vector<double> aucs =
      pose_auc({3.0, std::numeric_limits<double>::infinity(), 1.0}, {5.0, 2.0});
  EXPECT_NEAR(aucs[0], 0.5, 1e-15);
  // Over [0, 2]: 1/6 + 1/3 * 1 = 0.5, divided by 2.
  EXPECT_NEAR(aucs[1], 0.25, 1e-15);
  EXPECT_EQ(pose_auc({0.0, 0.0}, {5.0})[0], 1.0);
  EXPECT_TRUE(std::isnan(pose_auc({}, {5.0})[0]));
}

TEST(FieldMetrics, PoseAucAccumulatorKeepsOnlyTheErrorsThatEnterAnArea) {
  // Hand-worked as above at kPoseAucThresholds, with NaNs (no true direction) left out and
  // errors of 20 degrees and more (as failures) only counted: errors 1, 3, 25, inf and two NaN,
  // so recall 1/4 at 1 and 2/4 at 3.
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  const std::vector<double> errors = {3.0, nan, 25.0, inf, 1.0, nan};
  PoseAucAccumulator sums;
  for (const double e : errors) sums.add(e);
  const PoseAuc a = sums.result();
  EXPECT_EQ(a.excluded, 2u);
  // Over [0, 5]: 1/2 * 1/4 * 1 + 1/2 * (1/4 + 2/4) * 2 + 2/4 * 2 = 1.875, divided by 5.
  EXPECT_NEAR(a.at_5deg, 0.375, 1e-15);
  // Over [0, 20]: 0.125 + 0.75 + 2/4 * 17 = 9.375, divided by 20.
  EXPECT_NEAR(a.at_20deg, 9.375 / 20, 1e-15);
  const PoseAuc listed = pose_auc_of(errors);
  EXPECT_EQ(listed.at_10deg, a.at_10deg);
  EXPECT_TRUE(std::isnan(PoseAucAccumulator().result().at_5deg));
}

TEST(FieldMetrics, MapFreeAccumulatorDropsTheAucsAtTheFirstQueryWithoutConfidence) {
  MapFreeAccumulator sums(1);
  FieldQuery q;
  q.estimated = true;
  q.e_t = 0.1;
  q.e_r = 1.0;
  q.vcre = 10.0;
  q.confidence = 2.0;
  sums.add(q);
  sums.add_missing(1);
  const MapFreeMetrics with = sums.metrics();
  EXPECT_EQ(with.queries, 2u);
  // One correct query at the top of the ranking, one missing: recall 1/2 at precision 1.
  EXPECT_DOUBLE_EQ(with.auc_25cm_5deg, 0.5);
  q.confidence = NAN;
  sums.add(q);
  q.confidence = 3.0;
  sums.add(q);
  const MapFreeMetrics without = sums.metrics();
  EXPECT_TRUE(std::isnan(without.auc_25cm_5deg));
  EXPECT_TRUE(std::isnan(without.auc_vcre_90px));
  EXPECT_DOUBLE_EQ(without.precision_25cm_5deg, 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(without.frames_estimated, 3.0 / 4.0);
  q.scene = 1;
  EXPECT_THROW(sums.add(q), InputError);
}

TEST(FieldMetrics, VirtualPointsAreTheBenchmarksGrid) {
  const std::vector<Eigen::Vector3d>& points = mapfree_virtual_points();
  ASSERT_EQ(points.size(), 196u);
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_NEAR(lo.x(), -0.9, 1e-12);
  EXPECT_NEAR(hi.x(), 0.9, 1e-12);
  EXPECT_NEAR(lo.y(), -0.45, 1e-12);
  EXPECT_NEAR(hi.y(), 0.45, 1e-12);
  EXPECT_NEAR(lo.z(), 1.8, 1e-12);
  EXPECT_NEAR(hi.z(), 3.6, 1e-12);
}

TEST(FieldMetrics, VcreOfASidewaysShiftIsFocalTimesShiftOverDepth) {
  // A camera so wide that nothing is clipped; the estimate is the true camera moved d along
  // its own x axis: every point moves by fx d / z pixels along u.
  const Camera camera{500, 500, 5000, 5000, 10000, 10000};
  const Rigid3 truth(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(1, -2, 0.5));
  const double d = 0.1;
  const Rigid3 estimate = truth * Rigid3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(d, 0, 0));
  double expected = 0.0;
  for (int k = 0; k < 7; ++k) expected += camera.fx * d / (1.8 + 0.3 * k);
  expected /= 7.0;
  EXPECT_NEAR(vcre_px(truth, estimate, camera), expected, 1e-9);
  EXPECT_NEAR(vcre_px(truth, truth, camera), 0.0, 1e-12);
}

TEST(FieldMetrics, UnknownMetricNamesAreErrorsNamingTheValidOnes) {
  try {
    mapfree_value(MapFreeMetrics(), "precision_25cm");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("precision_25cm_5deg"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pose_auc_value(PoseAuc(), "pose_auc_30deg"), InputError);
}

// ---- the numpy cross-check ----------------------------------------------------------------

json quaternion_json(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
json vector_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

Rigid3 noisy(const Rigid3& pose, double rotation_deg, double translation_m, std::mt19937_64& rng) {
  std::normal_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
  const Eigen::Vector3d shift = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
  return Rigid3(
      pose.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(rotation_deg * M_PI / 180.0, axis)),
      pose.translation + translation_m * shift);
}

struct MapFreeCase {
  std::string name;
  int scenes = 1;
  std::vector<FieldQuery> cpp;  // what rpr computes from
  json python = json::array();
};

// Queries of `scenes` scenes; `estimated(i)` and `confidence(i)` pick which are estimated and
// their confidences (NaN: none); errors spread from tiny to gross (points behind the camera).
MapFreeCase make_case(const std::string& name, int scenes, size_t n,
                      const std::function<bool(size_t)>& estimated,
                      const std::function<double(size_t)>& confidence, std::mt19937_64& rng) {
  MapFreeCase c;
  c.name = name;
  c.scenes = scenes;
  std::uniform_real_distribution<double> rot(0.2, 12.0), trans(0.02, 0.6), pick(0.0, 1.0);
  const Camera camera = Camera::seven_scenes_color();
  for (size_t i = 0; i < n; ++i) {
    const int scene = static_cast<int>(i % static_cast<size_t>(scenes));
    const Rigid3 truth = test::random_pose(3.0);  // world_from_cam
    const bool gross = pick(rng) < 0.15;
    const Rigid3 estimate = noisy(truth, gross ? 120.0 : rot(rng), gross ? 2.0 : trans(rng), rng);
    json q = {{"scene", scene},
              {"estimated", estimated(i)},
              {"true_q_c2w", quaternion_json(truth.rotation)},
              {"true_c", vector_json(truth.translation)},
              {"K", {camera.fx, camera.fy, camera.cx, camera.cy, camera.width, camera.height}}};
    const Rigid3 cam_from_world = estimate.inverse();
    q["est_q_w2c"] = quaternion_json(cam_from_world.rotation);
    q["est_t_w2c"] = vector_json(cam_from_world.translation);
    const double conf = confidence(i);
    q["confidence"] = std::isnan(conf) ? json(nullptr) : json(conf);
    c.python.push_back(q);
    const Rigid3 read_back = cam_from_world.inverse();
    c.cpp.push_back(field_query(truth, estimated(i) ? &read_back : nullptr, &camera, conf, scene));
  }
  return c;
}

void expect_near_json(double value, const json& expected, const std::string& what) {
  if (expected.is_null()) {
    EXPECT_TRUE(std::isnan(value)) << what << ": " << value << ", expected unavailable";
  } else {
    EXPECT_NEAR(value, expected.get<double>(), kTolerance) << what;
  }
}

TEST(FieldMetrics, MapFreeAndPoseAucEqualTheNumpyReference) {
  if (!test::python_with_numpy()) GTEST_SKIP() << "/usr/bin/python3 with numpy is not available";
  std::mt19937_64 rng(32);
  const auto tie_confidence = [&](size_t i) { return std::round(((i * 37) % 11) * 0.1 * 10) / 10; };
  std::vector<MapFreeCase> cases;
  // Three scenes, the third without any estimate; confidences with many ties; some missing.
  cases.push_back(make_case(
      "ties_and_a_missing_scene", 3, 60, [](size_t i) { return i % 3 != 2 && i % 7 != 0; },
      tie_confidence, rng));
  cases.push_back(make_case(
      "all_failing", 2, 12, [](size_t) { return false; }, [](size_t) { return 0.5; }, rng));
  cases.push_back(make_case(
      "no_confidence", 1, 25, [](size_t i) { return i % 5 != 0; }, [](size_t) { return NAN; },
      rng));
  cases.push_back(make_case(
      "all_tied", 1, 20, [](size_t) { return true; }, [](size_t) { return 1.0; }, rng));

  // Pose AUC: relative pairs with errors from 0.3 to 30 degrees, failures and a pair without a
  // true direction.
  std::vector<double> errors;
  json pairs = json::array();
  std::uniform_real_distribution<double> angle(0.3, 30.0);
  constexpr double kEpsilon = 1e-6;
  for (size_t i = 0; i < 80; ++i) {
    const Rigid3 truth = i == 5 ? Rigid3(test::random_pose(1.0).rotation, Eigen::Vector3d::Zero())
                                : test::random_pose(1.0);
    const Rigid3 estimate = noisy(truth, angle(rng) * 0.5, angle(rng) * 0.01, rng);
    const bool missing = i % 9 == 4;
    pairs.push_back({{"t_true", vector_json(truth.translation)},
                     {"q_true", quaternion_json(truth.rotation)},
                     {"t_est", vector_json(estimate.translation)},
                     {"q_est", quaternion_json(estimate.rotation)},
                     {"missing", missing}});
    const double e = pose_auc_error_deg(truth, estimate, kEpsilon);
    errors.push_back(missing && !std::isnan(e) ? std::numeric_limits<double>::infinity() : e);
  }
  json input = {{"mapfree", json::array()},
                {"pose_auc", {{{"name", "pairs"}, {"epsilon", kEpsilon}, {"pairs", pairs}}}}};
  for (const MapFreeCase& c : cases) {
    input["mapfree"].push_back({{"name", c.name}, {"scenes", c.scenes}, {"queries", c.python}});
  }
  const json reference = test::field_metrics_reference(input);
  ASSERT_TRUE(reference.is_object());

  for (const MapFreeCase& c : cases) {
    const MapFreeMetrics m = mapfree_metrics(c.cpp, c.scenes);
    const json& expected = reference["mapfree"][c.name];
    for (const FieldMetricDefinition& d : mapfree_definitions()) {
      expect_near_json(mapfree_value(m, d.key), expected[d.key], c.name + " " + d.key);
    }
  }
  const MapFreeMetrics ties = mapfree_metrics(cases[0].cpp, 3);
  EXPECT_GT(ties.auc_25cm_5deg, 0.0);
  EXPECT_LT(ties.precision_25cm_5deg, 1.0);
  const MapFreeMetrics failing = mapfree_metrics(cases[1].cpp, 2);
  EXPECT_EQ(failing.precision_25cm_5deg, 0.0);
  EXPECT_EQ(failing.auc_vcre_90px, 0.0);
  EXPECT_EQ(failing.frames_estimated, 0.0);
  EXPECT_TRUE(std::isnan(failing.avg_median_t));
  EXPECT_TRUE(std::isnan(mapfree_metrics(cases[2].cpp, 1).auc_25cm_5deg));

  const PoseAuc auc = pose_auc_of(errors);
  EXPECT_EQ(auc.excluded, 1u);
  const json& expected = reference["pose_auc"]["pairs"];
  EXPECT_NEAR(auc.at_5deg, expected[0].get<double>(), kTolerance);
  EXPECT_NEAR(auc.at_10deg, expected[1].get<double>(), kTolerance);
  EXPECT_NEAR(auc.at_20deg, expected[2].get<double>(), kTolerance);
  EXPECT_GT(auc.at_20deg, auc.at_5deg);
}

}  // namespace
}  // namespace rpr
