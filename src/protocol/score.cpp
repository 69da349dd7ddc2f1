#include "protocol/score.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "eval/relocalization.h"
#include "geometry/rotation.h"
#include "geometry/vector_angle.h"
#include "metrics/metrics.h"
#include "util/error.h"
#include "util/parallel.h"

namespace rpr {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<std::string> path_components(const std::string& path) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= path.size()) {
    size_t slash = path.find('/', start);
    if (slash == std::string::npos) slash = path.size();
    const std::string part = path.substr(start, slash - start);
    if (!part.empty() && part != ".") out.push_back(part);
    start = slash + 1;
  }
  return out;
}

// True when the shorter of a, b is a suffix of the longer, component by component.
bool suffix_match(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  const size_t n = std::min(a.size(), b.size());
  if (n == 0) return false;
  return std::equal(a.end() - static_cast<long>(n), a.end(), b.end() - static_cast<long>(n));
}

bool has_extension(const std::string& name) {
  const size_t slash = name.find_last_of('/');
  const size_t dot = name.find_last_of('.');
  return dot != std::string::npos && (slash == std::string::npos || dot > slash);
}

}  // namespace

FrameNameIndex::FrameNameIndex(const std::vector<Frame>& frames, const std::string& root) {
  std::string prefix = root;
  while (!prefix.empty() && prefix.back() == '/') prefix.pop_back();
  prefix += '/';
  for (size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    names_.push_back(f.name);
    std::set<std::string> keys = {f.name};
    if (!has_extension(f.name)) keys.insert(f.name + ".color.png");
    if (f.image_path.rfind(prefix, 0) == 0) keys.insert(f.image_path.substr(prefix.size()));
    for (const std::string& key : keys) {
      std::vector<std::string> parts = path_components(key);
      if (parts.empty()) continue;
      const std::string last = parts.back();
      by_last_[last].push_back({std::move(parts), i});
    }
  }
}

std::optional<size_t> FrameNameIndex::find(const std::string& name,
                                           const std::string& where) const {
  const std::vector<std::string> parts = path_components(name);
  if (parts.empty()) return std::nullopt;
  const auto bucket = by_last_.find(parts.back());
  if (bucket == by_last_.end()) return std::nullopt;
  std::vector<size_t> found;
  for (const Key& key : bucket->second) {
    if (suffix_match(key.components, parts) &&
        std::find(found.begin(), found.end(), key.frame) == found.end()) {
      found.push_back(key.frame);
    }
  }
  if (found.empty()) return std::nullopt;
  if (found.size() > 1) {
    std::string list;
    for (size_t k = 0; k < found.size() && k < 5; ++k) {
      list += (k ? ", " : "") + names_[found[k]];
    }
    throw InputError(str_cat(where, ": name '", name, "' matches ", found.size(), " frames (", list,
                             "); give a longer path to tell them apart"));
  }
  return found.front();
}

RelativeConvention parse_relative_convention(const std::string& text) {
  if (text == "anchor_from_query") return RelativeConvention::kAnchorFromQuery;
  if (text == "query_from_anchor") return RelativeConvention::kQueryFromAnchor;
  throw ConfigError(
      str_cat("convention must be anchor_from_query or query_from_anchor (got '", text, "')"));
}

std::string to_string(RelativeConvention convention) {
  return convention == RelativeConvention::kAnchorFromQuery ? "anchor_from_query"
                                                            : "query_from_anchor";
}

namespace {

// Index of `name` in `expected` (the split it must be in); the error names the other split
// when the frame is there instead.
size_t resolve_name(const FrameNameIndex& expected, const FrameNameIndex& other,
                    const std::string& name, const std::string& role,
                    const std::string& expected_split, const std::string& other_split,
                    const std::string& where) {
  if (const std::optional<size_t> i = expected.find(name, where)) return *i;
  if (other.find(name, where)) {
    throw InputError(str_cat(where, ": ", role, " '", name, "' is a ", other_split,
                             " frame; expected a ", expected_split, " frame"));
  }
  throw InputError(str_cat(where, ": ", role, " '", name, "' matches no frame of the dataset"));
}

}  // namespace

