#include "eval/relocalization.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "metrics/metrics.h"
#include "util/error.h"
#include "util/parallel.h"

namespace rpr {

FusionMethod parse_fusion_method(const std::string& text) {
  if (text == "top1") return FusionMethod::kTop1;
  if (text == "median") return FusionMethod::kMedian;
  if (text == "trimmed_mean") return FusionMethod::kTrimmedMean;
  throw ConfigError(str_cat("fusion must be top1, median or trimmed_mean (got '", text, "')"));
}

std::string to_string(FusionMethod method) {
  switch (method) {
    case FusionMethod::kTop1:
      return "top1";
    case FusionMethod::kMedian:
      return "median";
    case FusionMethod::kTrimmedMean:
      return "trimmed_mean";
  }
  return "top1";
}

void FusionOptions::check() const {
  if (!(trim >= 0.0 && trim < 1.0))
    throw ConfigError(str_cat("trim must be in [0, 1) (got ", trim, ")"));
  if (iterations < 1) throw ConfigError(str_cat("iterations must be >= 1 (got ", iterations, ")"));
  if (!(tolerance > 0)) throw ConfigError(str_cat("tolerance must be > 0 (got ", tolerance, ")"));
}

Rigid3 compose_query_pose(const Rigid3& world_from_anchor, const Rigid3& anchor_from_query) {
  return world_from_anchor * anchor_from_query;
}

Eigen::VectorXd geometric_median(const Eigen::MatrixXd& points, int iterations, double tolerance) {
  if (points.cols() == 0) throw InputError("geometric median of an empty set");
  Eigen::VectorXd estimate = points.rowwise().mean();
  constexpr double kCoincident = 1e-12;
  for (int it = 0; it < iterations; ++it) {
    // Weiszfeld step with the Vardi-Zhang (2000) treatment of an estimate on a data point.
    Eigen::VectorXd weighted = Eigen::VectorXd::Zero(points.rows());
    double weight_sum = 0.0;
    int coincident = 0;
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
      const double d = (points.col(i) - estimate).norm();
      if (d < kCoincident) {
        ++coincident;
        continue;
      }
      weighted += points.col(i) / d;
      weight_sum += 1.0 / d;
    }
    if (weight_sum == 0.0) break;  // every point coincides with the estimate
    const Eigen::VectorXd t = weighted / weight_sum;
    Eigen::VectorXd next = t;
    if (coincident > 0) {
      // r = |sum_i (x_i - y) / d_i|; the data point is the median when r <= multiplicity.
      const double r = ((t - estimate) * weight_sum).norm();
      if (r <= coincident) break;
      const double lambda = coincident / r;
      next = (1.0 - lambda) * t + lambda * estimate;
    }
    const double step = (next - estimate).norm();
    estimate = next;
    if (step < tolerance) break;
  }
  return estimate;
}

namespace {

Eigen::MatrixXd centres(const std::vector<Rigid3>& poses) {
  Eigen::MatrixXd points(3, poses.size());
  for (size_t i = 0; i < poses.size(); ++i) points.col(i) = poses[i].translation;
  return points;
}

Eigen::Quaterniond median_rotation(const std::vector<Rigid3>& poses, const FusionOptions& options) {
  std::vector<Eigen::Quaterniond> rotations;
  for (const Rigid3& p : poses) rotations.push_back(p.rotation);
  const Eigen::Quaterniond mean = chordal_mean(rotations);
  const Eigen::Vector4d reference(mean.w(), mean.x(), mean.y(), mean.z());
  Eigen::MatrixXd points(4, poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Quaterniond q = poses[i].rotation.normalized();
    Eigen::Vector4d v(q.w(), q.x(), q.y(), q.z());
    if (v.dot(reference) < 0) v = -v;
    points.col(i) = v;
  }
  Eigen::Vector4d median = geometric_median(points, options.iterations, options.tolerance);
  if (median.norm() < 1e-12) return mean;
  median.normalize();
  return Eigen::Quaterniond(median[0], median[1], median[2], median[3]);
}

}  // namespace

