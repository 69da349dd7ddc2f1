// Absolute scoring (the header comment of protocol/score.h): each query's best map overlap
// (the map frames swept as pair mining sweeps them), and its errors for the model, the naive
// model and the closest map frame computed once for every threshold.
#include <algorithm>
#include <cmath>
#include <limits>

#include "eval/relocalization.h"
#include "geometry/rotation.h"
#include "metrics/metrics.h"
#include "protocol/score.h"
#include "util/error.h"
#include "util/parallel.h"

namespace rpr {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

std::vector<std::pair<double, size_t>> best_map_overlap(const std::vector<Frame>& map,
                                                        const std::vector<Frame>& queries,
                                                        const OverlapOptions& overlap,
                                                        int threads) {
  if (map.empty()) throw InputError("rpr score: the map (train split) has no frames");
  if (queries.empty()) throw InputError("rpr score: the test split has no frames");
  const FrustumOverlap scorer(overlap);
  std::vector<PreparedCamera> prepared(map.size());
  parallel_for(map.size(), threads, 256, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) {
      prepared[i] = scorer.prepare(map[i].camera, map[i].world_from_cam);
    }
  });
  // Map frames sorted by the x of their bounding sphere, as pair mining sweeps them.
  std::vector<size_t> order(map.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return prepared[a].sphere_centre.x() < prepared[b].sphere_centre.x();
  });
  std::vector<double> xs(order.size());
  double max_radius = 0.0;
  for (size_t k = 0; k < order.size(); ++k) {
    xs[k] = prepared[order[k]].sphere_centre.x();
    max_radius = std::max(max_radius, prepared[order[k]].sphere_radius);
  }
  std::vector<std::pair<double, size_t>> best(queries.size(), {0.0, 0});
  const bool directed = overlap.symmetry == OverlapSymmetry::kNone;
  const int grid = scorer.grid_size();
  parallel_for(queries.size(), threads, 64, [&](size_t begin, size_t end, int) {
    std::vector<std::pair<double, size_t>> candidates;  // (sphere distance^2, map frame)
    for (size_t q = begin; q < end; ++q) {
      const PreparedCamera query = scorer.prepare(queries[q].camera, queries[q].world_from_cam);
      const double reach = query.sphere_radius + max_radius;
      const double x = query.sphere_centre.x();
      const auto lo = std::lower_bound(xs.begin(), xs.end(), x - reach) - xs.begin();
      const auto hi = std::upper_bound(xs.begin(), xs.end(), x + reach) - xs.begin();
      double top = 0.0;
      size_t top_frame = map.size();
      candidates.clear();
      for (auto k = lo; k < hi; ++k) {
        const size_t m = order[static_cast<size_t>(k)];
        if (!scorer.may_overlap(prepared[m], query)) continue;
        candidates.emplace_back((prepared[m].sphere_centre - query.sphere_centre).squaredNorm(), m);
      }
      if (directed) {
        // The nearest frusta first, so that a high best is found early; every later frame is
        // counted only until it cannot beat (or, with a lower index, tie) the best so far.
        // may_overlap has checked the rotation limit, so the score is the count's fraction.
        std::sort(candidates.begin(), candidates.end());
        int top_count = 0;
        for (const auto& [distance, m] : candidates) {
          const bool wins_tie = top_count > 0 && m < top_frame;
          const int needed = wins_tie ? top_count : top_count + 1;
          const int count = scorer.count_inside(prepared[m], query, needed);
          if (count > top_count || (count == top_count && wins_tie)) {
            top_count = count;
            top_frame = m;
          }
        }
        top = static_cast<double>(top_count) / grid;
      } else {
        for (const auto& [distance, m] : candidates) {
          const double s = scorer.score(prepared[m], query);
          if (s > top || (s == top && s > 0 && m < top_frame)) {
            top = s;
            top_frame = m;
          }
        }
      }
      if (top_frame == map.size()) {
        // No map frame overlaps: the nearest camera centre stands for the closest map frame.
        double nearest = kInf;
        for (size_t m = 0; m < map.size(); ++m) {
          const double d = (map[m].world_from_cam.translation - query.centre).squaredNorm();
          if (d < nearest) {
            nearest = d;
            top_frame = m;
          }
        }
      }
      best[q] = {top, top_frame};
    }
  });
  return best;
}