ResolvedPredictions resolve_predictions(const PoseFile& file, const std::vector<Frame>& map,
                                        const std::vector<Frame>& queries, const std::string& root,
                                        RelativeConvention convention, bool skip_invalid) {
  const FrameNameIndex map_index(map, root);
  const FrameNameIndex query_index(queries, root);
  ResolvedPredictions out;
  out.invalid = file.invalid;
  std::map<std::pair<size_t, size_t>, std::string> seen;  // (anchor or 0, query) -> where
  for (const PoseEntry& e : file.entries) {
    try {
      if (file.format == PoseFileFormat::kRelative) {
        const size_t a =
            resolve_name(map_index, query_index, e.first, "anchor", "train", "test", e.where);
        const size_t q =
            resolve_name(query_index, map_index, e.second, "query", "test", "train", e.where);
        const auto [it, fresh] = seen.emplace(std::make_pair(a, q), e.where);
        if (!fresh) {
          throw InputError(str_cat(e.where, ": pair (", map[a].name, ", ", queries[q].name,
                                   ") already predicted at ", it->second));
        }
        RelativePrediction p;
        p.anchor = static_cast<uint32_t>(a);
        p.query = static_cast<uint32_t>(q);
        p.anchor_from_query =
            convention == RelativeConvention::kAnchorFromQuery ? e.pose : e.pose.inverse();
        p.where = e.where;
        out.relative.push_back(p);
      } else {
        const size_t q =
            resolve_name(query_index, map_index, e.first, "query", "test", "train", e.where);
        const auto [it, fresh] = seen.emplace(std::make_pair(size_t{0}, q), e.where);
        if (!fresh) {
          throw InputError(str_cat(e.where, ": query '", queries[q].name, "' already predicted at ",
                                   it->second));
        }
        out.absolute.emplace_back(q, e.pose);
      }
    } catch (const InputError& error) {
      if (!skip_invalid) throw;
      out.invalid.push_back(error.what());
    }
  }
  return out;
}

RelativeJoin join_relative(const PairSet& truth, const std::vector<RelativePrediction>& predicted,
                           const NaivePrediction& naive) {
  std::map<std::pair<uint32_t, uint32_t>, size_t> index;
  for (size_t i = 0; i < predicted.size(); ++i) {
    index[{predicted[i].anchor, predicted[i].query}] = i;
  }
  RelativeJoin join;
  std::vector<bool> used(predicted.size(), false);
  std::vector<double> e_t, e_r, inv_t, inv_r;
  const Rigid3 naive_pose = canonical_pose(naive.as_pose());
  for (const PairRecord& record : truth.pairs) {
    const auto it = index.find({record.anchor, record.query});
    if (it == index.end()) {
      join.missing.push_back(record);
      continue;
    }
    used[it->second] = true;
    PairPrediction p;
    p.anchor = record.anchor;
    p.query = record.query;
    p.score = record.score;
    p.truth = canonical_pose(record.anchor_from_query());
    p.model = canonical_pose(predicted[it->second].anchor_from_query);
    p.naive = naive_pose;
    e_t.push_back(translation_error(p.truth, p.model));
    e_r.push_back(rotation_error_deg(p.truth, p.model));
    const Rigid3 inverted = p.model.inverse();
    inv_t.push_back(translation_error(p.truth, inverted));
    inv_r.push_back(rotation_error_deg(p.truth, inverted));
    join.predictions.push_back(p);
  }
  join.outside = static_cast<size_t>(std::count(used.begin(), used.end(), false));
  join.median_t = median(e_t);
  join.median_r = median(e_r);
  join.inverted_median_t = median(inv_t);
  join.inverted_median_r = median(inv_r);
  return join;
}

TranslationError parse_translation_error(const std::string& text) {
  if (text == "metric") return TranslationError::kMetric;
  if (text == "direction") return TranslationError::kDirection;
  throw ConfigError(str_cat("translation must be metric or direction (got '", text, "')"));
}

std::string to_string(TranslationError mode) {
  return mode == TranslationError::kMetric ? "metric" : "direction";
}

std::string translation_unit(TranslationError mode) {
  return mode == TranslationError::kMetric ? "m" : "deg";
}

void check_translation_error(TranslationError mode, PoseFileFormat format,
                             const std::string& file) {
  if (mode == TranslationError::kDirection && format == PoseFileFormat::kAbsolute) {
    throw InputError(str_cat(
        file,
        ": --translation direction scores relative files only; an absolute pose's camera centre "
        "has no direction by itself. A method without metric scale estimates each query "
        "relative to a map frame: write its predictions as a relative file (anchor query qw qx "
        "qy qz tx ty tz) with that map frame as the anchor"));
  }
}

double direction_error_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double epsilon) {
  if (!(a.norm() >= epsilon) || !(b.norm() >= epsilon)) return NAN;
  return vector_angle_deg(a, b);
}

std::vector<std::pair<double, double>> direction_within(
    const std::vector<std::pair<double, double>>& thresholds) {
  std::set<double> degrees;
  for (const auto& [metres, d] : thresholds) degrees.insert(d);
  std::vector<std::pair<double, double>> out;
  for (const double d : degrees) out.emplace_back(d, d);
  return out;
}

