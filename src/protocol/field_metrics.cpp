#include "protocol/field_metrics.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>

#include "metrics/metrics.h"
#include "util/constants.h"
#include "util/error.h"

namespace rpr {

namespace {

// The benchmark's grid (reprojection.py, get_grid_multipleheight).
constexpr double kGridStep = 0.3;
constexpr int kGridX = 7, kGridY = 4, kGridZ = 7;
constexpr double kGridZOffset = 1.8;

double direction_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / kPi;
}

[[noreturn]] void unknown_key(const std::string& key,
                              const std::vector<FieldMetricDefinition>& defs) {
  std::string valid;
  for (const FieldMetricDefinition& d : defs) valid += (valid.empty() ? "" : ", ") + d.key;
  throw InputError(str_cat("unknown metric '", key, "'; expected one of ", valid));
}

}  // namespace

const std::vector<Eigen::Vector3d>& mapfree_virtual_points() {
  static const std::vector<Eigen::Vector3d> points = [] {
    std::vector<Eigen::Vector3d> out;
    for (int iy = 0; iy < kGridY; ++iy) {
      for (int ix = 0; ix < kGridX; ++ix) {
        for (int iz = 0; iz < kGridZ; ++iz) {
          out.emplace_back((ix - (kGridX - 1) / 2.0) * kGridStep,
                           (iy - (kGridY - 1) / 2.0) * kGridStep, iz * kGridStep + kGridZOffset);
        }
      }
    }
    return out;
  }();
  return points;
}

double vcre_px(const Rigid3& true_world_from_cam, const Rigid3& est_world_from_cam,
               const Camera& camera) {
  // est_cam_from_true_cam maps a point of the true camera into the estimated camera. The grid
  // is laid out by coordinate and the per-point distances go to an array before the (ordered)
  // sum, so that the loop vectorises: rpr score takes the VCRE of every pair of a protocol
  // (millions) for the model and the naive model.
  constexpr size_t kPoints = kGridX * kGridY * kGridZ;
  struct Grid {
    double x[kPoints], y[kPoints], z[kPoints];
  };
  static const Grid grid = [] {
    Grid g{};
    const std::vector<Eigen::Vector3d>& points = mapfree_virtual_points();
    for (size_t i = 0; i < kPoints; ++i) {
      g.x[i] = points[i].x();
      g.y[i] = points[i].y();
      g.z[i] = points[i].z();
    }
    return g;
  }();
  const Rigid3 est_from_true = est_world_from_cam.inverse() * true_world_from_cam;
  const Eigen::Matrix3d r = est_from_true.rotation_matrix();
  const Eigen::Vector3d& t = est_from_true.translation;
  const double r00 = r(0, 0), r01 = r(0, 1), r02 = r(0, 2), r10 = r(1, 0), r11 = r(1, 1),
               r12 = r(1, 2), r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2);
  const double tx = t.x(), ty = t.y(), tz = t.z();
  const double fx = camera.fx, fy = camera.fy, cx = camera.cx, cy = camera.cy;
  const double width = camera.width, height = camera.height;
  // std::clamp's order (lo when below, hi when above, the value otherwise: NaN stays NaN).
  const auto clip = [](double value, double hi) {
    return value < 0.0 ? 0.0 : (hi < value ? hi : value);
  };
  double distance[kPoints];
  for (size_t i = 0; i < kPoints; ++i) {
    const double x = grid.x[i], y = grid.y[i], z = grid.z[i];
    const double mx = r00 * x + r01 * y + r02 * z + tx;
    const double my = r10 * x + r11 * y + r12 * z + ty;
    const double mz = r20 * x + r21 * y + r22 * z + tz;
    const double du = clip(fx * x / z + cx, width) - clip(fx * mx / mz + cx, width);
    const double dv = clip(fy * y / z + cy, height) - clip(fy * my / mz + cy, height);
    distance[i] = std::sqrt(du * du + dv * dv);
  }
  double sum = 0.0;
  for (const double d : distance) sum += d;
  return sum / static_cast<double>(kPoints);
}

double confidence_auc(const std::vector<double>& confidence, const std::vector<bool>& correct,
                      size_t missing) {
  if (confidence.size() != correct.size()) {
    throw InputError(str_cat("confidence_auc: ", confidence.size(), " confidences but ",
                             correct.size(), " outcomes"));
  }
  const size_t n = confidence.size();
  if (n == 0) return 0.0;
  for (const double c : confidence) {
    if (std::isnan(c)) return NAN;
  }
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return confidence[a] > confidence[b]; });
  const double total = static_cast<double>(n + missing);
  double auc = 0.0, previous_recall = 0.0;
  size_t correct_so_far = 0;
  for (size_t k = 0; k < n; ++k) {
    correct_so_far += correct[order[k]] ? 1 : 0;
    const bool group_end = k + 1 == n || confidence[order[k + 1]] != confidence[order[k]];
    if (!group_end) continue;
    const double recall = static_cast<double>(k + 1) / total;
    const double precision = static_cast<double>(correct_so_far) / static_cast<double>(k + 1);
    auc += (recall - previous_recall) * precision;
    previous_recall = recall;
  }
  return auc;
}

