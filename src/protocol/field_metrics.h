#pragma once
// The field's own metrics (issue 32), computed as their public definitions compute them, for
// `rpr score` per overlap threshold (protocol/score.h). Torch-free. docs/field_metrics.md says
// which question each answers.
//
// Map-free benchmark (Arnold et al., ECCV 2022; nianticlabs/map-free-reloc, benchmark/mapfree.py,
// metrics.py, reprojection.py, utils.py), per query (or per pair: the anchor's frame is the map):
//   e_t  = |c_true - c_est|, camera centres in metres (the benchmark's trans_err);
//   e_R  = the angle of R_true^T R_est in degrees (its rot_err, computed there as
//          2 asin |vec(q_est q_true^-1)|; here in the stable atan2 form, the same angle);
//   VCRE = the mean over the 196 virtual points X of |pi(K X) - pi(K est^-1 true X)| in pixels,
//          X on the benchmark's grid in the true camera's frame (x = -0.9 ... 0.9, 7 values;
//          y = -0.45 ... 0.45, 4 values; z = 1.8 ... 3.6, 7 values; step 0.3 m), pi the pinhole
//          projection with the query camera's intrinsics, each projected u clipped to [0, width]
//          and v to [0, height] (as the benchmark clips, also for points behind the camera).
// Aggregation over the queries of a set (all queries, or those with overlap >= tau):
//   avg_median_t / avg_median_r / median_vcre_px: the mean over scenes of each scene's median
//     over its estimated queries (a scene without any estimate contributes no median);
//   precision_25cm_5deg: #(e_t < 0.25 and e_R < 5) / (estimated + missing);
//   precision_vcre_90px: #(VCRE < 90) / (estimated + missing);
//   auc_25cm_5deg / auc_vcre_90px: the benchmark's precision_recall average precision: the
//     estimated queries sorted by confidence, highest first; at the last query of each group of
//     equal confidence, recall = accepted so far / (estimated + missing) and precision = correct
//     so far / accepted so far; AP = sum over groups of (recall step) * precision. NaN
//     (unavailable) when an estimated query has no confidence; 0 when nothing is estimated;
//   frames_estimated: estimated / (estimated + missing).
//   Missing queries count as the benchmark counts them: in every denominator, in no median.
//
// Pose AUC (SuperGlue, LoFTR, Reloc3r: `pose_auc` / `error_auc`), for relative pairs: per pair
// e = max(angle(t_true, t_est), e_R) in degrees, the translation angle without the
// essential-matrix fold min(a, 180 - a) (a regressed translation has a sign, as in Reloc3r);
// over the n pairs sorted by e, recall_k = k / n; the AUC at T is the trapezoid integral of
// recall over [0, T] through the points (0, 0), (e_k, recall_k) for e_k < T, and (T, recall of
// the last e_k < T), divided by T. A missing pair has e = +inf (counted in n, below no T). A
// pair whose true |t| < epsilon has no direction and is left out (counted); a prediction with
// |t_est| < epsilon scores a translation angle of 180 deg.

#include <cmath>
#include <string>
#include <vector>

#include "geometry/camera.h"
#include "geometry/rigid3.h"

namespace rpr {

// The benchmark's thresholds (benchmark/config.py).
inline constexpr double kMapFreeTranslationThreshold = 0.25;  // metres
inline constexpr double kMapFreeRotationThreshold = 5.0;      // degrees
inline constexpr double kMapFreeVcreThreshold = 90.0;         // pixels
// The pose AUC thresholds of the relative-pose literature, degrees.
inline constexpr double kPoseAucThresholds[] = {5.0, 10.0, 20.0};

// The 196 virtual points of the benchmark's get_grid_multipleheight, in the camera frame
// (OpenCV: x right, y down, z forward), in its order (numpy's meshgrid(x, y, z) flattened: y
// outermost, then x, then z).
const std::vector<Eigen::Vector3d>& mapfree_virtual_points();

// The VCRE in pixels of an estimate of a camera whose true pose is `true_world_from_cam`
// (any common world frame: for a pair, anchor_from_query), with the camera's intrinsics.
double vcre_px(const Rigid3& true_world_from_cam, const Rigid3& est_world_from_cam,
               const Camera& camera);

// One query (or pair) of a set, as the map-free aggregation sees it.
struct FieldQuery {
  int scene = 0;            // which scene it belongs to (one per rpr score run: 0)
  bool estimated = false;   // false: missing (a failure)
  double e_t = NAN;         // metres
  double e_r = NAN;         // degrees
  double vcre = NAN;        // pixels
  double confidence = NAN;  // NaN: none given
};

struct MapFreeMetrics {
  size_t queries = 0;    // estimated + missing
  size_t estimated = 0;  // with an estimate
  double avg_median_t = NAN, avg_median_r = NAN, median_vcre_px = NAN;
  double precision_25cm_5deg = NAN, precision_vcre_90px = NAN;
  double auc_25cm_5deg = NAN, auc_vcre_90px = NAN;  // NaN: no confidences
  double frames_estimated = NAN;
};

// The map-free metrics of a set of queries (see above); `scenes` is the number of scenes the
// queries may belong to. All NaN for an empty set; the three VCRE metrics are NaN when an
// estimated query has no VCRE (no intrinsics). `missing` more queries without an estimate count
// as if they were in `queries` (so that a caller with millions of failures need not list them).
MapFreeMetrics mapfree_metrics(const std::vector<FieldQuery>& queries, int scenes,
                               size_t missing = 0);

// The same metrics of queries given one at a time (mapfree_metrics is this over its list): each
// estimated query's three errors are kept for the medians, its confidence and outcomes only
// while every estimated query has a confidence (without, the two AUCs are NaN).
class MapFreeAccumulator {
 public:
  explicit MapFreeAccumulator(int scenes);
  void add(const FieldQuery& query);  // throws InputError for a scene outside [0, scenes)
  void add_missing(size_t count) { missing_ += count; }
  MapFreeMetrics metrics() const;