std::vector<MetricDefinition> relative_metric_definitions(const MetricOptions& metrics,
                                                          TranslationError mode) {
  if (mode == TranslationError::kMetric) return metric_definitions(metrics);
  MetricOptions direction = metrics;
  direction.thresholds = direction_within(metrics.thresholds);
  std::vector<MetricDefinition> defs = metric_definitions(direction);
  size_t within = 0;
  for (MetricDefinition& d : defs) {
    if (d.key == "median_t" || d.key == "mean_t") {
      d.key += "_deg";
      d.label += " (direction angle)";
      d.unit = "deg";
    } else if (d.key.rfind("within_", 0) == 0) {
      const double deg = direction.thresholds[within++].second;
      d.key = str_cat("within_", deg, "deg_", deg, "deg");
      d.label = str_cat("within ", deg, " deg (t direction), ", deg, " deg (R)");
    } else if (d.key.rfind("mape_t", 0) == 0 || d.key.rfind("mapse_t", 0) == 0) {
      d.label += " (n/a for directions)";
    } else if (d.key.rfind("mase_t", 0) == 0) {
      d.label += " (direction angle)";
    }
  }
  return defs;
}

namespace {

// The metrics of one entry over `truth` and its predictions (nullptr: missing, a failure),
// against `reference` (the t_bar of MASE / MAPSE); see the header comment for both modes.
MetricReport entry_metrics(const std::vector<Rigid3>& truth,
                           const std::vector<const Rigid3*>& predicted,
                           const NaivePrediction& reference, const RelativeScoreOptions& options,
                           size_t* zero_predictions) {
  const bool direction = options.translation == TranslationError::kDirection;
  MetricOptions metrics = options.sweep.metrics;
  if (direction) metrics.thresholds = direction_within(metrics.thresholds);
  const size_t missing =
      static_cast<size_t>(std::count(predicted.begin(), predicted.end(), nullptr));
  // Missing pairs take the truth as a stand-in; their errors are replaced by +inf below.
  std::vector<Rigid3> filled(truth.size());
  for (size_t i = 0; i < truth.size(); ++i) filled[i] = predicted[i] ? *predicted[i] : truth[i];
  MetricReport r = compute_metrics(truth, filled, reference, metrics);
  if (zero_predictions) *zero_predictions = 0;
  if (!direction && missing == 0) return r;

  const double eps = metrics.epsilon;
  std::vector<double> e_t, e_r;  // e_t of the pairs with a true direction (direction mode)
  std::vector<std::pair<double, double>> errors;  // (e_t, e_R) of the pairs scored on t
  double sum_t = 0.0, sum_naive_t = 0.0;
  size_t excluded = 0;
  for (size_t i = 0; i < truth.size(); ++i) {
    const double er = predicted[i] ? rotation_error_deg(truth[i], *predicted[i]) : kInf;
    e_r.push_back(er);
    double et = kInf;
    if (direction) {
      const Eigen::Vector3d& t = truth[i].translation;
      if (!(t.norm() >= eps)) {
        ++excluded;
        continue;
      }
      if (predicted[i]) {
        et = direction_error_deg(t, predicted[i]->translation, eps);
        if (std::isnan(et)) {
          et = 180.0;
          if (zero_predictions) ++*zero_predictions;
        }
      }
      sum_naive_t += direction_error_deg(t, reference.translation, eps);
    } else if (predicted[i]) {
      et = translation_error(truth[i], *predicted[i]);
    }
    sum_t += et;
    e_t.push_back(et);
    errors.emplace_back(et, er);
  }
  r.median_t = median(e_t);
  r.mean_t = mean(e_t);
  r.median_r = median(e_r);
  r.mean_r = mean(e_r);
  r.within.clear();
  for (const auto& [t_max, r_max] : metrics.thresholds) {
    size_t inside = 0;
    for (const auto& [et, er] : errors) inside += et <= t_max && er <= r_max;
    r.within.push_back(errors.empty() ? NAN : static_cast<double>(inside) / errors.size());
  }
  if (missing > 0) {
    for (NormalisedMetrics* n : {&r.translation, &r.rotation}) {
      n->mape_l1 = n->mape_l2 = n->mase_l1 = n->mase_l2 = n->mapse_l1 = n->mapse_l2 = kInf;
    }
  }
  if (direction) {
    NormalisedMetrics& n = r.translation;
    n.mape_l1 = n.mape_l2 = n.mapse_l1 = n.mapse_l2 = n.naive_mape_l1 = n.naive_mape_l2 = NAN;
    n.excluded = excluded;
    // NaN when t_bar has no direction (sum_naive_t is NaN) or every pair is excluded.
    n.mase_l1 = n.mase_l2 = e_t.empty() || !(sum_naive_t > 0) ? NAN : sum_t / sum_naive_t;
  }
  return r;
}

// Trapezoid AUC of values at the thresholds, +inf when a value is +inf.
double auc_with_failures(const std::vector<double>& thresholds, const std::vector<double>& values) {
  for (const double v : values) {
    if (std::isinf(v)) return kInf;
  }
  int finite = 0;
  for (const double v : values) finite += std::isfinite(v) ? 1 : 0;
  return finite >= 2 ? area_under_curve(thresholds, values) : NAN;
}

}  // namespace