Rigid3 fuse_poses(const std::vector<Rigid3>& poses, const FusionOptions& options) {
  options.check();
  if (poses.empty()) throw InputError("pose fusion: no poses to fuse");
  if (options.method == FusionMethod::kTop1 || poses.size() == 1) return poses.front();
  const Eigen::Vector3d centre =
      geometric_median(centres(poses), options.iterations, options.tolerance);
  if (options.method == FusionMethod::kMedian) {
    return Rigid3(median_rotation(poses, options), centre);
  }
  std::vector<size_t> order(poses.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return (poses[a].translation - centre).norm() < (poses[b].translation - centre).norm();
  });
  const size_t keep = std::max<size_t>(
      1, static_cast<size_t>(std::ceil((1.0 - options.trim) * static_cast<double>(poses.size()))));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::vector<Eigen::Quaterniond> rotations;
  for (size_t i = 0; i < keep; ++i) {
    sum += poses[order[i]].translation;
    rotations.push_back(poses[order[i]].rotation);
  }
  return Rigid3(chordal_mean(rotations), sum / static_cast<double>(keep));
}

RelocSummary summarize_errors(const std::vector<double>& e_t, const std::vector<double>& e_r,
                              const std::vector<std::pair<double, double>>& thresholds) {
  if (e_t.size() != e_r.size()) {
    throw InputError(
        str_cat("reloc errors: ", e_t.size(), " translation but ", e_r.size(), " rotation errors"));
  }
  RelocSummary s;
  s.count = e_t.size();
  s.median_t = median(e_t);
  s.mean_t = mean(e_t);
  s.median_r = median(e_r);
  s.mean_r = mean(e_r);
  for (const auto& [metres, degrees] : thresholds) {
    size_t inside = 0;
    for (size_t i = 0; i < e_t.size(); ++i) inside += e_t[i] <= metres && e_r[i] <= degrees;
    s.within.push_back(e_t.empty() ? NAN : static_cast<double>(inside) / e_t.size());
  }
  return s;
}

void RelocOptions::check() const {
  retrieval.check();
  fusion.check();
  overlap.check();
  for (const auto& [metres, degrees] : thresholds) {
    if (!(metres > 0 && degrees > 0)) {
      throw ConfigError(
          str_cat("thresholds must be positive (got ", metres, " m, ", degrees, " deg)"));
    }
  }
}

namespace {

// Throws InputError unless `neighbours` holds k >= 1 map indices (< map_size) per query.
void check_neighbours(const Neighbours& neighbours, size_t map_size, size_t n) {
  const int k = neighbours.k;
  if (k < 1 || neighbours.index.size() != n * static_cast<size_t>(k) ||
      neighbours.similarity.size() != neighbours.index.size()) {
    throw InputError(str_cat("relocalization: neighbours of ", neighbours.index.size(),
                             " entries (k = ", k, ") do not match ", n, " queries"));
  }
  for (int index : neighbours.index) {
    if (index < 0 || static_cast<size_t>(index) >= map_size) {
      throw InputError(str_cat("relocalization: neighbour index ", index, " outside the map of ",
                               map_size, " frames"));
    }
  }
}

// The error summaries of each estimate and the anchors' overlap statistics, from the queries.
void summarize_queries(const RelocOptions& options, RelocResult* result) {
  const size_t n = result->queries.size();
  const auto summary = [&](Rigid3 RelocQuery::*estimate) {
    std::vector<double> e_t(n), e_r(n);
    for (size_t q = 0; q < n; ++q) {
      const RelocQuery& r = result->queries[q];
      e_t[q] = translation_error(r.truth, r.*estimate);
      e_r[q] = rotation_error_deg(r.truth, r.*estimate);
    }
    return summarize_errors(e_t, e_r, options.thresholds);
  };
  result->retrieval = summary(&RelocQuery::retrieval);
  result->top1 = summary(&RelocQuery::top1);
  result->fused = summary(&RelocQuery::fused);
  if (result->has_naive) result->naive = summary(&RelocQuery::naive);
  std::vector<double> anchor_overlaps, best_overlaps;
  size_t overlapping = 0;
  for (const RelocQuery& r : result->queries) {
    anchor_overlaps.push_back(r.anchor_overlap);
    if (std::isfinite(r.best_overlap)) best_overlaps.push_back(r.best_overlap);
    overlapping += r.anchor_overlap > 0;
  }
  result->median_anchor_overlap = median(anchor_overlaps);
  result->mean_anchor_overlap = mean(anchor_overlaps);
  result->overlapping_fraction = n ? static_cast<double>(overlapping) / n : NAN;
  result->median_best_overlap = median(best_overlaps);
}

}  // namespace