AbsoluteMetrics absolute_metrics(const std::vector<double>& e_t, const std::vector<double>& e_r,
                                 const std::vector<double>& naive_t,
                                 const std::vector<double>& naive_r,
                                 const std::vector<std::pair<double, double>>& within) {
  const RelocSummary summary = summarize_errors(e_t, e_r, within);  // as rpr reloc summarises
  AbsoluteMetrics m;
  m.queries = summary.count;
  m.median_t = summary.median_t;
  m.mean_t = summary.mean_t;
  m.median_r = summary.median_r;
  m.mean_r = summary.mean_r;
  m.within = summary.within;
  double st = 0, sr = 0, nt = 0, nr = 0;
  for (size_t i = 0; i < e_t.size(); ++i) {
    st += e_t[i];
    sr += e_r[i];
    nt += naive_t[i];
    nr += naive_r[i];
  }
  m.mase_t = e_t.empty() ? NAN : st / nt;
  m.mase_r = e_t.empty() ? NAN : sr / nr;
  return m;
}

const std::vector<std::string>& absolute_auc_metrics() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> out = {"median_t", "median_r", "mase_t", "mase_r"};
    for (const FieldMetricDefinition& d : mapfree_definitions()) out.push_back(d.key);
    return out;
  }();
  return keys;
}

double absolute_metric_value(const AbsoluteMetrics& m, const std::string& key) {
  if (key == "median_t") return m.median_t;
  if (key == "mean_t") return m.mean_t;
  if (key == "median_r") return m.median_r;
  if (key == "mean_r") return m.mean_r;
  if (key == "mase_t") return m.mase_t;
  if (key == "mase_r") return m.mase_r;
  for (const FieldMetricDefinition& d : mapfree_definitions()) {
    if (d.key == key) return mapfree_value(m.mapfree, key);
  }
  std::string valid = "mean_t, mean_r";
  for (const std::string& k : absolute_auc_metrics()) valid += ", " + k;
  throw InputError(str_cat("unknown absolute metric '", key, "'; expected one of ", valid));
}

namespace {

// The naive model of absolute scoring: the mean map pose (mean centre, chordal mean rotation).
Rigid3 mean_map_pose(const std::vector<Frame>& map) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<Eigen::Quaterniond> rotations;
  for (const Frame& f : map) {
    centre += f.world_from_cam.translation;
    rotations.push_back(f.world_from_cam.rotation);
  }
  return Rigid3(chordal_mean(rotations), centre / static_cast<double>(map.size()));
}

// The per-query errors of one entry over the queries of a threshold.
struct QueryErrors {
  std::vector<double> translation, rotation;
  std::vector<FieldQuery> field;
  void add(const FieldQuery& f) {
    translation.push_back(f.e_t);
    rotation.push_back(f.e_r);
    field.push_back(f);
  }
};

// Each query's view by the model, the naive model and the closest map frame, computed once for
// every threshold.
struct QueryTerms {
  FieldQuery model, naive, closest;
};

std::vector<QueryTerms> query_terms(const AbsoluteScore& score, const std::vector<Frame>& queries,
                                    int threads) {
  std::vector<QueryTerms> terms(score.queries.size());
  parallel_for(terms.size(), threads, 256, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) {
      const AbsoluteQuery& a = score.queries[i];
      const Camera& camera = queries[a.query].camera;
      QueryTerms& t = terms[i];
      t.naive = field_query(a.truth, &a.naive, &camera, NAN);
      t.closest = field_query(a.truth, &a.closest, &camera, NAN);
      if (a.predicted) {
        t.model = field_query(a.truth, &a.estimate, &camera, a.confidence);
      } else {
        t.model = field_query(a.truth, nullptr, nullptr, NAN);
        t.model.e_t = t.model.e_r = kInf;  // a failure in the sums; not estimated for map-free
      }
    }
  });
  return terms;
}

