#include "protocol/score.h"

#include <algorithm>
#include <cmath>
#include <functional>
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

uint32_t frame_index_u32(size_t index, const std::string& what) {
  if (index > std::numeric_limits<uint32_t>::max()) {
    throw InputError(str_cat(what, ": frame index ", index, " does not fit the 32-bit index of ",
                             "pair and prediction files (at most ",
                             std::numeric_limits<uint32_t>::max(), ")"));
  }
  return static_cast<uint32_t>(index);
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
        p.anchor = frame_index_u32(a, e.where + ": anchor");
        p.query = frame_index_u32(q, e.where + ": query");
        p.anchor_from_query =
            convention == RelativeConvention::kAnchorFromQuery ? e.pose : e.pose.inverse();
        p.confidence = e.confidence;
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
        out.absolute.push_back({q, e.pose, e.confidence});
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
    join.confidence.push_back(predicted[it->second].confidence);
  }
  join.outside = static_cast<size_t>(std::count(used.begin(), used.end(), false));
  join.median_t = median(e_t);
  join.median_r = median(e_r);
  join.inverted_median_t = median(inv_t);
  join.inverted_median_r = median(inv_r);
  return join;
}

TranslationMode parse_translation_mode(const std::string& text) {
  if (text == "metric") return TranslationMode::kMetric;
  if (text == "direction") return TranslationMode::kDirection;
  throw ConfigError(str_cat("translation must be metric or direction (got '", text, "')"));
}

std::string to_string(TranslationMode mode) {
  return mode == TranslationMode::kMetric ? "metric" : "direction";
}

std::string translation_unit(TranslationMode mode) {
  return mode == TranslationMode::kMetric ? "m" : "deg";
}

