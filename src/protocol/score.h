#pragma once
// `rpr score`: the overlap-aware protocol for any method's predictions (SPEC section 6, "Other
// methods' predictions"). Torch-free: names of a pose file (data/pose_file.h) are resolved to
// dataset frames, relative predictions are joined to the ground-truth test x train pairs (then
// the sweep of rpr eval runs on them), and absolute predictions are scored per query against the
// query's overlap with the map (the train split).
//
// Relative scoring, for each threshold tau of the sweep, over the ground-truth pairs of the
// protocol with overlap >= tau: the evaluation pairs of rpr eval (eval.pairs, or every test x
// train pair with overlap >= the lowest threshold). Rows:
//   model:           every such pair; a pair without a prediction is a failure, e_t = e_R = +inf
//                    (as a missing absolute query): it is within no threshold, it raises the
//                    median, and the mean, MAPE, MASE and MAPSE of a threshold with a missing
//                    pair are +inf (written empty / null, "inf (failures)" in the report).
//                    So a method that predicts only the easy pairs cannot look better: the
//                    pairs it leaves out count against it where they lie.
//   model_predicted: only the predicted pairs: exactly rpr eval's sweep on them (the `model`
//                    rows before missing pairs were failures).
//   naive:           the naive model on every pair.
// Predicted pairs that are not protocol pairs (below the lowest threshold, or outside
// eval.pairs) are counted (`outside`) and scored by no row. To score a method on a subset by
// design, give eval.pairs the pair file of that subset (rpr pairs writes one).
//
// Translation error mode (TranslationMode): metric, e_t = ||t - t_hat||_2 in metres; or direction,
// for methods without metric scale, e_t = angle(t, t_hat) = atan2(|t x t_hat|, t . t_hat) in
// degrees (so any positive scaling of t scores 0, the negation 180). In direction mode:
//   - a pair whose true |t| < MetricOptions::epsilon has no direction: left out of every
//     translation metric and counted (translation.excluded, as MAPE leaves small |t| out);
//   - a prediction with |t_hat| < epsilon gives no direction: it scores 180 deg (the largest
//     angle, so leaving the direction out never beats giving one), counted as zero_predictions;
//   - the "within" fractions use (d deg, d deg) for every distinct degree value d of
//     MetricOptions::thresholds (direction_within), t angle and R angle both <= d;
//   - MASE t (L1 = L2 for a scalar) = sum angle(t_i, t_hat_i) / sum angle(t_i, t_bar), t_bar
//     the naive prediction (its direction t_bar / |t_bar|); NaN when |t_bar| < epsilon;
//   - MAPE t and MAPSE t have no meaning for angles: NaN (written empty / null);
//   - rotation metrics and the subspace diameter (metres, of the true translations) unchanged.
// Absolute files are refused in direction mode (check_translation_mode): a camera centre
// alone has no direction; a scale-free method's poses are relative to the map frame it used,
// so they are scored as a relative file of (that map frame, query) pairs.
//
// Absolute scoring, for each threshold tau (tau = 0: every query), over the queries whose
// overlap (the highest frustum overlap score(map frame, query) over the map) is >= tau:
//   e_t = |c_true - c_est| (camera centres, metres), e_R = angle of R_true^T R_est (degrees);
//   median, mean, the fraction within each (metres, degrees) pair, and
//   MASE t = sum e_t(model) / sum e_t(naive), MASE R = sum e_R(model) / sum e_R(naive),
// for: model (missing predictions count as failures, e = +inf), model_predicted (only the
// queries with a prediction), naive (the mean map pose: mean centre, chordal mean rotation)
// and closest_map_frame (the pose of the map frame that overlaps the query most; the nearest
// map camera centre when none overlaps).
//
// Every entry of both kinds also gets the field's own metrics (protocol/field_metrics.h): the
// map-free benchmark's set (MapFreeMetrics, with the confidences of the file's optional last
// column; missing predictions count as the benchmark counts them) and, for relative files, the
// pose AUC at 5 / 10 / 20 degrees. In direction mode the map-free set needs metric
// translations and is NaN (unavailable); the pose AUC is the same in both modes.

