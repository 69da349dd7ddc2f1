#include "protocol/score_report.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>

#include "data/pose_codec.h"
#include "eval/sweep_report.h"
#include "metrics/sweep.h"
#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"
#include "util/npy.h"

namespace rpr {

namespace {

struct Entry {
  const char* key;
  const char* label;
  AbsoluteMetrics AbsoluteRow::*metrics;
};

const Entry kEntries[] = {
    {"model", "predictions (missing = failure)", &AbsoluteRow::model},
    {"model_predicted", "predictions (predicted queries only)", &AbsoluteRow::model_predicted},
    {"naive", "naive (mean map pose)", &AbsoluteRow::naive},
    {"closest_map_frame", "closest map frame (most-overlapping map image)",
     &AbsoluteRow::closest_map_frame},
};

// The map-free metrics as keys of an entry's JSON object (null: unavailable).
void add_mapfree_json(const MapFreeMetrics& m, nlohmann::json* entry) {
  for (const FieldMetricDefinition& d : mapfree_definitions()) {
    (*entry)[d.key] = number_json(mapfree_value(m, d.key));
  }
}

void add_pose_auc_json(const PoseAuc& a, nlohmann::json* entry) {
  for (const FieldMetricDefinition& d : pose_auc_definitions()) {
    (*entry)[d.key] = number_json(pose_auc_value(a, d.key));
  }
}

// The markdown table of the field's metrics, one row per metric, one column per entry.
std::string field_table_markdown(const std::vector<std::string>& entries,
                                 const std::vector<const MapFreeMetrics*>& mapfree,
                                 const std::vector<const PoseAuc*>& pose_auc) {
  std::ostringstream md;
  md << "| field metric |";
  for (const std::string& e : entries) md << " " << e << " |";
  md << "\n|---|";
  for (size_t i = 0; i < entries.size(); ++i) md << "---:|";
  md << "\n";
  const auto cell = [](const FieldMetricDefinition& d, double v) {
    if (std::isnan(v)) return std::string("n/a");
    return d.unit == "fraction" ? fraction_text(v) : format_metric(v);
  };
  for (const FieldMetricDefinition& d : mapfree_definitions()) {
    md << "| `" << d.key << "` " << d.label << (d.unit == "fraction" ? "" : " (" + d.unit + ")");
    for (const MapFreeMetrics* m : mapfree) md << " | " << cell(d, mapfree_value(*m, d.key));
    md << " |\n";
  }
  if (!pose_auc.empty()) {
    for (const FieldMetricDefinition& d : pose_auc_definitions()) {
      md << "| `" << d.key << "` " << d.label;
      for (const PoseAuc* a : pose_auc) md << " | " << cell(d, pose_auc_value(*a, d.key));
      md << " |\n";
    }
  }
  return md.str() + "\n";
}

std::string metric_text(double value) {
  return std::isinf(value) ? "inf (failures)" : format_metric(value);
}

nlohmann::json score_json(const AbsoluteScore& score, const AbsoluteScoreOptions& options,
                          const ScoreReportInfo& info) {
  nlohmann::json json;
  json["kind"] = "absolute";
  json["scene"] = info.scene;
  json["config"] = info.config;
  json["predictions"] = info.predictions;
  json["protocol"] = info.protocol;
  json["thresholds"] = options.thresholds;
  json["rows"] = nlohmann::json::array();
  for (const AbsoluteRow& row : score.rows) {
    nlohmann::json r = {
        {"threshold", row.threshold}, {"queries", row.queries}, {"predicted", row.predicted}};
    for (const Entry& e : kEntries)
      r[e.key] = absolute_metrics_json(row.*e.metrics, options.within);
    json["rows"].push_back(r);
  }
  for (const AbsoluteAuc& a : score.auc) {
    json["auc"][a.key] = {{"model", number_json(a.model)},
                          {"naive", number_json(a.naive)},
                          {"closest_map_frame", number_json(a.closest_map_frame)}};
  }
  return json;
}

std::string score_csv(const AbsoluteScore& score, const AbsoluteScoreOptions& options) {
  std::ostringstream csv;
  csv << "threshold,model,queries,median_t,mean_t,median_r,mean_r";
  for (const auto& [m, d] : options.within) csv << ",within_" << within_key(m, d);
  csv << ",mase_t,mase_r";
  for (const FieldMetricDefinition& d : mapfree_definitions()) csv << ',' << d.key;
  csv << '\n';
  for (const AbsoluteRow& row : score.rows) {
    for (const Entry& e : kEntries) {
      const AbsoluteMetrics& m = row.*e.metrics;
      csv << csv_number(row.threshold) << ',' << e.key << ',' << m.queries << ','
          << csv_number(m.median_t) << ',' << csv_number(m.mean_t) << ',' << csv_number(m.median_r)
          << ',' << csv_number(m.mean_r);
      for (double w : m.within) csv << ',' << csv_number(w);
      csv << ',' << csv_number(m.mase_t) << ',' << csv_number(m.mase_r);
      for (const FieldMetricDefinition& d : mapfree_definitions()) {
        csv << ',' << csv_number(mapfree_value(m.mapfree, d.key));
      }
      csv << '\n';
    }
  }
  return csv.str();
}

std::string auc_csv_text(const AbsoluteScore& score) {
  std::ostringstream csv;
  csv << "metric,model,naive,closest_map_frame\n";
  for (const AbsoluteAuc& a : score.auc) {
    csv << a.key << ',' << csv_number(a.model) << ',' << csv_number(a.naive) << ','
        << csv_number(a.closest_map_frame) << '\n';
  }
  return csv.str();
}

std::string overview_markdown(const AbsoluteScore& score) {
  std::ostringstream md;
  md << "| overlap >= | queries | predicted | median e_t model (m) | naive | closest map frame "
        "| median e_R model (deg) | naive | closest map frame | MASE t model | closest | MASE R "
        "model | closest |\n|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const AbsoluteRow& row : score.rows) {
    md << "| " << (row.threshold == 0 ? std::string("all") : format_metric(row.threshold)) << " | "
       << row.queries << " | " << row.predicted << " | ";
    if (row.queries == 0) {
      md << "n/a | n/a | n/a | n/a | n/a | n/a | n/a | n/a | n/a | n/a |\n";
      continue;
    }
    md << metric_text(row.model.median_t) << " | " << format_metric(row.naive.median_t) << " | "
       << format_metric(row.closest_map_frame.median_t) << " | " << metric_text(row.model.median_r)
       << " | " << format_metric(row.naive.median_r) << " | "
       << format_metric(row.closest_map_frame.median_r) << " | " << metric_text(row.model.mase_t)
       << " | " << format_metric(row.closest_map_frame.mase_t) << " | "
       << metric_text(row.model.mase_r) << " | " << format_metric(row.closest_map_frame.mase_r)
       << " |\n";
  }
  return md.str();
}

std::string row_tables_markdown(const AbsoluteScore& score, const AbsoluteScoreOptions& options) {
  std::ostringstream md;
  for (const AbsoluteRow& row : score.rows) {
    md << "### "
       << (row.threshold == 0 ? std::string("all queries")
                              : "overlap >= " + format_metric(row.threshold))
       << "\n\n"
       << row.queries << " queries, " << row.predicted << " predicted.\n\n";
    if (row.queries == 0) continue;
    md << "| entry | median e_t (m) | mean e_t (m) | median e_R (deg) | mean e_R (deg)";
    for (const auto& [m, d] : options.within) md << " | within " << m << " m, " << d << " deg";
    md << " | MASE t | MASE R |\n|---|---:|---:|---:|---:";
    for (size_t i = 0; i < options.within.size(); ++i) md << "|---:";
    md << "|---:|---:|\n";
    for (const Entry& e : kEntries) {
      const AbsoluteMetrics& m = row.*e.metrics;
      md << "| " << e.label << " | " << metric_text(m.median_t) << " | " << metric_text(m.mean_t)
         << " | " << metric_text(m.median_r) << " | " << metric_text(m.mean_r);
      for (double w : m.within) md << " | " << fraction_text(w);
      md << " | " << metric_text(m.mase_t) << " | " << metric_text(m.mase_r) << " |\n";
    }
    md << "\n"
       << field_table_markdown({"model", "model_predicted", "naive", "closest_map_frame"},
                               {&row.model.mapfree, &row.model_predicted.mapfree,
                                &row.naive.mapfree, &row.closest_map_frame.mapfree},
                               {});
  }
  return md.str();
}

std::string draw_errors(ReportWriter& writer, const AbsoluteScore& score) {
  std::ostringstream dat;
  dat << "# tau model_median_t naive_median_t closest_median_t model_median_r naive_median_r "
         "closest_median_r model_mase_t closest_mase_t model_mase_r closest_mase_r\n";
  for (size_t r = 1; r < score.rows.size(); ++r) {
    const AbsoluteRow& row = score.rows[r];
    const auto v = [&](double x) { return dat_number(row.queries ? x : NAN); };
    dat << dat_number(row.threshold) << ' ' << v(row.model_predicted.median_t) << ' '
        << v(row.naive.median_t) << ' ' << v(row.closest_map_frame.median_t) << ' '
        << v(row.model_predicted.median_r) << ' ' << v(row.naive.median_r) << ' '
        << v(row.closest_map_frame.median_r) << ' ' << v(row.model_predicted.mase_t) << ' '
        << v(row.closest_map_frame.mase_t) << ' ' << v(row.model_predicted.mase_r) << ' '
        << v(row.closest_map_frame.mase_r) << '\n';
  }
  writer.write_plot_data("absolute.dat", dat.str());
  std::ostringstream s;
  const auto line = [](int column, const char* colour, const char* title) {
    return str_cat("'absolute.dat' using 1:", column, " with linespoints lw 2 pt 7 lc rgb '",
                   colour, "' title '", title, "'");
  };
  s << gnuplot_terminal(1500, 500) << "set output 'absolute_errors.png'\n"
    << "set datafile missing 'NaN'\nset grid\nset key top right font ',9'\nset xrange [0:1]\n"
    << "set yrange [0:*]\nset xlabel 'overlap threshold tau (queries with overlap >= tau)'\n"
    << "set multiplot layout 1,3 title 'Absolute pose errors vs the query overlap with the map "
       "(predicted queries)'\n"
    << "set title 'median e_t'\nset ylabel 'metres'\nplot " << line(2, kModelColour, "predictions")
    << ", " << line(3, kNaiveColour, "naive") << ", " << line(4, "#2a7f3f", "closest map frame")
    << "\nset title 'median e_R'\nset ylabel 'degrees'\nplot "
    << line(5, kModelColour, "predictions") << ", " << line(6, kNaiveColour, "naive") << ", "
    << line(7, "#2a7f3f", "closest map frame") << "\nset title 'MASE (naive = 1)'\nset ylabel ''\n"
    << "set arrow 1 from 0,1 to 1,1 nohead dt 3 lc rgb '#606060'\nplot "
    << line(8, kModelColour, "MASE t predictions") << ", "
    << line(9, "#2a7f3f", "MASE t closest map frame") << ", "
    << "'absolute.dat' using 1:10 with linespoints lw 2 pt 5 dt 2 lc rgb '" << kModelColour
    << "' title 'MASE R predictions', 'absolute.dat' using 1:11 with linespoints lw 2 pt 5 dt 2 "
       "lc rgb '#2a7f3f' title 'MASE R closest map frame'\nunset multiplot\n";
  return writer.figure("absolute_errors", s.str());
}

// ---- relative files ----

struct RelativeEntry {
  const char* key;
  const char* label;
  MetricReport RelativeRow::*metrics;
  MapFreeMetrics RelativeRow::*mapfree;
  PoseAuc RelativeRow::*pose_auc;
};

const RelativeEntry kRelativeEntries[] = {
    {"model", "predictions (missing = failure)", &RelativeRow::model, &RelativeRow::model_mapfree,
     &RelativeRow::model_pose_auc},
    {"model_predicted", "predictions (predicted pairs only)", &RelativeRow::model_predicted,
     &RelativeRow::model_predicted_mapfree, &RelativeRow::model_predicted_pose_auc},
    {"naive", "naive (t_bar)", &RelativeRow::naive, &RelativeRow::naive_mapfree,
     &RelativeRow::naive_pose_auc},
};

size_t entry_pairs(const RelativeRow& row, const RelativeEntry& e) {
  return e.metrics == &RelativeRow::model_predicted ? row.predicted : row.pairs;
}

std::string relative_value_text(const MetricDefinition& d, double value) {
  if (std::isinf(value)) return "inf (failures)";
  return d.unit == "fraction" ? fraction_text(value) : format_metric(value);
}

std::string translation_note(TranslationMode mode) {
  return mode == TranslationMode::kMetric
             ? "metric: e_t = |t - t_hat| in metres"
             : "direction: e_t = the angle between the true and predicted translation "
               "directions, in degrees (not metres); MAPE t and MAPSE t do not apply (empty); "
               "MASE t = sum of angles / sum of the naive direction's angles; pairs with a true "
               "|t| below the MAPE epsilon are left out of the t metrics (mape_t_excluded), "
               "predictions with |t_hat| below it score 180 deg (zero_predictions)";
}

nlohmann::json relative_json(const RelativeScore& score, const RelativeScoreOptions& options,
                             const std::vector<MetricDefinition>& defs,
                             const NaivePrediction& naive, const ScoreReportInfo& info) {
  nlohmann::json json;
  json["kind"] = "relative";
  json["scene"] = info.scene;
  json["config"] = info.config;
  json["predictions"] = info.predictions;
  json["convention"] = info.convention;
  json["translation"] = to_string(score.translation);
  json["translation_unit"] = translation_unit(score.translation);
  json["translation_note"] = translation_note(score.translation);
  json["missing_rule"] =
      "model: every ground-truth pair of the protocol, a missing prediction is a failure "
      "(e_t = e_R = inf: within no threshold; mean, MAPE, MASE, MAPSE null); model_predicted: "
      "the predicted pairs only";
  json["naive"] = pose_json(naive.translation, naive.rotation);
  json["naive"]["source"] = info.naive_source;
  json["pairs_source"] = info.pairs_source;
  json["protocol"] = info.protocol;
  json["mase_reference"] = to_string(options.sweep.mase_reference);
  json["thresholds"] = options.sweep.thresholds;
  json["metric_epsilon"] = options.sweep.metrics.epsilon;
  nlohmann::json within = nlohmann::json::array();
  const auto pairs = score.translation == TranslationMode::kMetric
                         ? options.sweep.metrics.thresholds
                         : direction_within(options.sweep.metrics.thresholds);
  for (const auto& [t, r] : pairs) within.push_back({t, r});
  json["within_thresholds"] = within;
  json["within_units"] = {translation_unit(score.translation), "deg"};
  json["rows"] = nlohmann::json::array();
  for (const RelativeRow& row : score.rows) {
    nlohmann::json r;
    r["threshold"] = row.threshold;
    r["pairs"] = row.pairs;
    r["predicted"] = row.predicted;
    r["missing"] = row.pairs - row.predicted;
    r["subspace_diameter"] = number_json(row.subspace_diameter);
    r["reference"] = pose_json(row.reference.translation, row.reference.rotation);
    if (score.translation == TranslationMode::kDirection) {
      r["zero_predictions"] = row.zero_predictions;
    }
    for (const RelativeEntry& e : kRelativeEntries) {
      r[e.key] = metrics_json(defs, row.*e.metrics, entry_pairs(row, e) > 0);
      add_mapfree_json(row.*e.mapfree, &r[e.key]);
      add_pose_auc_json(row.*e.pose_auc, &r[e.key]);
    }
    json["rows"].push_back(r);
  }
  for (const RelativeAuc& a : score.auc) {
    json["auc"][a.key] = {{"model", number_json(a.model)},
                          {"model_predicted", number_json(a.model_predicted)},
                          {"naive", number_json(a.naive)},
                          {"points", a.points}};
  }
  return json;
}

std::string relative_csv(const RelativeScore& score, const std::vector<MetricDefinition>& defs) {
  std::ostringstream csv;
  std::string header = sweep_csv_header(defs);
  header.pop_back();  // its '\n'
  csv << header;
  for (const FieldMetricDefinition& d : mapfree_definitions()) csv << ',' << d.key;
  for (const FieldMetricDefinition& d : pose_auc_definitions()) csv << ',' << d.key;
  csv << '\n';
  for (const RelativeRow& row : score.rows) {
    for (const RelativeEntry& e : kRelativeEntries) {
      const size_t n = entry_pairs(row, e);
      csv << csv_number(row.threshold) << ',' << e.key << ',' << n << ','
          << csv_number(row.subspace_diameter);
      for (const MetricDefinition& d : defs) {
        csv << ',' << csv_number(n ? d.value(row.*e.metrics) : NAN);
      }
      for (const FieldMetricDefinition& d : mapfree_definitions()) {
        csv << ',' << csv_number(mapfree_value(row.*e.mapfree, d.key));
      }
      for (const FieldMetricDefinition& d : pose_auc_definitions()) {
        csv << ',' << csv_number(pose_auc_value(row.*e.pose_auc, d.key));
      }
      csv << '\n';
    }
  }
  return csv.str();
}

std::string relative_auc_csv(const RelativeScore& score) {
  std::ostringstream csv;
  csv << "metric,model,model_predicted,naive,points\n";
  for (const RelativeAuc& a : score.auc) {
    csv << a.key << ',' << csv_number(a.model) << ',' << csv_number(a.model_predicted) << ','
        << csv_number(a.naive) << ',' << a.points << '\n';
  }
  return csv.str();
}

std::string relative_tables_markdown(const RelativeScore& score,
                                     const RelativeScoreOptions& options,
                                     const std::vector<MetricDefinition>& defs) {
  std::ostringstream md;
  for (const RelativeRow& row : score.rows) {
    md << "### overlap >= " << format_metric(row.threshold) << "\n\n"
       << row.pairs << " ground-truth pairs, " << row.predicted << " predicted, "
       << row.pairs - row.predicted << " missing (failures in 'model')";
    if (row.pairs == 0) {
      md << ": every metric is n/a.\n\n";
      continue;
    }
    md << "; subspace diameter " << format_metric(row.subspace_diameter) << " m";
    if (row.naive.translation.excluded > 0) {
      md << "; " << row.naive.translation.excluded << " pairs with |t| < "
         << options.sweep.metrics.epsilon << " left out of "
         << (score.translation == TranslationMode::kMetric ? "MAPE t" : "every t metric");
    }
    if (row.zero_predictions > 0) {
      md << "; " << row.zero_predictions << " predictions with |t_hat| < "
         << options.sweep.metrics.epsilon << " scored 180 deg";
    }
    md << ".\n\n| metric | model | model (predicted pairs) | naive |\n|---|---:|---:|---:|\n";
    for (const MetricDefinition& d : defs) {
      md << "| " << d.label << (d.unit == "m" || d.unit == "deg" ? " (" + d.unit + ")" : "");
      for (const RelativeEntry& e : kRelativeEntries) {
        md << " | "
           << (entry_pairs(row, e) ? relative_value_text(d, d.value(row.*e.metrics)) : "n/a");
      }
      md << " |\n";
    }
    md << "\n"
       << field_table_markdown(
              {"model", "model_predicted", "naive"},
              {&row.model_mapfree, &row.model_predicted_mapfree, &row.naive_mapfree},
              {&row.model_pose_auc, &row.model_predicted_pose_auc, &row.naive_pose_auc});
  }
  return md.str();
}

}  // namespace