void check_translation_mode(TranslationMode mode, PoseFileFormat format, const std::string& file) {
  if (mode == TranslationMode::kDirection && format == PoseFileFormat::kAbsolute) {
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
                                                          TranslationMode mode) {
  if (mode == TranslationMode::kMetric) return metric_definitions(metrics);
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

// rpr's metrics of one entry over `truth` and its predictions (nullptr: missing, a failure),
// against `reference` (the t_bar of MASE / MAPSE); see the header comment for both modes.
MetricReport relative_entry_report(const std::vector<Rigid3>& truth,
                                   const std::vector<const Rigid3*>& predicted,
                                   const NaivePrediction& reference,
                                   const RelativeScoreOptions& options, size_t* zero_predictions) {
  const bool direction = options.translation == TranslationMode::kDirection;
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

namespace {

// The field's view of one pair, computed once: the model's and the naive model's FieldQuery
// and pose-AUC error (protocol/field_metrics.h).
struct PairField {
  double score = 0.0;
  bool predicted = false;
  FieldQuery model, naive;
  double model_error = NAN, naive_error = NAN;
};

std::vector<PairField> pair_fields(const RelativeJoin& join, const Rigid3& naive_pose,
                                   double epsilon) {
  const auto camera = [&](uint32_t query) -> const Camera* {
    return query < join.query_cameras.size() ? &join.query_cameras[query] : nullptr;
  };
  std::vector<PairField> out;
  for (size_t i = 0; i < join.predictions.size(); ++i) {
    const PairPrediction& p = join.predictions[i];
    PairField f;
    f.score = p.score;
    f.predicted = true;
    const double confidence = i < join.confidence.size() ? join.confidence[i] : NAN;
    f.model = field_query(p.truth, &p.model, camera(p.query), confidence);
    f.naive = field_query(p.truth, &naive_pose, camera(p.query), NAN);
    f.model_error = pose_auc_error_deg(p.truth, p.model, epsilon);
    f.naive_error = pose_auc_error_deg(p.truth, naive_pose, epsilon);
    out.push_back(f);
  }
  for (const PairRecord& record : join.missing) {
    PairField f;
    f.score = record.score;
    const Rigid3 truth = canonical_pose(record.anchor_from_query());
    f.model = field_query(truth, nullptr, nullptr, NAN);
    f.naive = field_query(truth, &naive_pose, camera(record.query), NAN);
    const double error = pose_auc_error_deg(truth, truth, epsilon);  // NaN: no direction
    f.model_error = std::isnan(error) ? NAN : kInf;
    f.naive_error = pose_auc_error_deg(truth, naive_pose, epsilon);
    out.push_back(f);
  }
  return out;
}

// The field's metrics of one threshold's row (header comment of score.h).
void add_field_metrics(const std::vector<PairField>& fields, TranslationMode mode,
                       RelativeRow* row) {
  std::vector<FieldQuery> model, model_predicted, naive;
  std::vector<double> model_errors, model_predicted_errors, naive_errors;
  for (const PairField& f : fields) {
    if (f.score < row->threshold) continue;
    model.push_back(f.model);
    naive.push_back(f.naive);
    model_errors.push_back(f.model_error);
    naive_errors.push_back(f.naive_error);
    if (f.predicted) {
      model_predicted.push_back(f.model);
      model_predicted_errors.push_back(f.model_error);
    }
  }
  if (mode == TranslationMode::kMetric) {
    row->model_mapfree = mapfree_metrics(model, 1);
    row->model_predicted_mapfree = mapfree_metrics(model_predicted, 1);
    row->naive_mapfree = mapfree_metrics(naive, 1);
  }
  row->model_pose_auc = pose_auc_of(model_errors);
  row->model_predicted_pose_auc = pose_auc_of(model_predicted_errors);
  row->naive_pose_auc = pose_auc_of(naive_errors);
}

// The rows of one threshold: every pair in the join's order, the predicted ones, then the
// missing ones.
RelativeRow relative_row(const RelativeJoin& join, const NaivePrediction& naive,
                         const Rigid3& naive_pose, double tau,
                         const RelativeScoreOptions& options) {
  RelativeRow row;
  row.threshold = tau;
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
  row.model = relative_entry_report(truth, model, row.reference, options, nullptr);
  row.model_predicted = relative_entry_report(
      truth_predicted, model_predicted, row.reference_predicted, options, &row.zero_predictions);
  row.naive = relative_entry_report(truth, naive_poses, row.reference, options, nullptr);
  row.subspace_diameter = truth.empty() ? NAN : row.naive.subspace_diameter;
  return row;
}

// The AUC over the thresholds of one metric of the three entries.
RelativeAuc relative_auc(const std::string& key, const std::vector<RelativeRow>& rows,
                         const std::vector<double>& thresholds,
                         const std::function<double(const RelativeRow&, int)>& value) {
  RelativeAuc auc;
  auc.key = key;
  std::vector<double> values[3];
  for (const RelativeRow& row : rows) {
    values[0].push_back(row.pairs ? value(row, 0) : NAN);
    values[1].push_back(row.predicted ? value(row, 1) : NAN);
    values[2].push_back(row.pairs ? value(row, 2) : NAN);
    auc.points += row.pairs ? 1 : 0;
  }
  auc.model = auc_with_failures(thresholds, values[0]);
  auc.model_predicted = auc_with_failures(thresholds, values[1]);
  auc.naive = auc_with_failures(thresholds, values[2]);
  return auc;
}

}  // namespace

RelativeScore score_relative(const RelativeJoin& join, const NaivePrediction& naive,
                             const RelativeScoreOptions& options) {
  options.sweep.check();
  RelativeScore score;
  score.translation = options.translation;
  const Rigid3 naive_pose = canonical_pose(naive.as_pose());
  const std::vector<PairField> fields =
      pair_fields(join, naive_pose, options.sweep.metrics.epsilon);
  for (const double tau : options.sweep.thresholds) {
    RelativeRow row = relative_row(join, naive, naive_pose, tau, options);
    add_field_metrics(fields, options.translation, &row);
    score.rows.push_back(std::move(row));
  }
  const std::vector<double>& thresholds = options.sweep.thresholds;
  for (const MetricDefinition& def :
       relative_metric_definitions(options.sweep.metrics, options.translation)) {
    score.auc.push_back(
        relative_auc(def.key, score.rows, thresholds, [&](const RelativeRow& row, int entry) {
          const MetricReport* reports[3] = {&row.model, &row.model_predicted, &row.naive};
          return def.value(*reports[entry]);
        }));
  }
  for (const FieldMetricDefinition& def : mapfree_definitions()) {
    score.auc.push_back(
        relative_auc(def.key, score.rows, thresholds, [&](const RelativeRow& row, int entry) {
          const MapFreeMetrics* m[3] = {&row.model_mapfree, &row.model_predicted_mapfree,
                                        &row.naive_mapfree};
          return mapfree_value(*m[entry], def.key);
        }));
  }
  for (const FieldMetricDefinition& def : pose_auc_definitions()) {
    score.auc.push_back(
        relative_auc(def.key, score.rows, thresholds, [&](const RelativeRow& row, int entry) {
          const PoseAuc* a[3] = {&row.model_pose_auc, &row.model_predicted_pose_auc,
                                 &row.naive_pose_auc};
          return pose_auc_value(*a[entry], def.key);
        }));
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
  void add(double e_t, double e_r, const FieldQuery& f) {
    translation.push_back(e_t);
    rotation.push_back(e_r);
    field.push_back(f);
  }
};

AbsoluteRow absolute_row(const AbsoluteScore& score, const std::vector<Frame>& queries, double tau,
                         const AbsoluteScoreOptions& options) {
  AbsoluteRow row;
  row.threshold = tau;
  QueryErrors model, predicted_only, naive_on_predicted, naive, closest;
  for (const AbsoluteQuery& a : score.queries) {
    if (a.overlap < tau) continue;
    ++row.queries;
    const Camera& camera = queries[a.query].camera;
    const double naive_t = translation_error(a.truth, a.naive);
    const double naive_r = rotation_error_deg(a.truth, a.naive);
    const FieldQuery naive_field = field_query(a.truth, &a.naive, &camera, NAN);
    naive.add(naive_t, naive_r, naive_field);
    closest.add(translation_error(a.truth, a.closest), rotation_error_deg(a.truth, a.closest),
                field_query(a.truth, &a.closest, &camera, NAN));
    if (a.predicted) {
      ++row.predicted;
      const FieldQuery f = field_query(a.truth, &a.estimate, &camera, a.confidence);
      model.add(f.e_t, f.e_r, f);
      predicted_only.add(f.e_t, f.e_r, f);
      naive_on_predicted.add(naive_t, naive_r, naive_field);
    } else {
      model.add(kInf, kInf, field_query(a.truth, nullptr, nullptr, NAN));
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
  if (map.empty()) throw InputError("rpr score: the map (train split) has no frames");
  if (queries.empty()) throw InputError("rpr score: the test split has no frames");
  const Rigid3 naive = mean_map_pose(map);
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
  for (const double tau : thresholds)
    score.rows.push_back(absolute_row(score, queries, tau, options));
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

bool other_convention_fits_better(double median_t, double median_r, double inverted_median_t,
                                  double inverted_median_r) {
  const auto drops = [](double given, double inverted) {
    return std::isfinite(given) && std::isfinite(inverted) && inverted * 5.0 < given;
  };
  return drops(median_t, inverted_median_t) || drops(median_r, inverted_median_r);
}

}  // namespace rpr