RelativeScore score_relative(const RelativeJoin& join, const NaivePrediction& naive,
                             const RelativeScoreOptions& options) {
  options.sweep.check();
  RelativeScore score;
  score.translation = options.translation;
  const Rigid3 naive_pose = canonical_pose(naive.as_pose());
  for (const double tau : options.sweep.thresholds) {
    RelativeRow row;
    row.threshold = tau;
    // Every pair in the join's order: the predicted ones, then the missing ones.
    std::vector<Rigid3> truth, truth_predicted;
    std::vector<const Rigid3*> model, model_predicted, naive_poses;
    for (const PairPrediction& p : join.predictions) {
      if (p.score < tau) continue;
      truth.push_back(p.truth);
      model.push_back(&p.model);
      truth_predicted.push_back(p.truth);
      model_predicted.push_back(&p.model);
    }
    for (const PairRecord& record : join.missing) {
      if (record.score < tau) continue;
      truth.push_back(canonical_pose(record.anchor_from_query()));
      model.push_back(nullptr);
    }
    naive_poses.assign(truth.size(), &naive_pose);
    row.pairs = truth.size();
    row.predicted = truth_predicted.size();
    const bool evaluated = options.sweep.mase_reference == MaseReference::kEvaluated;
    row.reference = evaluated && !truth.empty() ? fit_naive(truth) : naive;
    row.reference_predicted =
        evaluated && !truth_predicted.empty() ? fit_naive(truth_predicted) : naive;
    row.model = entry_metrics(truth, model, row.reference, options, nullptr);
    row.model_predicted = entry_metrics(truth_predicted, model_predicted, row.reference_predicted,
                                        options, &row.zero_predictions);
    row.naive = entry_metrics(truth, naive_poses, row.reference, options, nullptr);
    row.subspace_diameter = truth.empty() ? NAN : row.naive.subspace_diameter;
    score.rows.push_back(std::move(row));
  }
  for (const MetricDefinition& def :
       relative_metric_definitions(options.sweep.metrics, options.translation)) {
    RelativeAuc auc;
    auc.key = def.key;
    std::vector<double> values[3];
    for (const RelativeRow& row : score.rows) {
      values[0].push_back(row.pairs ? def.value(row.model) : NAN);
      values[1].push_back(row.predicted ? def.value(row.model_predicted) : NAN);
      values[2].push_back(row.pairs ? def.value(row.naive) : NAN);
      auc.points += row.pairs ? 1 : 0;
    }
    auc.model = auc_with_failures(options.sweep.thresholds, values[0]);
    auc.model_predicted = auc_with_failures(options.sweep.thresholds, values[1]);
    auc.naive = auc_with_failures(options.sweep.thresholds, values[2]);
    score.auc.push_back(auc);
  }
  return score;
}