nlohmann::json relative_score_summary_json(const std::string& predictions,
                                           RelativeConvention convention, TranslationMode mode,
                                           const ResolvedPredictions& resolved,
                                           const RelativeJoin& join, size_t ground_truth_pairs,
                                           const RelativeScore& score,
                                           const std::vector<std::string>& warnings) {
  nlohmann::json json;
  json["format"] = "relative";
  json["convention"] = to_string(convention);
  json["translation"] = to_string(mode);
  json["translation_unit"] = translation_unit(mode);
  json["predictions"] = predictions;
  json["lines"] = resolved.relative.size() + resolved.invalid.size();
  json["matched"] = join.predictions.size();
  json["outside_sweep"] = join.outside;
  json["missing"] = join.missing.size();
  json["invalid"] = resolved.invalid.size();
  json["invalid_lines"] = resolved.invalid;
  json["ground_truth_pairs"] = ground_truth_pairs;
  json["warnings"] = warnings;
  nlohmann::json per_threshold = nlohmann::json::array();
  for (const RelativeRow& row : score.rows) {
    per_threshold.push_back(
        {{"threshold", row.threshold},
         {"predicted", row.predicted},
         {"missing", row.pairs - row.predicted},
         {"coverage", row.pairs ? static_cast<double>(row.predicted) / row.pairs : 0.0}});
  }
  json["coverage"] = per_threshold;
  return json;
}

