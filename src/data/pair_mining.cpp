#include "data/pair_mining.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <optional>

#include "util/error.h"
#include "util/parallel.h"

namespace rpr {

OverlapMethod parse_overlap_method(const std::string& text) {
  if (text == "frustum") return OverlapMethod::kFrustum;
  if (text == "depth") return OverlapMethod::kDepth;
  throw ConfigError(str_cat("method must be frustum or depth (got '", text, "')"));
}

std::string to_string(OverlapMethod method) {
  return method == OverlapMethod::kDepth ? "depth" : "frustum";
}

void PairMiningOptions::check() const {
  overlap.check();
  if (method == OverlapMethod::kDepth) depth.check();
  if (!(min_score >= 0 && min_score <= 1)) {
    throw ConfigError(str_cat("min_score must be in [0, 1] (got ", min_score, ")"));
  }
  if (!(max_score >= min_score && max_score <= 1)) {
    throw ConfigError(str_cat("max_score must be in [min_score, 1] (got ", max_score, ")"));
  }
  if (threads < 0) throw ConfigError(str_cat("threads must be >= 0 (got ", threads, ")"));
}

namespace {

std::vector<PreparedCamera> prepare_cameras(const std::vector<Frame>& frames,
                                            const FrustumOverlap& overlap, int threads) {
  std::vector<PreparedCamera> prepared(frames.size());
  parallel_for(frames.size(), threads, 256, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) {
      prepared[i] = overlap.prepare(frames[i].camera, frames[i].world_from_cam);
    }
  });
  return prepared;
}

// The 1-D spatial index of step 1: queries sorted by their bounding-sphere centre's x.
class SweepIndex {
 public:
  explicit SweepIndex(const std::vector<PreparedCamera>& queries) : order_(queries.size()) {
    std::iota(order_.begin(), order_.end(), 0u);
    std::sort(order_.begin(), order_.end(), [&](uint32_t a, uint32_t b) {
      return queries[a].sphere_centre.x() < queries[b].sphere_centre.x();
    });
    sorted_x_.resize(order_.size());
    for (size_t k = 0; k < order_.size(); ++k) {
      sorted_x_[k] = queries[order_[k]].sphere_centre.x();
      max_radius_ = std::max(max_radius_, queries[order_[k]].sphere_radius);
    }
  }

  // Calls visit(q) for every query whose sphere centre is within reach of the anchor's along x.
  template <typename Visit>
  void for_each_near(const PreparedCamera& anchor, Visit&& visit) const {
    const double reach = anchor.sphere_radius + max_radius_;
    const double x = anchor.sphere_centre.x();
    const auto first = std::lower_bound(sorted_x_.begin(), sorted_x_.end(), x - reach);
    const auto last = std::upper_bound(first, sorted_x_.end(), x + reach);
    for (auto it = first; it != last; ++it) visit(order_[it - sorted_x_.begin()]);
  }

 private:
  std::vector<uint32_t> order_;
  std::vector<double> sorted_x_;
  double max_radius_ = 0.0;
};

// What one worker thread counts while mining (merged into PairMiningStats at the end).
struct ThreadTally {
  uint64_t swept = 0;
  uint64_t scored = 0;
  uint64_t nonzero = 0;
  float lowest = 2.0f;
  float highest = 0.0f;
};

// Everything a row needs, shared read-only by the workers.
struct MiningRun {
  const std::vector<Frame>& anchors;
  const std::vector<Frame>& queries;  // the anchors again within a split
  bool same_split;
  const FrustumOverlap& overlap;
  std::vector<PreparedCamera> prepared_anchors;
  std::vector<PreparedCamera> prepared_queries;  // empty within a split
  std::optional<DepthOverlap> depth;             // method depth
  std::vector<DepthFrame> depth_anchors;
  std::vector<DepthFrame> depth_queries;  // empty within a split
  float min_score;
  float max_score;
  int at_least = 0;  // PairMiningOptions::exact_stats false: the count min_score needs

  const std::vector<PreparedCamera>& query_cams() const {
    return same_split ? prepared_anchors : prepared_queries;
  }
  float score(size_t a, uint32_t q) const {
    if (depth) {
      const DepthFrame& query = (same_split ? depth_anchors : depth_queries)[q];
      return static_cast<float>(depth->score(depth_anchors[a], query));
    }
    if (at_least > 0) {
      return static_cast<float>(overlap.directed(prepared_anchors[a], query_cams()[q], at_least));
    }
    return static_cast<float>(overlap.score(prepared_anchors[a], query_cams()[q]));
  }
};

// Steps 1-3 for anchor a: its kept pairs appended to *out in query order. `row` is scratch.
void mine_row(const MiningRun& run, const SweepIndex& index, size_t a, std::vector<uint32_t>* row,
              ThreadTally* tally, std::vector<PairRecord>* out) {
  const PreparedCamera& anchor = run.prepared_anchors[a];
  const std::vector<PreparedCamera>& query_cams = run.query_cams();
  row->clear();
  index.for_each_near(anchor, [&](uint32_t q) {
    if (run.same_split && q == a) return;
    ++tally->swept;
    if (run.overlap.may_overlap(anchor, query_cams[q])) row->push_back(q);
  });
  std::sort(row->begin(), row->end());
  tally->scored += row->size();
  const Rigid3 anchor_from_world = run.anchors[a].world_from_cam.inverse();
  for (uint32_t q : *row) {
    const float score = run.score(a, q);
    if (!(score > 0)) continue;
    ++tally->nonzero;
    tally->lowest = std::min(tally->lowest, score);
    tally->highest = std::max(tally->highest, score);
    if (score < run.min_score || score > run.max_score) continue;
    PairRecord record;
    record.anchor = static_cast<uint32_t>(a);
    record.query = q;
    record.score = score;
    set_label(&record, anchor_from_world * run.queries[q].world_from_cam);
    out->push_back(record);
  }
}