std::vector<std::pair<double, size_t>> best_map_overlap(const std::vector<Frame>& map,
                                                        const std::vector<Frame>& queries,
                                                        const OverlapOptions& overlap,
                                                        int threads) {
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
  parallel_for(queries.size(), threads, 64, [&](size_t begin, size_t end, int) {
    for (size_t q = begin; q < end; ++q) {
      const PreparedCamera query = scorer.prepare(queries[q].camera, queries[q].world_from_cam);
      const double reach = query.sphere_radius + max_radius;
      const double x = query.sphere_centre.x();
      const auto lo = std::lower_bound(xs.begin(), xs.end(), x - reach) - xs.begin();
      const auto hi = std::upper_bound(xs.begin(), xs.end(), x + reach) - xs.begin();
      double top = 0.0;
      size_t top_frame = map.size();
      for (auto k = lo; k < hi; ++k) {
        const size_t m = order[static_cast<size_t>(k)];
        if (!scorer.may_overlap(prepared[m], query)) continue;
        const double s = scorer.score(prepared[m], query);
        if (s > top || (s == top && s > 0 && m < top_frame)) {
          top = s;
          top_frame = m;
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

AbsoluteScore score_absolute(const std::vector<std::pair<size_t, Rigid3>>& predicted,
                             const std::vector<Frame>& map, const std::vector<Frame>& queries,
                             const OverlapOptions& overlap, const AbsoluteScoreOptions& options) {
  if (map.empty()) throw InputError("rpr score: the map (train split) has no frames");
  if (queries.empty()) throw InputError("rpr score: the test split has no frames");
  // The naive model: the mean map pose.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<Eigen::Quaterniond> rotations;
  for (const Frame& f : map) {
    centre += f.world_from_cam.translation;
    rotations.push_back(f.world_from_cam.rotation);
  }
  const Rigid3 naive(chordal_mean(rotations), centre / static_cast<double>(map.size()));

  const std::vector<std::pair<double, size_t>> best =
      best_map_overlap(map, queries, overlap, options.threads);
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
  std::vector<double> given_t, given_r, inv_t, inv_r;
  for (const auto& [q, cam_from_world] : predicted) {
    AbsoluteQuery& a = score.queries[q];
    a.predicted = true;
    a.estimate = cam_from_world.inverse();
    given_t.push_back(translation_error(a.truth, a.estimate));
    given_r.push_back(rotation_error_deg(a.truth, a.estimate));
    inv_t.push_back(translation_error(a.truth, cam_from_world));
    inv_r.push_back(rotation_error_deg(a.truth, cam_from_world));
  }
  score.median_t = median(given_t);
  score.median_r = median(given_r);
  score.inverted_median_t = median(inv_t);
  score.inverted_median_r = median(inv_r);

  std::vector<double> thresholds = {0.0};
  thresholds.insert(thresholds.end(), options.thresholds.begin(), options.thresholds.end());
  for (const double tau : thresholds) {
    AbsoluteRow row;
    row.threshold = tau;
    std::vector<double> mt, mr, pt, pr, pnt, pnr, nt, nr, ct, cr;
    for (const AbsoluteQuery& a : score.queries) {
      if (a.overlap < tau) continue;
      ++row.queries;
      const double naive_t = translation_error(a.truth, a.naive);
      const double naive_r = rotation_error_deg(a.truth, a.naive);
      nt.push_back(naive_t);
      nr.push_back(naive_r);
      ct.push_back(translation_error(a.truth, a.closest));
      cr.push_back(rotation_error_deg(a.truth, a.closest));
      if (a.predicted) {
        ++row.predicted;
        const double et = translation_error(a.truth, a.estimate);
        const double er = rotation_error_deg(a.truth, a.estimate);
        mt.push_back(et);
        mr.push_back(er);
        pt.push_back(et);
        pr.push_back(er);
        pnt.push_back(naive_t);
        pnr.push_back(naive_r);
      } else {
        mt.push_back(kInf);
        mr.push_back(kInf);
      }
    }
    row.model = absolute_metrics(mt, mr, nt, nr, options.within);
    row.model_predicted = absolute_metrics(pt, pr, pnt, pnr, options.within);
    row.naive = absolute_metrics(nt, nr, nt, nr, options.within);
    row.closest_map_frame = absolute_metrics(ct, cr, nt, nr, options.within);
    score.rows.push_back(row);
  }
  // AUCs over the configured thresholds (rows 1..).
  for (const std::string& metric : score.auc_metrics) {
    std::vector<double> values[3];
    for (size_t r = 1; r < score.rows.size(); ++r) {
      const AbsoluteRow& row = score.rows[r];
      const AbsoluteMetrics* entries[3] = {&row.model, &row.naive, &row.closest_map_frame};
      for (int e = 0; e < 3; ++e) {
        const AbsoluteMetrics& m = *entries[e];
        const double v = metric == "median_t"   ? m.median_t
                         : metric == "median_r" ? m.median_r
                         : metric == "mase_t"   ? m.mase_t
                                                : m.mase_r;
        values[e].push_back(row.queries ? v : NAN);
      }
    }
    score.auc.push_back({area_under_curve(options.thresholds, values[0]),
                         area_under_curve(options.thresholds, values[1]),
                         area_under_curve(options.thresholds, values[2])});
  }
  return score;
}

bool other_convention_fits_better(double median_t, double median_r, double inverted_median_t,
                                  double inverted_median_r) {
  const auto drops = [](double given, double inverted) {
    return std::isfinite(given) && std::isfinite(inverted) && inverted * 5.0 < given;
  };
  return drops(median_t, inverted_median_t) || drops(median_r, inverted_median_r);
}

}  // namespace rpr