MapFreeAccumulator::MapFreeAccumulator(int scenes)
    : scenes_(scenes), t_(scenes), r_(scenes), vcre_(scenes) {}

void MapFreeAccumulator::add(const FieldQuery& q) {
  if (!q.estimated) {
    ++missing_;
    return;
  }
  if (q.scene < 0 || q.scene >= scenes_) {
    throw InputError(str_cat("mapfree_metrics: scene ", q.scene, " outside [0, ", scenes_, ")"));
  }
  vcre_known_ = vcre_known_ && !std::isnan(q.vcre);
  ++estimated_;
  t_[q.scene].push_back(q.e_t);
  r_[q.scene].push_back(q.e_r);
  vcre_[q.scene].push_back(q.vcre);
  const bool good_pose = q.e_t < kMapFreeTranslationThreshold && q.e_r < kMapFreeRotationThreshold;
  const bool good_vcre = q.vcre < kMapFreeVcreThreshold;
  accepted_pose_ += good_pose ? 1 : 0;
  accepted_vcre_ += good_vcre ? 1 : 0;
  if (confidence_known_ && std::isnan(q.confidence)) {  // the AUCs are NaN from now on
    confidence_known_ = false;
    confidence_ = {};
    pose_ok_ = {};
    vcre_ok_ = {};
  }
  if (confidence_known_) {
    confidence_.push_back(q.confidence);
    pose_ok_.push_back(good_pose);
    vcre_ok_.push_back(good_vcre);
  }
}

MapFreeMetrics MapFreeAccumulator::metrics() const {
  MapFreeMetrics m;
  m.queries = estimated_ + missing_;
  m.estimated = estimated_;
  if (m.queries == 0) return m;
  const auto average_median = [](const std::vector<std::vector<double>>& per_scene) {
    std::vector<double> medians;
    for (const std::vector<double>& values : per_scene) {
      if (!values.empty()) medians.push_back(median(values));
    }
    return mean(medians);
  };
  const double total = static_cast<double>(m.queries);
  m.avg_median_t = average_median(t_);
  m.avg_median_r = average_median(r_);
  m.precision_25cm_5deg = static_cast<double>(accepted_pose_) / total;
  m.auc_25cm_5deg = confidence_known_ ? confidence_auc(confidence_, pose_ok_, missing_) : NAN;
  if (vcre_known_) {
    m.median_vcre_px = average_median(vcre_);
    m.precision_vcre_90px = static_cast<double>(accepted_vcre_) / total;
    m.auc_vcre_90px = confidence_known_ ? confidence_auc(confidence_, vcre_ok_, missing_) : NAN;
  }
  m.frames_estimated = static_cast<double>(m.estimated) / total;
  return m;
}

MapFreeMetrics mapfree_metrics(const std::vector<FieldQuery>& queries, int scenes,
                               size_t missing_queries) {
  MapFreeAccumulator sums(scenes);
  for (const FieldQuery& q : queries) sums.add(q);
  sums.add_missing(missing_queries);
  return sums.metrics();
}

namespace {

// The pose AUC at each threshold of `n` errors of which `sorted` (ascending) are the ones below
// the largest threshold.
std::vector<double> pose_auc_sorted(const std::vector<double>& sorted, size_t count,
                                    const std::vector<double>& thresholds_deg) {
  std::vector<double> out;
  const double n = static_cast<double>(count);
  for (const double limit : thresholds_deg) {
    double area = 0.0, e_prev = 0.0, r_prev = 0.0;
    for (size_t k = 0; k < sorted.size() && sorted[k] < limit; ++k) {
      const double recall = static_cast<double>(k + 1) / n;
      area += 0.5 * (r_prev + recall) * (sorted[k] - e_prev);
      e_prev = sorted[k];
      r_prev = recall;
    }
    area += r_prev * (limit - e_prev);
    out.push_back(area / limit);
  }
  return out;
}

}  // namespace

std::vector<double> pose_auc(const std::vector<double>& errors_deg,
                             const std::vector<double>& thresholds_deg) {
  if (errors_deg.empty()) return std::vector<double>(thresholds_deg.size(), NAN);
  if (thresholds_deg.empty()) return {};
  // Only the errors below the largest threshold enter an area: sort just those.
  const double largest = *std::max_element(thresholds_deg.begin(), thresholds_deg.end());
  std::vector<double> sorted;
  for (const double e : errors_deg) {
    if (e < largest) sorted.push_back(e);
  }
  std::sort(sorted.begin(), sorted.end());
  return pose_auc_sorted(sorted, errors_deg.size(), thresholds_deg);
}