#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "data/dataset.h"
#include "data/pair_file.h"
#include "data/pose_file.h"
#include "eval/predictions.h"
#include "geometry/frustum.h"
#include "metrics/sweep.h"
#include "protocol/field_metrics.h"

namespace rpr {

// Finds a dataset frame by name: exactly, or by a unique path suffix in either direction on
// '/' boundaries ("chess/seq-03/frame-000000.color.png" and "seq-03/frame-000000.color.png"
// match). Keys of a frame: its name, the name with the 7-Scenes colour suffix (".color.png")
// when the name has no extension, and its image path relative to the dataset root.
class FrameNameIndex {
 public:
  FrameNameIndex(const std::vector<Frame>& frames, const std::string& root);
  // The frame's index; nullopt when no frame matches; throws InputError at `where` naming
  // the candidates when several frames match.
  std::optional<size_t> find(const std::string& name, const std::string& where) const;

 private:
  struct Key {
    std::vector<std::string> components;
    size_t frame;
  };
  std::vector<std::string> names_;
  std::unordered_map<std::string, std::vector<Key>> by_last_;  // keyed by the last component
};

enum class RelativeConvention { kAnchorFromQuery, kQueryFromAnchor };
// "anchor_from_query" / "query_from_anchor"; throws ConfigError otherwise.
RelativeConvention parse_relative_convention(const std::string& text);
std::string to_string(RelativeConvention convention);

// A frame index as the uint32 of pair and prediction files; throws InputError naming `what`
// when it does not fit (more than 2^32 - 1 frames).
uint32_t frame_index_u32(size_t index, const std::string& what);

// A relative prediction resolved to (train anchor, test query), as anchor_from_query.
struct RelativePrediction {
  uint32_t anchor = 0;
  uint32_t query = 0;
  Rigid3 anchor_from_query;
  double confidence = NAN;  // the optional last column; NaN when absent
};

// An absolute prediction resolved to a test query.
struct AbsolutePrediction {
  size_t query = 0;  // index into the query (test) frames
  Rigid3 cam_from_world;
  double confidence = NAN;  // the optional last column; NaN when absent
};

struct ResolvedPredictions {
  std::vector<RelativePrediction> relative;  // relative files
  std::vector<AbsolutePrediction> absolute;  // absolute files
  std::vector<std::string> invalid;          // "file:line: why" (skip_invalid)
};

// Resolves every entry: names (an error: no frame, several frames, a frame of the other split
// than expected: anchors in `map` (train), queries in `queries` (test)), duplicates (the same
// pair or query twice: an error naming both lines). With skip_invalid the bad entries are
// listed in `invalid` (with the file's own invalid lines) instead.
ResolvedPredictions resolve_predictions(const PoseFile& file, const std::vector<Frame>& map,
                                        const std::vector<Frame>& queries, const std::string& root,
                                        RelativeConvention convention, bool skip_invalid);

// The ground-truth pairs (test x train, with their overlap and label) joined with relative
// predictions: the PairPredictions of the predicted pairs with overlap >= the lowest
// threshold (naive = `naive` for each), the pairs without a prediction (`missing`), and the
// predictions of pairs below it (`outside`: scored by no threshold). score_relative scores the
// missing pairs as failures in the rows `model`.
struct RelativeJoin {
  std::vector<PairPrediction> predictions;
  std::vector<double> confidence;  // of each prediction (NaN: none given)
  std::vector<PairRecord> missing;
  // The intrinsics of each query (test) frame, by query index, for the VCRE; empty: the VCRE
  // metrics are NaN (unavailable). join_relative leaves it empty; the caller fills it.
  std::vector<Camera> query_cameras;
  size_t outside = 0;
  double median_t = NAN, median_r = NAN;                    // of the predictions as given
  double inverted_median_t = NAN, inverted_median_r = NAN;  // of their inverses
};
RelativeJoin join_relative(const PairSet& truth, const std::vector<RelativePrediction>& predicted,
                           const NaivePrediction& naive);

enum class TranslationMode {
  kMetric,     // "metric": ||t - t_hat||_2, metres
  kDirection,  // "direction": the angle between t and t_hat, degrees
};
// "metric" / "direction"; throws ConfigError otherwise.
TranslationMode parse_translation_mode(const std::string& text);
std::string to_string(TranslationMode mode);
// "m" / "deg".
std::string translation_unit(TranslationMode mode);

// Throws InputError naming `file` when `mode` cannot score a file of `format` (direction mode
// and an absolute file).
void check_translation_mode(TranslationMode mode, PoseFileFormat format, const std::string& file);

// The angle between a and b in degrees, atan2(|a x b|, a . b), in [0, 180]; NaN when either
// norm is below `epsilon`.
double direction_error_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double epsilon);