nlohmann::json absolute_score_summary_json(const std::string& predictions, size_t queries,
                                           const ResolvedPredictions& resolved,
                                           const std::vector<std::string>& warnings) {
  nlohmann::json json;
  json["format"] = "absolute";
  json["predictions"] = predictions;
  json["queries"] = queries;
  json["matched"] = resolved.absolute.size();
  json["missing"] = queries - resolved.absolute.size();
  json["invalid"] = resolved.invalid.size();
  json["invalid_lines"] = resolved.invalid;
  json["warnings"] = warnings;
  return json;
}

void write_score_summary(const std::string& dir, const nlohmann::json& summary) {
  write_text_atomic(join_path(dir, "score.json"), summary.dump(1) + "\n");
}

nlohmann::json absolute_metrics_json(const AbsoluteMetrics& m,
                                     const std::vector<std::pair<double, double>>& within) {
  nlohmann::json j = {{"queries", m.queries},
                      {"median_t", number_json(m.median_t)},
                      {"mean_t", number_json(m.mean_t)},
                      {"median_r", number_json(m.median_r)},
                      {"mean_r", number_json(m.mean_r)},
                      {"mase_t", number_json(m.mase_t)},
                      {"mase_r", number_json(m.mase_r)}};
  for (size_t i = 0; i < within.size() && i < m.within.size(); ++i) {
    j["within_" + within_key(within[i].first, within[i].second)] = number_json(m.within[i]);
  }
  add_mapfree_json(m.mapfree, &j);
  return j;
}

