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

std::vector<PairRecord> mine_pairs(const std::vector<Frame>& anchors,
                                   const std::vector<Frame>& queries, bool same_split,
                                   const PairMiningOptions& options, PairMiningStats* stats,
                                   const std::function<void(uint64_t)>& on_rows_done) {
  options.check();
  const auto start = std::chrono::steady_clock::now();
  const FrustumOverlap overlap(options.overlap);
  std::vector<PreparedCamera> prepared_anchors(anchors.size());
  std::vector<PreparedCamera> prepared_queries(same_split ? 0 : queries.size());
  const int threads = resolve_threads(options.threads);
  parallel_for(anchors.size(), threads, 256, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) {
      prepared_anchors[i] = overlap.prepare(anchors[i].camera, anchors[i].world_from_cam);
    }
  });
  parallel_for(prepared_queries.size(), threads, 256, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) {
      prepared_queries[i] = overlap.prepare(queries[i].camera, queries[i].world_from_cam);
    }
  });
  const std::vector<PreparedCamera>& query_cams = same_split ? prepared_anchors : prepared_queries;
  std::optional<DepthOverlap> depth;
  std::vector<DepthFrame> depth_anchors;
  std::vector<DepthFrame> depth_queries;
  if (options.method == OverlapMethod::kDepth) {
    depth.emplace(options.depth, options.overlap.symmetry);
    depth_anchors = load_depth_frames(anchors, options.depth, threads);
    if (!same_split) depth_queries = load_depth_frames(queries, options.depth, threads);
  }
  const std::vector<DepthFrame>& depth_query_frames = same_split ? depth_anchors : depth_queries;

  // 1-D spatial index: queries sorted by bounding-sphere centre x.
  std::vector<uint32_t> order(query_cams.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return query_cams[a].sphere_centre.x() < query_cams[b].sphere_centre.x();
  });
  std::vector<double> sorted_x(order.size());
  double max_query_radius = 0.0;
  for (size_t k = 0; k < order.size(); ++k) {
    sorted_x[k] = query_cams[order[k]].sphere_centre.x();
    max_query_radius = std::max(max_query_radius, query_cams[order[k]].sphere_radius);
  }

  // Rows are mined in chunks; each chunk's pairs come out sorted by (anchor, query), and the
  // chunks are concatenated in order, so the result needs no global sort.
  constexpr size_t kRowsPerChunk = 8;
  const size_t chunks = (anchors.size() + kRowsPerChunk - 1) / kRowsPerChunk;
  std::vector<std::vector<PairRecord>> chunk_pairs(chunks);
  std::vector<uint64_t> swept(threads, 0);
  std::vector<uint64_t> scored(threads, 0);
  std::vector<uint64_t> nonzero(threads, 0);
  std::vector<float> lowest(threads, 2.0f);
  std::vector<float> highest(threads, 0.0f);
  const float min_score = static_cast<float>(options.min_score);
  const float max_score = static_cast<float>(options.max_score);
  parallel_for(anchors.size(), threads, kRowsPerChunk, [&](size_t begin, size_t end, int thread) {
    std::vector<PairRecord>& out = chunk_pairs[begin / kRowsPerChunk];
    std::vector<uint32_t> row;
    for (size_t a = begin; a < end; ++a) {
      const PreparedCamera& anchor = prepared_anchors[a];
      const double reach = anchor.sphere_radius + max_query_radius;
      const double x = anchor.sphere_centre.x();
      const auto first = std::lower_bound(sorted_x.begin(), sorted_x.end(), x - reach);
      const auto last = std::upper_bound(first, sorted_x.end(), x + reach);
      row.clear();
      for (auto it = first; it != last; ++it) {
        const uint32_t q = order[it - sorted_x.begin()];
        if (same_split && q == a) continue;
        ++swept[thread];
        if (overlap.may_overlap(anchor, query_cams[q])) row.push_back(q);
      }
      std::sort(row.begin(), row.end());
      scored[thread] += row.size();
      const Rigid3 anchor_from_world = anchors[a].world_from_cam.inverse();
      for (uint32_t q : row) {
        const float score =
            static_cast<float>(depth ? depth->score(depth_anchors[a], depth_query_frames[q])
                                     : overlap.score(anchor, query_cams[q]));
        if (!(score > 0)) continue;
        ++nonzero[thread];
        lowest[thread] = std::min(lowest[thread], score);
        highest[thread] = std::max(highest[thread], score);
        if (score < min_score || score > max_score) continue;
        PairRecord record;
        record.anchor = static_cast<uint32_t>(a);
        record.query = q;
        record.score = score;
        const Frame& query = same_split ? anchors[q] : queries[q];
        set_label(&record, anchor_from_world * query.world_from_cam);
        out.push_back(record);
      }
    }
    if (on_rows_done) on_rows_done(end - begin);
  });

  PairMiningStats local;
  size_t total = 0;
  for (const auto& c : chunk_pairs) total += c.size();
  std::vector<PairRecord> pairs;
  pairs.reserve(total);
  for (auto& c : chunk_pairs) {
    pairs.insert(pairs.end(), c.begin(), c.end());
    std::vector<PairRecord>().swap(c);
  }
  local.lowest_score = 2.0f;
  for (int t = 0; t < threads; ++t) {
    local.swept_pairs += swept[t];
    local.scored_pairs += scored[t];
    local.nonzero_pairs += nonzero[t];
    local.lowest_score = std::min(local.lowest_score, lowest[t]);
    local.highest_score = std::max(local.highest_score, highest[t]);
  }
  if (local.nonzero_pairs == 0) local.lowest_score = 0.0f;
  if (stats) {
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