// The (degrees, degrees) "within" thresholds of direction mode: (d, d) for every distinct degree
// value d of `thresholds` (metres, degrees), ascending.
std::vector<std::pair<double, double>> direction_within(
    const std::vector<std::pair<double, double>>& thresholds);

struct RelativeScoreOptions {
  SweepOptions sweep;  // thresholds, metric options (within, epsilon), MASE reference
  TranslationMode translation = TranslationMode::kMetric;
  int threads = 0;  // 0 = all cores
};

// One threshold of the relative sweep (see the header comment).
struct RelativeRow {
  double threshold = 0.0;
  size_t pairs = 0;                     // ground-truth pairs with overlap >= threshold
  size_t predicted = 0;                 // of them with a prediction
  double subspace_diameter = NAN;       // of their true translations (metres)
  NaivePrediction reference;            // t_bar of model and naive (MaseReference over every pair)
  NaivePrediction reference_predicted;  // t_bar of model_predicted (over the predicted pairs)
  MetricReport model, model_predicted, naive;
  size_t zero_predictions = 0;  // direction mode: predicted pairs with |t_hat| < epsilon
  // The field's metrics of the same entries (see the header comment).
  MapFreeMetrics model_mapfree, model_predicted_mapfree, naive_mapfree;
  PoseAuc model_pose_auc, model_predicted_pose_auc, naive_pose_auc;
};

// AUC (trapezoid over the thresholds) of one metric; +inf when the metric is +inf (failures)
// at a threshold with pairs; NaN with fewer than two thresholds with a value.
struct RelativeAuc {
  std::string key;
  double model = NAN, model_predicted = NAN, naive = NAN;
  int points = 0;  // thresholds with pairs
};

struct RelativeScore {
  TranslationMode translation = TranslationMode::kMetric;
  std::vector<RelativeRow> rows;  // one per threshold
  std::vector<RelativeAuc> auc;   // one per relative_metric_definitions entry, then one per
                                  // mapfree_definitions and pose_auc_definitions entry
};

// The metric definitions of a relative score: rpr eval's (metrics/sweep.h) in metric mode; in
// direction mode median_t_deg / mean_t_deg (degrees) for median_t / mean_t, the
// within_<d>deg_<d>deg fractions of direction_within, and the t labels saying "angle".
std::vector<MetricDefinition> relative_metric_definitions(const MetricOptions& metrics,
                                                          TranslationMode mode);

// Scores the join (its predictions and missing pairs) per threshold against `naive`.
RelativeScore score_relative(const RelativeJoin& join, const NaivePrediction& naive,
                             const RelativeScoreOptions& options);

// Absolute scoring (see the header comment).
struct AbsoluteQuery {
  size_t query = 0;        // index into the query (test) frames
  double overlap = 0.0;    // highest overlap with a map frame
  size_t closest_map = 0;  // that map frame
  bool predicted = false;
  double confidence = NAN;  // of the prediction (NaN: none given)
  Rigid3 truth;             // world_from_cam
  Rigid3 estimate;          // world_from_cam (identity when not predicted)
  Rigid3 naive;             // world_from_cam
  Rigid3 closest;           // world_from_cam of closest_map
};