void write_absolute_predictions_npy(const std::string& path, const AbsoluteScore& score) {
  std::vector<NpyField> fields = {
      {"query", "<u4"}, {"overlap", "<f8"}, {"closest_map", "<u4"}, {"predicted", "<u1"}};
  for (const std::string prefix : {"true_", "model_", "naive_", "closest_"}) {
    for (const char* name : kPoseValueNames) fields.push_back({prefix + name, "<f8"});
  }
  constexpr size_t kRecord = 4 + 8 + 4 + 1 + 4 * kPoseValues * 8;
  static_assert(kRecord == 4 + 8 + 4 + 1 + sizeof(double[4][kPoseValues]), "packed layout");
  NpyRecordWriter file(path, fields, score.queries.size());
  std::vector<char> record(kRecord);
  for (const AbsoluteQuery& a : score.queries) {
    char* p = record.data();
    const uint32_t query = frame_index_u32(a.query, path + ": query");
    const uint32_t closest = frame_index_u32(a.closest_map, path + ": closest map frame");
    const uint8_t predicted = a.predicted ? 1 : 0;
    std::memcpy(p, &query, 4);
    std::memcpy(p + 4, &a.overlap, 8);
    std::memcpy(p + 12, &closest, 4);
    std::memcpy(p + 16, &predicted, 1);
    double poses[4][kPoseValues];
    encode_pose(a.truth, poses[0]);
    encode_pose(a.estimate, poses[1]);
    if (!a.predicted) std::fill(poses[1], poses[1] + kPoseValues, NAN);
    encode_pose(a.naive, poses[2]);
    encode_pose(a.closest, poses[3]);
    std::memcpy(p + 17, poses, sizeof(poses));
    file.write(record.data(), kRecord);
  }
  file.commit();
}

