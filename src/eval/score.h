#pragma once
// `rpr score`: the overlap-aware protocol for any method's predictions (SPEC section 6, "Other
// methods' predictions"). Torch-free: names of a pose file (eval/pose_file.h) are resolved to
// dataset frames, relative predictions are joined to the ground-truth test x train pairs (then
// the sweep of rpr eval runs on them), and absolute predictions are scored per query against the
// query's overlap with the map (the train split).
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

#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "data/dataset.h"
#include "data/pair_file.h"
#include "eval/pose_file.h"
#include "eval/predictions.h"
#include "geometry/frustum.h"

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

// A relative prediction resolved to (train anchor, test query), as anchor_from_query.
struct RelativePrediction {
  uint32_t anchor = 0;
  uint32_t query = 0;
  Rigid3 anchor_from_query;
  std::string where;
};

struct ResolvedPredictions {
  std::vector<RelativePrediction> relative;         // relative files
  std::vector<std::pair<size_t, Rigid3>> absolute;  // absolute files: (test query, cam_from_world)
  std::vector<std::string> invalid;                 // "file:line: why" (skip_invalid)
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
// predictions of pairs below it (`outside`: scored by no threshold).
struct RelativeJoin {
  std::vector<PairPrediction> predictions;
  std::vector<PairRecord> missing;
  size_t outside = 0;
  double median_t = NAN, median_r = NAN;                    // of the predictions as given
  double inverted_median_t = NAN, inverted_median_r = NAN;  // of their inverses
};
RelativeJoin join_relative(const PairSet& truth, const std::vector<RelativePrediction>& predicted,
                           const NaivePrediction& naive);

// Absolute scoring (see the header comment).
struct AbsoluteQuery {
  size_t query = 0;        // index into the query (test) frames
  double overlap = 0.0;    // highest overlap with a map frame
  size_t closest_map = 0;  // that map frame
  bool predicted = false;
  Rigid3 truth;     // world_from_cam
  Rigid3 estimate;  // world_from_cam (identity when not predicted)
  Rigid3 naive;     // world_from_cam
  Rigid3 closest;   // world_from_cam of closest_map
};

struct AbsoluteMetrics {
  size_t queries = 0;
  double median_t = NAN, mean_t = NAN, median_r = NAN, mean_r = NAN;
  std::vector<double> within;  // per AbsoluteScoreOptions::within
  double mase_t = NAN, mase_r = NAN;
};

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

struct AbsoluteScore {
  std::vector<AbsoluteQuery> queries;  // one per test frame
  std::vector<AbsoluteRow> rows;       // threshold 0 (all queries), then options.thresholds
  // AUC (trapezoid over options.thresholds) of median_t, median_r, mase_t, mase_r, for model,
  // naive and closest_map_frame: auc[metric][entry].
  std::vector<std::string> auc_metrics = {"median_t", "median_r", "mase_t", "mase_r"};
  std::vector<std::vector<double>> auc;   // [metric][0 model, 1 naive, 2 closest_map_frame]
  double median_t = NAN, median_r = NAN;  // of the predictions as given
  double inverted_median_t = NAN, inverted_median_r = NAN;  // read as camera-to-world
};

// Each query's highest overlap score(map frame, query) (culled as pair mining culls).
std::vector<std::pair<double, size_t>> best_map_overlap(const std::vector<Frame>& map,
                                                        const std::vector<Frame>& queries,
                                                        const OverlapOptions& overlap, int threads);

AbsoluteScore score_absolute(const std::vector<std::pair<size_t, Rigid3>>& predicted,
                             const std::vector<Frame>& map, const std::vector<Frame>& queries,
                             const OverlapOptions& overlap, const AbsoluteScoreOptions& options);

// The metrics of one entry over per-query errors (+inf for failures) against the naive errors.
AbsoluteMetrics absolute_metrics(const std::vector<double>& e_t, const std::vector<double>& e_r,
                                 const std::vector<double>& naive_t,
                                 const std::vector<double>& naive_r,
                                 const std::vector<std::pair<double, double>>& within);

// True when the other convention fits far better: a median error drops more than 5x.
bool other_convention_fits_better(double median_t, double median_r, double inverted_median_t,
                                  double inverted_median_r);

}  // namespace rpr