// The chunks' pairs in chunk order, each chunk freed once copied.
std::vector<PairRecord> concatenate(std::vector<std::vector<PairRecord>>* chunks) {
  size_t total = 0;
  for (const auto& c : *chunks) total += c.size();
  std::vector<PairRecord> pairs;
  pairs.reserve(total);
  for (auto& c : *chunks) {
    pairs.insert(pairs.end(), c.begin(), c.end());
    std::vector<PairRecord>().swap(c);
  }
  return pairs;
}

PairMiningStats merge_tallies(const std::vector<ThreadTally>& tallies) {
  PairMiningStats stats;
  stats.lowest_score = 2.0f;
  for (const ThreadTally& t : tallies) {
    stats.swept_pairs += t.swept;
    stats.scored_pairs += t.scored;
    stats.nonzero_pairs += t.nonzero;
    stats.lowest_score = std::min(stats.lowest_score, t.lowest);
    stats.highest_score = std::max(stats.highest_score, t.highest);
  }
  if (stats.nonzero_pairs == 0) stats.lowest_score = 0.0f;
  return stats;
}

}  // namespace

std::vector<PairRecord> mine_pairs(const std::vector<Frame>& anchors,
                                   const std::vector<Frame>& queries, bool same_split,
                                   const PairMiningOptions& options, PairMiningStats* stats,
                                   const std::function<void(uint64_t)>& on_rows_done) {
  options.check();
  const auto start = std::chrono::steady_clock::now();
  const FrustumOverlap overlap(options.overlap);
  const int threads = resolve_threads(options.threads);
  MiningRun run{
      anchors,
      same_split ? anchors : queries,
      same_split,
      overlap,
      prepare_cameras(anchors, overlap, threads),
      same_split ? std::vector<PreparedCamera>() : prepare_cameras(queries, overlap, threads),
      std::nullopt,
      {},
      {},
      static_cast<float>(options.min_score),
      static_cast<float>(options.max_score)};
  if (!options.exact_stats && options.method == OverlapMethod::kFrustum &&
      options.overlap.symmetry == OverlapSymmetry::kNone && run.min_score > 0) {
    // The least count whose score, as the float kept, passes min_score.
    const int grid = overlap.grid_size();
    int count = std::max(0, static_cast<int>(std::floor(options.min_score * grid)) - 1);
    while (count < grid && static_cast<float>(static_cast<double>(count) / grid) < run.min_score) {
      ++count;
    }
    run.at_least = count;
  }
  if (options.method == OverlapMethod::kDepth) {
    run.depth.emplace(options.depth, options.overlap.symmetry);
    run.depth_anchors = load_depth_frames(anchors, options.depth, threads);
    if (!same_split) run.depth_queries = load_depth_frames(queries, options.depth, threads);
  }
  const SweepIndex index(run.query_cams());

  // Rows are mined in chunks; each chunk's pairs come out sorted by (anchor, query), and the
  // chunks are concatenated in order, so the result needs no global sort.
  constexpr size_t kRowsPerChunk = 8;
  std::vector<std::vector<PairRecord>> chunk_pairs((anchors.size() + kRowsPerChunk - 1) /
                                                   kRowsPerChunk);
  std::vector<ThreadTally> tallies(threads);
  parallel_for(anchors.size(), threads, kRowsPerChunk, [&](size_t begin, size_t end, int thread) {
    std::vector<uint32_t> row;
    for (size_t a = begin; a < end; ++a) {
      mine_row(run, index, a, &row, &tallies[thread], &chunk_pairs[begin / kRowsPerChunk]);
    }
    if (on_rows_done) on_rows_done(end - begin);
  });
  std::vector<PairRecord> pairs = concatenate(&chunk_pairs);
  if (stats) {
    PairMiningStats local = merge_tallies(tallies);
    const uint64_t n = anchors.size();
    local.candidate_pairs = same_split ? n * (n > 0 ? n - 1 : 0) : n * queries.size();
    local.kept_pairs = pairs.size();
    local.point_tests = local.scored_pairs * overlap.grid_size() *
                        (options.overlap.symmetry == OverlapSymmetry::kNone ? 1 : 2);
    local.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    local.threads = threads;
    *stats = local;
  }
  return pairs;
}

PairSet make_pair_set(const DatasetOptions& dataset, const SplitFrames& anchors,
                      const SplitFrames& queries, const PairMiningOptions& options,
                      std::vector<PairRecord> pairs, const PairMiningStats& stats) {
  PairSet set;
  PairSetInfo& info = set.info;
  info.scene = dataset.scene_name();
  info.format = to_string(dataset.format);
  info.root = dataset.root;
  info.anchor_split = anchors.split;
  info.query_split = queries.split;
  info.anchor_source = anchors.source;
  info.query_source = queries.source;
  for (const Frame& f : anchors.frames) info.anchor_names.push_back(f.name);
  for (const Frame& f : queries.frames) info.query_names.push_back(f.name);
  info.method = to_string(options.method);
  info.overlap = options.overlap;
  info.depth = options.depth;
  info.min_score = options.min_score;
  info.max_score = options.max_score;
  info.candidate_pairs = stats.candidate_pairs;
  info.scored_pairs = stats.scored_pairs;
  info.seconds = stats.seconds;
  set.pairs = std::move(pairs);
  return set;
}

}  // namespace rpr