ReportFiles write_absolute_score_report(const std::string& dir, const AbsoluteScore& score,
                                        const AbsoluteScoreOptions& options,
                                        const ScoreReportInfo& info) {
  ReportWriter writer(dir, info.plots);
  writer.write("metrics.json", score_json(score, options, info).dump(1) + "\n");
  writer.write("metrics.csv", score_csv(score, options));
  writer.write("auc.csv", auc_csv_text(score));
  const std::string errors_png = writer.plots() ? draw_errors(writer, score) : "";
  std::ostringstream md;
  md << "# Scored predictions" << (info.scene.empty() ? "" : ": " + info.scene) << "\n\n"
     << "- predictions: `" << info.predictions << "` (absolute, world-to-camera)\n"
     << "- config: " << (info.config.empty() ? "built-in defaults" : "`" + info.config + "`")
     << "\n- map: the train split; queries: " << score.queries.size()
     << " test frames, each with its highest frustum overlap with a map frame\n"
     << "- naive: the mean map pose (mean camera centre, chordal mean rotation); MASE = sum of "
        "the entry's errors / sum of the naive model's on the same queries\n"
     << "- closest map frame: the pose of the map image that overlaps the query most (does the "
        "method beat returning the nearest map image?)\n\n";
  for (const std::string& w : info.warnings) md << "**Warning:** " << w << "\n\n";
  md << "## Overview\n\n"
     << overview_markdown(score) << "\n"
     << markdown_image("absolute errors vs threshold", errors_png);
  md << "## AUC over the thresholds\n\n| metric | predictions | naive | closest map frame |\n"
     << "|---|---:|---:|---:|\n";
  for (const AbsoluteAuc& a : score.auc) {
    md << "| " << a.key << " | " << metric_text(a.model) << " | " << format_metric(a.naive) << " | "
       << format_metric(a.closest_map_frame) << " |\n";
  }
  md << "\n## Every metric per threshold\n\n" << row_tables_markdown(score, options);
  md << "## Files\n\n- `metrics.json`, `metrics.csv`, `auc.csv`: the tables above\n"
     << "- `predictions.npy`: one record per query (overlap, truth, prediction, naive, closest "
        "map frame; world_from_cam, tx ty tz qw qx qy qz)\n- `score.json`: matched, missing and "
        "invalid predictions\n";
  return writer.finish(md.str(), {});
}

