#pragma once
// Pair mining by frustum overlap (SPEC section 4): all ordered pairs within a split, or
// anchor-split x query-split. Culling first, so the cost follows the number of nearby pairs:
//  1. a sweep over the frusta's bounding spheres sorted along x (a 1-D spatial index): only
//     queries whose sphere centre is within reach along x are visited;
//  2. the rotation limit and the bounding-sphere distance (FrustumOverlap::may_overlap);
//  3. the vectorised grid test for the pairs that remain.
// Rows (anchors) run in parallel on all cores.

#include <cstdint>
#include <functional>
#include <vector>

#include "data/dataset.h"
#include "data/depth_overlap.h"
#include "data/pair_file.h"
#include "geometry/frustum.h"

namespace rpr {

// frustum: poses only (geometry/frustum.h); depth: depth reprojection (data/depth_overlap.h),
// which needs every frame's depth map and is culled by the same frustum tests (1, 2 above).
enum class OverlapMethod { kFrustum, kDepth };
// "frustum" / "depth"; throws ConfigError otherwise.
OverlapMethod parse_overlap_method(const std::string& text);
std::string to_string(OverlapMethod method);

struct PairMiningOptions {
  OverlapMethod method = OverlapMethod::kFrustum;  // the scorer
  OverlapOptions overlap;     // the frustum-overlap parameters (culling for method depth)
  DepthOverlapOptions depth;  // method depth: the depth-reprojection parameters
  double min_score = 0.0;     // keep pairs with score > 0 and >= min_score
  double max_score = 1.0;     // and score <= max_score
  int threads = 0;            // 0 = all cores
  // True: every pair with score > 0 is scored exactly (PairMiningStats' nonzero count and score
  // range, which pair files record). False: a frustum pair (symmetry none) is scored only until
  // it cannot reach min_score, which is faster when min_score > 0; the kept pairs are the same,
  // the stats then describe only what was scored. Not a config key: for pairs never written.
  bool exact_stats = true;

  void check() const;  // throws ConfigError naming the field
};

struct PairMiningStats {
  uint64_t candidate_pairs = 0;  // ordered pairs considered (N(N-1) within a split, N*M across)
  uint64_t swept_pairs = 0;      // pairs that passed the spatial sweep
  uint64_t scored_pairs = 0;     // pairs that reached the grid test
  uint64_t kept_pairs = 0;       // pairs written (score > 0 within the filter)
  uint64_t point_tests = 0;      // grid points decided (scored_pairs * grid size)
  uint64_t nonzero_pairs = 0;    // pairs with score > 0 before the min/max filter
  float lowest_score = 0.0f;     // range of the scores > 0 before the filter (0 when none)
  float highest_score = 0.0f;
  double seconds = 0.0;
  int threads = 1;

  double culled_fraction() const {
    return candidate_pairs ? 1.0 - static_cast<double>(scored_pairs) / candidate_pairs : 0.0;
  }
};

// Mines pairs (anchor in `anchors`, query in `queries`); with same_split the two lists are the
// same frames and a frame is never paired with itself. The result is sorted by (anchor, query).
// `on_rows_done(n)` (optional) is called from worker threads as anchor rows finish.
std::vector<PairRecord> mine_pairs(const std::vector<Frame>& anchors,
                                   const std::vector<Frame>& queries, bool same_split,
                                   const PairMiningOptions& options, PairMiningStats* stats,
                                   const std::function<void(uint64_t)>& on_rows_done = {});

// The mined pairs with their sidecar information filled in from the dataset and options.
PairSet make_pair_set(const DatasetOptions& dataset, const SplitFrames& anchors,
                      const SplitFrames& queries, const PairMiningOptions& options,
                      std::vector<PairRecord> pairs, const PairMiningStats& stats);

}  // namespace rpr
