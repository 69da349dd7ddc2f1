// Relative scoring (the header comment of protocol/score.h). Each ground-truth pair's terms are
// computed once, in parallel: its truth's magnitudes and its errors against the model and the
// naive model (metrics/metrics.h), its direction errors and the field's VCRE and pose-AUC error
// (protocol/field_metrics.h). Each (threshold, entry) then sums the terms of its pairs, so a
// protocol of millions of pairs costs one pass per row instead of recomputing every pair.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "eval/predictions.h"
#include "protocol/score.h"
#include "util/parallel.h"

namespace rpr {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint32_t kMissing = std::numeric_limits<uint32_t>::max();

// One ground-truth pair of the join, as every row needs it.
struct PairTerms {
  float score = 0.0f;  // the pair file's float (PairPrediction holds the same value as a double)
  uint32_t prediction = kMissing;  // index into RelativeJoin::predictions; kMissing: a failure
  TruthTerms truth;
  PoseErrorTerms naive;           // the naive pose against the truth
  double naive_direction = NAN;   // direction mode: angle(t, t_bar) (NaN: no direction)
  double naive_vcre = NAN;        // metric mode, with the query's camera
  double naive_pose_error = NAN;  // the pose-AUC error of the naive pose
};

// A predicted pair's own terms.
struct PredictionTerms {
  PoseErrorTerms errors;
  double direction = NAN;       // direction mode: angle(t, t_hat); 180 when |t_hat| < epsilon
  bool zero_direction = false;  // |t_hat| < epsilon (direction mode)
  double vcre = NAN, pose_error = NAN;
};

struct JoinTerms {
  std::vector<PairTerms> pairs;  // the join's predictions, then its missing pairs
  std::vector<PredictionTerms> predictions;
};

Rigid3 truth_of(const RelativeJoin& join, size_t i) {
  const size_t predicted = join.predictions.size();
  return i < predicted ? join.predictions[i].truth
                       : canonical_pose(join.missing[i - predicted].anchor_from_query());
}

uint32_t query_of(const RelativeJoin& join, size_t i) {
  const size_t predicted = join.predictions.size();
  return i < predicted ? join.predictions[i].query : join.missing[i - predicted].query;
}

JoinTerms join_terms(const RelativeJoin& join, const Rigid3& naive_pose,
                     const RelativeScoreOptions& options) {
  const bool direction = options.translation == TranslationMode::kDirection;
  const double eps = options.sweep.metrics.epsilon;
  const Eigen::Vector3d naive_euler = pose_euler_deg(naive_pose);
  const size_t predicted = join.predictions.size();
  JoinTerms terms;
  terms.pairs.resize(predicted + join.missing.size());
  terms.predictions.resize(predicted);
  parallel_for(terms.pairs.size(), options.threads, 4096, [&](size_t begin, size_t end, int) {
    for (size_t i = begin; i < end; ++i) {
      const Rigid3 truth = truth_of(join, i);
      const Eigen::Vector3d euler = pose_euler_deg(truth);
      const uint32_t query = query_of(join, i);
      const Camera* camera =
          !direction && query < join.query_cameras.size() ? &join.query_cameras[query] : nullptr;
      PairTerms& p = terms.pairs[i];
      p.score = i < predicted ? static_cast<float>(join.predictions[i].score)
                              : join.missing[i - predicted].score;
      p.truth = truth_terms(truth, euler);
      p.naive = pose_error_terms(truth, euler, naive_pose, naive_euler);
      if (direction)
        p.naive_direction = direction_error_deg(truth.translation, naive_pose.translation, eps);
      if (camera) p.naive_vcre = vcre_px(truth, naive_pose, *camera);
      p.naive_pose_error = pose_auc_error_deg(truth, naive_pose, eps);
      if (i >= predicted) continue;
      p.prediction = static_cast<uint32_t>(i);
      const Rigid3& model = join.predictions[i].model;
      PredictionTerms& m = terms.predictions[i];
      m.errors = pose_error_terms(truth, euler, model, pose_euler_deg(model));
      if (direction) {
        m.direction = direction_error_deg(truth.translation, model.translation, eps);
        if (std::isnan(m.direction) && truth.translation.norm() >= eps) {
          m.direction = 180.0;
          m.zero_direction = true;
        }
      }
      if (camera) m.vcre = vcre_px(truth, model, *camera);
      m.pose_error = pose_auc_error_deg(truth, model, eps);
    }
  });
  return terms;
}

// t_bar of a row's entries: the training naive pose (MaseReference::kTrain, the precomputed
// naive terms) or a fit on the row's pairs (kEvaluated, each pair's terms computed against it).
struct Reference {
  NaivePrediction naive;
  bool precomputed = true;
  Rigid3 pose;
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();
};

Reference train_reference(const NaivePrediction& naive) {
  Reference r;
  r.naive = naive;
  return r;
}

Reference evaluated_reference(const NaivePrediction& fitted) {
  Reference r;
  r.naive = fitted;
  r.precomputed = false;
  r.pose.rotation = fitted.rotation;  // as fit_naive gave it (compute_metrics' t_bar)
  r.pose.translation = fitted.translation;
  r.euler = pose_euler_deg(r.pose);
  return r;
}

enum class Entry { kModel, kModelPredicted, kNaive };

// What one (threshold, entry) yields.
struct EntryScore {
  MetricReport metrics;
  MapFreeMetrics mapfree;
  PoseAuc pose_auc;
  size_t zero_predictions = 0;
};

// The metrics of one entry over the pairs with score >= tau (see the header comment for the
// failures of missing pairs and for direction mode).
EntryScore score_entry(const RelativeJoin& join, const JoinTerms& terms, Entry entry, double tau,
                       const Reference& reference, const RelativeScoreOptions& options,
                       size_t expected_pairs) {
  const bool direction = options.translation == TranslationMode::kDirection;
  const double eps = options.sweep.metrics.epsilon;
  MetricOptions metric_options = options.sweep.metrics;
  if (direction) metric_options.thresholds = direction_within(metric_options.thresholds);
  MetricAccumulator sums(metric_options, expected_pairs);
  // Direction mode: the translation angle of the pairs with a true direction.
  std::vector<double> angle_t;
  std::vector<std::pair<double, double>> angle_errors;  // (angle t, e_R) of those pairs
  double sum_t = 0.0, sum_naive_t = 0.0;
  size_t excluded = 0, missing = 0;
  MapFreeAccumulator field(1);  // the missing pairs are counted (add_missing)
  PoseAucAccumulator pose_errors;
  EntryScore out;
  const PoseErrorTerms failure{kInf, kInf, kInf, kInf, kInf};
  for (size_t i = 0; i < terms.pairs.size(); ++i) {
    const PairTerms& p = terms.pairs[i];
    if (p.score < tau) continue;
    const bool predicted = p.prediction != kMissing;
    if (entry == Entry::kModelPredicted && !predicted) continue;
    const PredictionTerms* m = predicted ? &terms.predictions[p.prediction] : nullptr;
    PoseErrorTerms reference_terms = p.naive;
    double reference_direction = p.naive_direction;
    if (!reference.precomputed) {
      const Rigid3 truth = truth_of(join, i);
      reference_terms =
          pose_error_terms(truth, pose_euler_deg(truth), reference.pose, reference.euler);
      if (direction) {
        reference_direction =
            direction_error_deg(truth.translation, reference.naive.translation, eps);
      }
    }
    const PoseErrorTerms* errors = &failure;
    double angle = kInf;
    FieldQuery query;
    double pose_error = p.truth.t_l2 >= eps ? kInf : NAN;
    if (entry == Entry::kNaive) {
      errors = &p.naive;
      angle = std::isnan(p.naive_direction) ? 180.0 : p.naive_direction;
      query.estimated = true;
      query.vcre = p.naive_vcre;
      pose_error = p.naive_pose_error;
    } else if (m) {
      errors = &m->errors;
      angle = m->direction;
      query.estimated = true;
      query.vcre = m->vcre;
      query.confidence =
          p.prediction < join.confidence.size() ? join.confidence[p.prediction] : NAN;
      pose_error = m->pose_error;
    } else {
      ++missing;
    }
    if (query.estimated) {
      query.e_t = errors->e_t;
      query.e_r = errors->e_r;
    }
    sums.add(p.truth, *errors, reference_terms);
    if (direction) {
      if (!(p.truth.t_l2 >= eps)) {
        ++excluded;
      } else {
        angle_t.push_back(angle);
        angle_errors.emplace_back(angle, errors->e_r);
        sum_t += angle;
        sum_naive_t += reference_direction;
        if (m && entry == Entry::kModelPredicted && m->zero_direction) ++out.zero_predictions;
      }
    } else if (query.estimated) {
      field.add(query);
    }
    pose_errors.add(pose_error);
  }
  MetricReport& r = out.metrics;
  r = sums.report();
  if (missing > 0) {
    for (NormalisedMetrics* n : {&r.translation, &r.rotation}) {
      n->mape_l1 = n->mape_l2 = n->mase_l1 = n->mase_l2 = n->mapse_l1 = n->mapse_l2 = kInf;
    }
  }
  if (direction) {
    r.median_t = median(angle_t);
    r.mean_t = mean(angle_t);
    r.within.clear();
    for (const auto& [t_max, r_max] : metric_options.thresholds) {
      size_t inside = 0;
      for (const auto& [et, er] : angle_errors) inside += et <= t_max && er <= r_max;
      r.within.push_back(angle_errors.empty() ? NAN
                                              : static_cast<double>(inside) / angle_errors.size());
    }
    NormalisedMetrics& n = r.translation;
    n.mape_l1 = n.mape_l2 = n.mapse_l1 = n.mapse_l2 = n.naive_mape_l1 = n.naive_mape_l2 = NAN;
    n.excluded = excluded;
    // NaN when t_bar has no direction (sum_naive_t is NaN) or every pair is excluded.
    n.mase_l1 = n.mase_l2 = angle_t.empty() || !(sum_naive_t > 0) ? NAN : sum_t / sum_naive_t;
  } else {
    field.add_missing(missing);
    out.mapfree = field.metrics();
  }
  out.pose_auc = pose_errors.result();
  return out;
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

// The counts and t_bar of each threshold's row, before its entries are scored.
RelativeRow row_frame(const RelativeJoin& join, const JoinTerms& terms,
                      const NaivePrediction& naive, double tau,
                      const RelativeScoreOptions& options) {
  RelativeRow row;
  row.threshold = tau;
  for (const PairTerms& p : terms.pairs) {
    if (p.score < tau) continue;
    ++row.pairs;
    row.predicted += p.prediction != kMissing ? 1 : 0;
  }
  row.reference = row.reference_predicted = naive;
  if (options.sweep.mase_reference == MaseReference::kEvaluated) {
    std::vector<Rigid3> truth, truth_predicted;
    for (size_t i = 0; i < terms.pairs.size(); ++i) {
      if (terms.pairs[i].score < tau) continue;
      truth.push_back(truth_of(join, i));
      if (terms.pairs[i].prediction != kMissing) truth_predicted.push_back(truth.back());
    }
    if (!truth.empty()) row.reference = fit_naive(truth);
    if (!truth_predicted.empty()) row.reference_predicted = fit_naive(truth_predicted);
  }
  return row;
}

}  // namespace

RelativeScore score_relative(const RelativeJoin& join, const NaivePrediction& naive,
                             const RelativeScoreOptions& options) {
  options.sweep.check();
  RelativeScore score;
  score.translation = options.translation;
  const Rigid3 naive_pose = canonical_pose(naive.as_pose());
  const JoinTerms terms = join_terms(join, naive_pose, options);
  const bool evaluated = options.sweep.mase_reference == MaseReference::kEvaluated;
  for (const double tau : options.sweep.thresholds) {
    score.rows.push_back(row_frame(join, terms, naive, tau, options));
  }
  // Every (threshold, entry) is independent: two at a time on two cores.
  const size_t rows = score.rows.size();
  std::vector<EntryScore> entries(rows * 3);
  parallel_for(entries.size(), options.threads, 1, [&](size_t begin, size_t end, int) {
    for (size_t job = begin; job < end; ++job) {
      const RelativeRow& row = score.rows[job / 3];
      const Entry entry = static_cast<Entry>(job % 3);
      const NaivePrediction& t_bar =
          entry == Entry::kModelPredicted ? row.reference_predicted : row.reference;
      const Reference reference = evaluated ? evaluated_reference(t_bar) : train_reference(t_bar);
      const size_t expected = entry == Entry::kModelPredicted ? row.predicted : row.pairs;
      entries[job] = score_entry(join, terms, entry, row.threshold, reference, options, expected);
    }
  });
  for (size_t k = 0; k < rows; ++k) {
    RelativeRow& row = score.rows[k];
    EntryScore& model = entries[3 * k];
    EntryScore& predicted = entries[3 * k + 1];
    EntryScore& naive_entry = entries[3 * k + 2];
    row.model = std::move(model.metrics);
    row.model_predicted = std::move(predicted.metrics);
    row.naive = std::move(naive_entry.metrics);
    row.zero_predictions = predicted.zero_predictions;
    row.subspace_diameter = row.pairs ? row.naive.subspace_diameter : NAN;
    row.model_mapfree = model.mapfree;
    row.model_predicted_mapfree = predicted.mapfree;
    row.naive_mapfree = naive_entry.mapfree;
    row.model_pose_auc = model.pose_auc;
    row.model_predicted_pose_auc = predicted.pose_auc;
    row.naive_pose_auc = naive_entry.pose_auc;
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

}  // namespace rpr