RelocResult relocalize_queries(const std::vector<Frame>& map, const std::vector<Frame>& queries,
                               const Neighbours& neighbours, const RelativePosePredictor& model,
                               const RelativePosePredictor& naive, const RelocOptions& options) {
  options.check();
  const size_t n = queries.size();
  const int k = neighbours.k;
  check_neighbours(neighbours, map.size(), n);
  RelocResult result;
  result.k = k;
  result.has_naive = static_cast<bool>(naive);
  result.queries.resize(n);
  std::vector<uint32_t> pair_anchor(n * k), pair_query(n * k), top_anchor(n), top_query(n);
  for (size_t q = 0; q < n; ++q) {
    RelocQuery& r = result.queries[q];
    r.query = static_cast<uint32_t>(q);
    r.truth = queries[q].world_from_cam;
    for (int j = 0; j < k; ++j) {
      r.anchors.push_back(static_cast<uint32_t>(neighbours.index[q * k + j]));
      r.similarity.push_back(neighbours.similarity[q * k + j]);
      pair_anchor[q * k + j] = r.anchors.back();
      pair_query[q * k + j] = r.query;
    }
    top_anchor[q] = r.anchors.front();
    top_query[q] = r.query;
    r.retrieval = map[top_anchor[q]].world_from_cam;
  }
  const std::vector<Rigid3> relative = model(pair_anchor, pair_query);
  if (relative.size() != pair_anchor.size()) {
    throw InputError(str_cat("relocalization: the model predicted ", relative.size(), " poses for ",
                             pair_anchor.size(), " pairs"));
  }
  std::vector<Rigid3> naive_relative;
  if (naive) {
    naive_relative = naive(top_anchor, top_query);
    if (naive_relative.size() != n) {
      throw InputError(str_cat("relocalization: the naive model predicted ", naive_relative.size(),
                               " poses for ", n, " pairs"));
    }
  }
  const FrustumOverlap overlap(options.overlap);
  std::vector<PreparedCamera> prepared_map(map.size());
  parallel_for(map.size(), options.retrieval.threads, 256, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) {
      prepared_map[i] = overlap.prepare(map[i].camera, map[i].world_from_cam);
    }
  });
  parallel_for(n, options.retrieval.threads, 16, [&](size_t begin, size_t end, int) {
    std::vector<Rigid3> composed;
    for (size_t q = begin; q < end; ++q) {
      RelocQuery& r = result.queries[q];
      composed.clear();
      for (int j = 0; j < k; ++j) {
        composed.push_back(
            compose_query_pose(map[r.anchors[j]].world_from_cam, relative[q * k + j]));
      }
      r.top1 = composed.front();
      r.fused = fuse_poses(composed, options.fusion);
      if (naive) r.naive = compose_query_pose(r.retrieval, naive_relative[q]);
      const PreparedCamera query = overlap.prepare(queries[q].camera, queries[q].world_from_cam);
      r.anchor_overlap = overlap.score(prepared_map[r.anchors.front()], query);
      if (options.best_overlap) {
        double best = 0.0;
        for (const PreparedCamera& anchor : prepared_map) {
          if (overlap.may_overlap(anchor, query))
            best = std::max(best, overlap.score(anchor, query));
        }
        r.best_overlap = best;
      }
    }
  });
  summarize_queries(options, &result);
  return result;
}

}  // namespace rpr