double pose_auc_error_deg(const Rigid3& truth, const Rigid3& estimate, double epsilon) {
  const Eigen::Vector3d& t = truth.translation;
  if (!(t.norm() >= epsilon)) return NAN;
  const Eigen::Vector3d& t_est = estimate.translation;
  const double angle_t = t_est.norm() >= epsilon ? direction_angle_deg(t, t_est) : 180.0;
  return std::max(angle_t, rotation_error_deg(truth, estimate));
}

FieldQuery field_query(const Rigid3& truth, const Rigid3* estimate, const Camera* camera,
                       double confidence, int scene) {
  FieldQuery q;
  q.scene = scene;
  if (!estimate) return q;
  q.estimated = true;
  q.e_t = translation_error(truth, *estimate);
  q.e_r = rotation_error_deg(truth, *estimate);
  q.vcre = camera ? vcre_px(truth, *estimate, *camera) : NAN;
  q.confidence = confidence;
  return q;
}

static_assert(kPoseAucThresholds[0] < kPoseAucThresholds[1] &&
                  kPoseAucThresholds[1] < kPoseAucThresholds[2],
              "PoseAucAccumulator keeps the errors below the last threshold");

void PoseAucAccumulator::add(double error_deg) {
  if (std::isnan(error_deg)) {
    ++excluded_;
    return;
  }
  ++count_;
  if (error_deg < kPoseAucThresholds[std::size(kPoseAucThresholds) - 1]) {
    below_.push_back(error_deg);
  }
}

PoseAuc PoseAucAccumulator::result() const {
  PoseAuc out;
  out.excluded = excluded_;
  if (count_ == 0) return out;
  std::vector<double> sorted = below_;
  std::sort(sorted.begin(), sorted.end());
  const std::vector<double> aucs = pose_auc_sorted(
      sorted, count_, {std::begin(kPoseAucThresholds), std::end(kPoseAucThresholds)});
  out.at_5deg = aucs[0];
  out.at_10deg = aucs[1];
  out.at_20deg = aucs[2];
  return out;
}

PoseAuc pose_auc_of(const std::vector<double>& errors_deg) {
  PoseAucAccumulator sums;
  for (const double e : errors_deg) sums.add(e);
  return sums.result();
}

const std::vector<FieldMetricDefinition>& mapfree_definitions() {
  static const std::vector<FieldMetricDefinition> defs = {
      {"avg_median_t", "map-free average median e_t (estimated queries)", "m", true},
      {"avg_median_r", "map-free average median e_R (estimated queries)", "deg", true},
      {"median_vcre_px", "map-free average median VCRE (estimated queries)", "px", true},
      {"precision_25cm_5deg", "precision (e_t < 25 cm, e_R < 5 deg)", "fraction", false},
      {"precision_vcre_90px", "precision (VCRE < 90 px)", "fraction", false},
      {"auc_25cm_5deg", "AUC over confidence, (25 cm, 5 deg)", "fraction", false},
      {"auc_vcre_90px", "AUC over confidence, VCRE < 90 px", "fraction", false},
      {"frames_estimated", "fraction of frames estimated", "fraction", false},
  };
  return defs;
}

const std::vector<FieldMetricDefinition>& pose_auc_definitions() {
  static const std::vector<FieldMetricDefinition> defs = {
      {"pose_auc_5deg", "pose AUC @ 5 deg", "fraction", false},
      {"pose_auc_10deg", "pose AUC @ 10 deg", "fraction", false},
      {"pose_auc_20deg", "pose AUC @ 20 deg", "fraction", false},
  };
  return defs;
}

double mapfree_value(const MapFreeMetrics& m, const std::string& key) {
  if (key == "avg_median_t") return m.avg_median_t;
  if (key == "avg_median_r") return m.avg_median_r;
  if (key == "median_vcre_px") return m.median_vcre_px;
  if (key == "precision_25cm_5deg") return m.precision_25cm_5deg;
  if (key == "precision_vcre_90px") return m.precision_vcre_90px;
  if (key == "auc_25cm_5deg") return m.auc_25cm_5deg;
  if (key == "auc_vcre_90px") return m.auc_vcre_90px;
  if (key == "frames_estimated") return m.frames_estimated;
  unknown_key(key, mapfree_definitions());
}

double pose_auc_value(const PoseAuc& a, const std::string& key) {
  if (key == "pose_auc_5deg") return a.at_5deg;
  if (key == "pose_auc_10deg") return a.at_10deg;
  if (key == "pose_auc_20deg") return a.at_20deg;
  unknown_key(key, pose_auc_definitions());
}

}  // namespace rpr
