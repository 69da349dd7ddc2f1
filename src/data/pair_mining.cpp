#include "data/pair_mining.h"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "util/error.h"
#include "util/parallel.h"

namespace rpr {

void PairMiningOptions::check() const {
  overlap.check();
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

  struct ThreadResult {
    std::vector<PairRecord> pairs;
    uint64_t swept = 0;
    uint64_t scored = 0;
  };
  std::vector<ThreadResult> results(threads);
  const float min_score = static_cast<float>(options.min_score);
  const float max_score = static_cast<float>(options.max_score);
  parallel_for(anchors.size(), threads, 8, [&](size_t begin, size_t end, int thread) {
    ThreadResult& result = results[thread];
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
        ++result.swept;
        if (!overlap.may_overlap(anchor, query_cams[q])) continue;
        row.push_back(q);
      }
      std::sort(row.begin(), row.end());
      for (uint32_t q : row) {
        ++result.scored;
        const float score = static_cast<float>(overlap.score(anchor, query_cams[q]));
        if (!(score > 0) || score < min_score || score > max_score) continue;
        PairRecord record;
        record.anchor = static_cast<uint32_t>(a);
        record.query = q;
        record.score = score;
        const Frame& query = same_split ? anchors[q] : queries[q];
        set_label(&record, relative_pose(anchors[a].world_from_cam, query.world_from_cam));
        result.pairs.push_back(record);
      }
    }
    if (on_rows_done) on_rows_done(end - begin);
  });

  std::vector<PairRecord> pairs;
  PairMiningStats local;
  size_t total = 0;
  for (const ThreadResult& r : results) total += r.pairs.size();
  pairs.reserve(total);
  for (ThreadResult& r : results) {
    pairs.insert(pairs.end(), r.pairs.begin(), r.pairs.end());
    local.swept_pairs += r.swept;
    local.scored_pairs += r.scored;
    std::vector<PairRecord>().swap(r.pairs);
  }
  std::sort(pairs.begin(), pairs.end(), [](const PairRecord& x, const PairRecord& y) {
    return x.anchor != y.anchor ? x.anchor < y.anchor : x.query < y.query;
  });
  if (stats) {
    const uint64_t n = anchors.size();
    local.candidate_pairs = same_split ? n * (n > 0 ? n - 1 : 0) : n * queries.size();
    local.kept_pairs = pairs.size();
    local.point_tests = local.scored_pairs * overlap.grid_size() *
                        (options.overlap.symmetry == OverlapSymmetry::kNone ? 1 : 2);
    local.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
  info.overlap = options.overlap;
  info.min_score = options.min_score;
  info.max_score = options.max_score;
  info.candidate_pairs = stats.candidate_pairs;
  info.scored_pairs = stats.scored_pairs;
  info.seconds = stats.seconds;
  set.pairs = std::move(pairs);
  return set;
}

}  // namespace rpr