AbsoluteRow absolute_row(const AbsoluteScore& score, const std::vector<QueryTerms>& terms,
                         double tau, const AbsoluteScoreOptions& options) {
  AbsoluteRow row;
  row.threshold = tau;
  QueryErrors model, predicted_only, naive_on_predicted, naive, closest;
  for (size_t i = 0; i < score.queries.size(); ++i) {
    const AbsoluteQuery& a = score.queries[i];
    if (a.overlap < tau) continue;
    ++row.queries;
    const QueryTerms& t = terms[i];
    naive.add(t.naive);
    closest.add(t.closest);
    model.add(t.model);
    if (a.predicted) {
      ++row.predicted;
      predicted_only.add(t.model);
      naive_on_predicted.add(t.naive);
    }
  }
  const auto metrics = [&](const QueryErrors& entry, const QueryErrors& against) {
    AbsoluteMetrics m = absolute_metrics(entry.translation, entry.rotation, against.translation,
                                         against.rotation, options.within);
    m.mapfree = mapfree_metrics(entry.field, 1);
    return m;
  };
  row.model = metrics(model, naive);
  row.model_predicted = metrics(predicted_only, naive_on_predicted);
  row.naive = metrics(naive, naive);
  row.closest_map_frame = metrics(closest, naive);
  return row;
}

}  // namespace

AbsoluteScore score_absolute(const std::vector<AbsolutePrediction>& predicted,
                             const std::vector<Frame>& map, const std::vector<Frame>& queries,
                             const OverlapOptions& overlap, const AbsoluteScoreOptions& options) {
  return score_absolute(predicted, map, queries,
                        best_map_overlap(map, queries, overlap, options.threads), options);
}

AbsoluteScore score_absolute(const std::vector<AbsolutePrediction>& predicted,
                             const std::vector<Frame>& map, const std::vector<Frame>& queries,
                             const std::vector<std::pair<double, size_t>>& best,
                             const AbsoluteScoreOptions& options) {
  if (map.empty()) throw InputError("rpr score: the map (train split) has no frames");
  if (best.size() != queries.size()) {
    throw InputError(str_cat("score_absolute: ", best.size(), " best overlaps for ", queries.size(),
                             " queries"));
  }
  const Rigid3 naive = mean_map_pose(map);
  AbsoluteScore score;
  score.queries.resize(queries.size());
  for (size_t q = 0; q < queries.size(); ++q) {
    AbsoluteQuery& a = score.queries[q];
    a.query = q;
    a.overlap = best[q].first;
    a.closest_map = best[q].second;
    a.truth = queries[q].world_from_cam;
    a.naive = naive;
    a.closest = map[a.closest_map].world_from_cam;
  }
  std::vector<double> given_t, given_r, inverted_t, inverted_r;
  for (const AbsolutePrediction& p : predicted) {
    AbsoluteQuery& a = score.queries.at(p.query);
    a.predicted = true;
    a.confidence = p.confidence;
    a.estimate = p.cam_from_world.inverse();
    given_t.push_back(translation_error(a.truth, a.estimate));
    given_r.push_back(rotation_error_deg(a.truth, a.estimate));
    inverted_t.push_back(translation_error(a.truth, p.cam_from_world));
    inverted_r.push_back(rotation_error_deg(a.truth, p.cam_from_world));
  }
  score.median_t = median(given_t);
  score.median_r = median(given_r);
  score.inverted_median_t = median(inverted_t);
  score.inverted_median_r = median(inverted_r);

  std::vector<double> thresholds = {0.0};
  thresholds.insert(thresholds.end(), options.thresholds.begin(), options.thresholds.end());
  const std::vector<QueryTerms> terms = query_terms(score, queries, options.threads);
  for (const double tau : thresholds)
    score.rows.push_back(absolute_row(score, terms, tau, options));
  // AUCs over the configured thresholds (rows 1..).
  for (const std::string& key : absolute_auc_metrics()) {
    std::vector<double> model, naive_values, closest;
    for (size_t r = 1; r < score.rows.size(); ++r) {
      const AbsoluteRow& row = score.rows[r];
      model.push_back(row.queries ? absolute_metric_value(row.model, key) : NAN);
      naive_values.push_back(row.queries ? absolute_metric_value(row.naive, key) : NAN);
      closest.push_back(row.queries ? absolute_metric_value(row.closest_map_frame, key) : NAN);
    }
    score.auc.push_back({key, area_under_curve(options.thresholds, model),
                         area_under_curve(options.thresholds, naive_values),
                         area_under_curve(options.thresholds, closest)});
  }
  return score;
}

}  // namespace rpr