 private:
  int scenes_;
  size_t estimated_ = 0, missing_ = 0;
  std::vector<std::vector<double>> t_, r_, vcre_;  // per scene
  bool vcre_known_ = true, confidence_known_ = true;
  std::vector<double> confidence_;
  std::vector<bool> pose_ok_, vcre_ok_;
  size_t accepted_pose_ = 0, accepted_vcre_ = 0;
};

// The benchmark's average precision over confidence (precision_recall): `confidence` and
// `correct` of the estimated queries, `missing` more queries without an estimate.
double confidence_auc(const std::vector<double>& confidence, const std::vector<bool>& correct,
                      size_t missing);

// The pose AUC (see above) of errors in degrees (+inf: a failure) at each threshold; NaN for
// no errors.
std::vector<double> pose_auc(const std::vector<double>& errors_deg,
                             const std::vector<double>& thresholds_deg);

// max(translation-direction angle, e_R) of one pair (see above); NaN when the true translation
// has no direction (|t_true| < epsilon).
double pose_auc_error_deg(const Rigid3& truth, const Rigid3& estimate, double epsilon);

// The pose AUC at kPoseAucThresholds.
struct PoseAuc {
  double at_5deg = NAN, at_10deg = NAN, at_20deg = NAN;
  size_t excluded = 0;  // pairs without a true direction
};

// The pose AUC of pose_auc_error_deg values (+inf: failures; NaN: no true direction, left out
// and counted in `excluded`).
PoseAuc pose_auc_of(const std::vector<double>& errors_deg);

// The same of errors given one at a time (pose_auc_of is this over its list): only the errors
// below the largest threshold are kept, the others (failures included) are counted.
class PoseAucAccumulator {
 public:
  void add(double error_deg);
  PoseAuc result() const;

 private:
  std::vector<double> below_;  // the errors < the largest threshold
  size_t count_ = 0;           // every error but NaN
  size_t excluded_ = 0;        // NaN
};

// The FieldQuery of one query: e_t, e_R and (with a camera) the VCRE of `estimate` against
// `truth` (both world_from_cam, or both anchor_from_query); not estimated when `estimate` is
// null.
FieldQuery field_query(const Rigid3& truth, const Rigid3* estimate, const Camera* camera,
                       double confidence, int scene = 0);

// A metric of the field's set, with what a report needs: key (the column name), label, unit,
// and its value.
struct FieldMetricDefinition {
  std::string key;    // "precision_25cm_5deg", ...
  std::string label;  // "precision (25 cm, 5 deg)", ...
  std::string unit;   // "m", "deg", "px", "fraction"
  bool lower_is_better = false;
};

// The map-free definitions, in column order: avg_median_t, avg_median_r, median_vcre_px,
// precision_25cm_5deg, precision_vcre_90px, auc_25cm_5deg, auc_vcre_90px, frames_estimated.
const std::vector<FieldMetricDefinition>& mapfree_definitions();
// The pose AUC definitions: pose_auc_5deg, pose_auc_10deg, pose_auc_20deg.
const std::vector<FieldMetricDefinition>& pose_auc_definitions();

// The value of a map-free / pose-AUC metric by key; throws InputError naming the valid keys
// for any other key.
double mapfree_value(const MapFreeMetrics& m, const std::string& key);
double pose_auc_value(const PoseAuc& a, const std::string& key);

}  // namespace rpr
