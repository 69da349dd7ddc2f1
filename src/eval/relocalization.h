#pragma once
// Relocalization maths (SPEC sections 2 and 6), torch-free: composing the absolute pose of a
// query from a retrieved anchor and a regressed relative pose, fusing the poses composed from
// the top-k anchors, and the absolute-error summary.
//
//   world_from_query = world_from_anchor * anchor_from_query
//
// Fusion of k composed poses (a robust average, so that one wrong retrieval does not drag the
// estimate away):
//   median:        the geometric median of the camera centres (Weiszfeld 1937, with the
//                  Vardi-Zhang fix at data points), and the geometric median of the unit
//                  quaternions after flipping each into the hemisphere of their chordal mean,
//                  projected back onto the unit sphere (an L1 average in the chordal metric)
//   trimmed_mean:  keeps the ceil((1 - trim) k) poses whose centres are nearest the geometric
//                  median, then their mean centre and chordal L2 mean rotation (Markley et al.
//                  2007, "Averaging Quaternions": the top eigenvector of sum q q^T)
//   top1:          the pose composed from the best-retrieved anchor

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "data/dataset.h"
#include "eval/retrieval.h"
#include "geometry/frustum.h"
#include "geometry/rigid3.h"

namespace rpr {

enum class FusionMethod { kTop1, kMedian, kTrimmedMean };
// "top1" / "median" / "trimmed_mean"; parse throws ConfigError naming the accepted values.
FusionMethod parse_fusion_method(const std::string& text);
std::string to_string(FusionMethod method);

struct FusionOptions {
  FusionMethod method = FusionMethod::kMedian;  // how the k composed poses are combined
  double trim = 0.25;       // trimmed_mean: fraction of the poses dropped, in [0, 1)
  int iterations = 100;     // Weiszfeld iterations at most, >= 1
  double tolerance = 1e-9;  // Weiszfeld stops when the estimate moves less than this, > 0

  void check() const;  // throws ConfigError naming the field
};

// world_from_anchor * anchor_from_query.
Rigid3 compose_query_pose(const Rigid3& world_from_anchor, const Rigid3& anchor_from_query);

// The geometric median (the point minimising the sum of Euclidean distances) of the columns of
// `points` (dim x n, n >= 1). Throws InputError for an empty set.
Eigen::VectorXd geometric_median(const Eigen::MatrixXd& points, int iterations = 100,
                                 double tolerance = 1e-9);

// Fuses poses (world_from_query, best retrieval first). Throws InputError for an empty set.
Rigid3 fuse_poses(const std::vector<Rigid3>& poses, const FusionOptions& options);

// Absolute errors of a set of query poses: camera-centre distance and rotation angle.
struct RelocSummary {
  size_t count = 0;
  double median_t = NAN, mean_t = NAN;  // metres
  double median_r = NAN, mean_r = NAN;  // degrees
  std::vector<double> within;           // fraction within each (metres, degrees) threshold
};

// The summary over `thresholds` of per-query errors e_t = |c_true - c_est| and e_R = angle of
// R_true^T R_est: metrics/metrics.h's translation_error and rotation_error_deg of the
// world_from_cam poses (whose translations are the camera centres).
RelocSummary summarize_errors(const std::vector<double>& e_t, const std::vector<double>& e_r,
                              const std::vector<std::pair<double, double>>& thresholds);

// Regressed anchor_from_query of the pairs (map[anchors[i]], query[queries[i]]), i < n.
using RelativePosePredictor = std::function<std::vector<Rigid3>(
    const std::vector<uint32_t>& anchors, const std::vector<uint32_t>& queries)>;

struct RelocOptions {
  RetrievalOptions retrieval;  // exact or FAISS search and k, the anchors retrieved per query
  FusionOptions fusion;        // how the k composed poses are combined (k > 1)
  std::vector<std::pair<double, double>> thresholds = {
      {0.05, 5.0}, {0.10, 10.0}, {0.25, 2.0}, {0.50, 5.0}, {1.0, 10.0}};  // (m, deg) rates
  OverlapOptions overlap = OverlapOptions::indoor();  // the true overlap of retrieved anchors
  bool best_overlap = true;  // also find each query's best-overlapping map frame (an oracle
                             // retrieval), with the pair-mining culling

  void check() const;  // throws ConfigError naming the field
};

// One relocalized query.
struct RelocQuery {
  uint32_t query = 0;             // index into the query frames
  std::vector<uint32_t> anchors;  // the k retrieved map frames, best first
  std::vector<float> similarity;  // their cosine similarities
  double anchor_overlap = 0.0;    // true frustum overlap score(anchor, query) of the top-1
  double best_overlap = NAN;      // the largest overlap of any map frame (NaN when not asked)
  Rigid3 truth;                   // world_from_query, ground truth
  Rigid3 retrieval;               // the top-1 anchor's own pose (retrieval only)
  Rigid3 top1;                    // composed from the top-1 anchor
  Rigid3 fused;                   // fused from the k composed poses (= top1 when k = 1)
  Rigid3 naive;                   // composed from the top-1 anchor and the naive prediction
};

struct RelocResult {
  std::vector<RelocQuery> queries;
  int k = 1;
  bool has_naive = false;
  RelocSummary retrieval;  // errors of the anchor pose itself
  RelocSummary top1;
  RelocSummary fused;
  RelocSummary naive;
  double median_anchor_overlap = NAN;
  double mean_anchor_overlap = NAN;
  double overlapping_fraction = NAN;  // share of queries whose top-1 anchor overlaps (> 0)
  double median_best_overlap = NAN;
};

// Composes, fuses and scores every query from the retrieval result (neighbours of the query
// frames in the map). `naive` may be empty. Throws InputError when neighbours does not match
// the query count, and ConfigError for invalid options.
RelocResult relocalize_queries(const std::vector<Frame>& map, const std::vector<Frame>& queries,
                               const Neighbours& neighbours, const RelativePosePredictor& model,
                               const RelativePosePredictor& naive, const RelocOptions& options);

}  // namespace rpr