std::string relative_overview_markdown(const RelativeScore& score) {
  const std::string u = translation_unit(score.translation);
  std::ostringstream md;
  md << "| overlap >= | pairs | predicted | median e_t model (" << u
     << ") | predicted only | naive "
     << "| median e_R model (deg) | predicted only | naive | MASE t model | predicted only | naive "
        "| MASE R model | predicted only | naive |\n"
     << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const RelativeRow& row : score.rows) {
    md << "| " << format_metric(row.threshold) << " | " << row.pairs << " | " << row.predicted;
    const auto cells = [&](const std::function<double(const MetricReport&)>& value) {
      for (const RelativeEntry& e : kRelativeEntries) {
        md << " | "
           << (entry_pairs(row, e) ? metric_text(value(row.*e.metrics)) : std::string("n/a"));
      }
    };
    cells([](const MetricReport& m) { return m.median_t; });
    cells([](const MetricReport& m) { return m.median_r; });
    cells([](const MetricReport& m) { return m.translation.mase_l1; });
    cells([](const MetricReport& m) { return m.rotation.mase_l1; });
    md << " |\n";
  }
  return md.str();
}

ReportFiles write_relative_score_report(const std::string& dir, const RelativeScore& score,
                                        const RelativeScoreOptions& options,
                                        const std::vector<PairPrediction>& predictions,
                                        const NaivePrediction& naive, const ScoreReportInfo& info) {
  ReportWriter writer(dir, info.plots);
  const std::vector<MetricDefinition> defs =
      relative_metric_definitions(options.sweep.metrics, score.translation);
  writer.write("metrics.json", relative_json(score, options, defs, naive, info).dump(1) + "\n");
  writer.write("metrics.csv", relative_csv(score, defs));
  writer.write("auc.csv", relative_auc_csv(score));
  SweepFigures figures;
  if (score.translation == TranslationMode::kMetric) {
    figures = draw_sweep_figures(writer, sweep_thresholds(predictions, naive, options.sweep), defs);
  }
  std::ostringstream md;
  md << "# Scored predictions" << (info.scene.empty() ? "" : ": " + info.scene) << "\n\n"
     << "- predictions: `" << info.predictions << "` (relative, " << info.convention << ")\n"
     << "- config: " << (info.config.empty() ? "built-in defaults" : "`" + info.config + "`")
     << "\n- pairs: " << info.pairs_source << "\n- naive model: " << info.naive_source
     << "\n- translation error: " << translation_note(score.translation)
     << "\n- rows: `model` scores every ground-truth pair of the protocol, a pair without a "
        "prediction is a failure (infinite errors: within no threshold, and the mean, MAPE, "
        "MASE and MAPSE of a threshold with a missing pair are infinite); `model_predicted` "
        "scores only the predicted pairs (rpr eval's sweep on them); `naive` every pair\n\n";
  for (const std::string& w : info.warnings) md << "**Warning:** " << w << "\n\n";
  md << "## Overview\n\n" << relative_overview_markdown(score) << "\n";
  if (score.translation == TranslationMode::kMetric) {
    md << "Figures: the predicted pairs only (model_predicted vs the naive model on them).\n\n"
       << markdown_image("translation errors vs threshold", figures.errors_translation)
       << markdown_image("rotation errors vs threshold", figures.errors_rotation)
       << markdown_image("subspace diameter", figures.subspace_diameter);
  }
  md << "## Area under the curve over the thresholds\n\n| metric | model | model (predicted "
        "pairs) | naive | thresholds with pairs |\n|---|---:|---:|---:|---:|\n";
  for (size_t i = 0; i < defs.size() && i < score.auc.size(); ++i) {
    const RelativeAuc& a = score.auc[i];
    md << "| " << defs[i].label
       << (defs[i].unit == "m" || defs[i].unit == "deg" ? " (" + defs[i].unit + ")" : "") << " | "
       << metric_text(a.model) << " | " << metric_text(a.model_predicted) << " | "
       << metric_text(a.naive) << " | " << a.points << " |\n";
  }
  for (size_t i = defs.size(); i < score.auc.size(); ++i) {
    const RelativeAuc& a = score.auc[i];
    md << "| `" << a.key << "` | " << metric_text(a.model) << " | "
       << metric_text(a.model_predicted) << " | " << metric_text(a.naive) << " | " << a.points
       << " |\n";
  }
  md << "\n## Every metric per threshold\n\n" << relative_tables_markdown(score, options, defs);
  md << "## Files\n\n- `metrics.json`, `metrics.csv`, `auc.csv`: the tables above\n"
     << "- `predictions.npy`: one record per predicted pair (eval/predictions.h's layout)\n"
     << "- `score.json`: matched, missing, outside and invalid predictions, coverage per "
        "threshold\n";
  return writer.finish(md.str(), {});
}

}  // namespace rpr