struct AbsoluteMetrics {
  size_t queries = 0;
  double median_t = NAN, mean_t = NAN, median_r = NAN, mean_r = NAN;
  std::vector<double> within;  // per AbsoluteScoreOptions::within
  double mase_t = NAN, mase_r = NAN;
  MapFreeMetrics mapfree;  // the map-free benchmark's metrics of the same queries
};

// The keys of AbsoluteMetrics' scalar metrics that have an AUC over the thresholds, in order:
// median_t, median_r, mase_t, mase_r, then mapfree_definitions()' keys.
const std::vector<std::string>& absolute_auc_metrics();
// A scalar metric of AbsoluteMetrics by key (one of absolute_auc_metrics() or mean_t, mean_r);
// throws InputError naming the valid keys for any other.
double absolute_metric_value(const AbsoluteMetrics& m, const std::string& key);

struct AbsoluteRow {
  double threshold = 0.0;
  size_t queries = 0;    // queries with overlap >= threshold
  size_t predicted = 0;  // of them with a prediction
  AbsoluteMetrics model, model_predicted, naive, closest_map_frame;
};

struct AbsoluteScoreOptions {
  std::vector<double> thresholds = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  // (metres, degrees) for the "within" fractions.
  std::vector<std::pair<double, double>> within = {{0.01, 1}, {0.02, 2}, {0.03, 3}, {0.05, 5},
                                                   {0.25, 2}, {0.25, 5}, {0.5, 5},  {5, 10}};
  int threads = 0;  // 0 = all cores
};

// The AUC of one metric for the three entries that have one.
struct AbsoluteAuc {
  std::string key;  // an absolute_auc_metrics() key
  double model = NAN, naive = NAN, closest_map_frame = NAN;
};

struct AbsoluteScore {
  std::vector<AbsoluteQuery> queries;  // one per test frame
  std::vector<AbsoluteRow> rows;       // threshold 0 (all queries), then options.thresholds
  // AUC (trapezoid over options.thresholds) of each absolute_auc_metrics() key, in that order.
  std::vector<AbsoluteAuc> auc;
  double median_t = NAN, median_r = NAN;                    // of the predictions as given
  double inverted_median_t = NAN, inverted_median_r = NAN;  // read as camera-to-world
};

// Each query's highest overlap score(map frame, query) (culled as pair mining culls), and the
// map frame that has it. Throws InputError when the map or the queries are empty.
std::vector<std::pair<double, size_t>> best_map_overlap(const std::vector<Frame>& map,
                                                        const std::vector<Frame>& queries,
                                                        const OverlapOptions& overlap, int threads);

AbsoluteScore score_absolute(const std::vector<AbsolutePrediction>& predicted,
                             const std::vector<Frame>& map, const std::vector<Frame>& queries,
                             const OverlapOptions& overlap, const AbsoluteScoreOptions& options);
// The same with each query's best map overlap given (best_map_overlap's result, one per query).
AbsoluteScore score_absolute(const std::vector<AbsolutePrediction>& predicted,
                             const std::vector<Frame>& map, const std::vector<Frame>& queries,
                             const std::vector<std::pair<double, size_t>>& best,
                             const AbsoluteScoreOptions& options);

// The metrics of one entry over per-query errors (+inf for failures) against the naive errors.
AbsoluteMetrics absolute_metrics(const std::vector<double>& e_t, const std::vector<double>& e_r,
                                 const std::vector<double>& naive_t,
                                 const std::vector<double>& naive_r,
                                 const std::vector<std::pair<double, double>>& within);

// True when the other convention fits far better: a median error drops more than 5x.
bool other_convention_fits_better(double median_t, double median_r, double inverted_median_t,
                                  double inverted_median_r);

}  // namespace rpr
