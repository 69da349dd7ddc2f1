#include "eval/eval_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "data/pair_plots.h"
#include "data/pair_stats.h"
#include "eval/sweep_report.h"
#include "util/error.h"
#include "util/gnuplot.h"

namespace rpr {

namespace {

constexpr size_t kScatterPoints = 3000;

nlohmann::json eval_json(const SweepResult& sweep, const SweepOptions& options,
                         const std::vector<MetricDefinition>& defs, size_t pairs,
                         const NaivePrediction& naive, const EvalReportInfo& info) {
  nlohmann::json json;
  json["scene"] = info.scene;
  json["config"] = info.config;
  json["checkpoint"] = info.checkpoint;
  json["model"] = info.model;
  json["naive"] = pose_json(naive.translation, naive.rotation);
  json["naive"]["source"] = info.naive_source;
  json["pairs_source"] = info.pairs_source;
  json["protocol"] = info.protocol;
  json["pairs"] = pairs;
  json["skipped_pairs"] = info.skipped_pairs;
  json["missing_images"] = info.missing_images;
  json["mase_reference"] = to_string(options.mase_reference);
  json["thresholds"] = options.thresholds;
  json["metric_epsilon"] = options.metrics.epsilon;
  nlohmann::json within = nlohmann::json::array();
  for (const auto& [m, d] : options.metrics.thresholds) within.push_back({m, d});
  json["within_thresholds"] = within;
  json["rows"] = nlohmann::json::array();
  for (const ThresholdRow& row : sweep.rows) {
    nlohmann::json r;
    r["threshold"] = row.threshold;
    r["pairs"] = row.pairs;
    r["subspace_diameter"] = number_json(row.subspace_diameter);
    r["reference"] = pose_json(row.reference.translation, row.reference.rotation);
    r["model"] = metrics_json(defs, row.model, row.pairs > 0);
    r["naive"] = metrics_json(defs, row.naive, row.pairs > 0);
    json["rows"].push_back(r);
  }
  json["auc"] = auc_json(sweep);
  json["timing"] = {
      {"images", info.images},
      {"descriptor_seconds", info.descriptor_seconds},
      {"decode_seconds", info.decode_seconds},
      {"pairs_per_second", info.decode_seconds > 0 ? number_json(pairs / info.decode_seconds)
                                                   : nlohmann::json(nullptr)}};
  return json;
}

std::string scatter_dat(const std::vector<PairPrediction>& predictions, size_t max_points) {
  std::ostringstream out;
  out << "# true tx ty tz, model tx ty tz, naive tx ty tz\n";
  const size_t step = std::max<size_t>(1, (predictions.size() + max_points - 1) / max_points);
  for (size_t i = 0; i < predictions.size(); i += step) {
    const PairPrediction& p = predictions[i];
    for (const Rigid3* pose : {&p.truth, &p.model, &p.naive}) {
      for (int k = 0; k < 3; ++k) out << dat_number(pose->translation[k]) << ' ';
    }
    out << '\n';
  }
  return out.str();
}

std::string scatter_script(size_t pairs, size_t shown) {
  std::ostringstream s;
  s << gnuplot_terminal(1500, 700) << "set output 'translation_scatter.png'\n"
    << "set multiplot layout 1,2 title "
    << gnuplot_quote(str_cat("Relative translations anchor_from_query: true vs predicted (", shown,
                             " of ", pairs, " pairs)"))
    << "\n"
    << "set title 'true (blue) and predicted (red) t, naive t_bar (black)'\n"
    << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset zlabel 'z (m)' rotate parallel\n"
    << "set view 60,35\nset ticslevel 0\nset grid\nset key top left font ',9'\n"
    << "splot 'scatter.dat' using 1:2:3 with points pt 7 ps 0.6 lc rgb '#801f5fa8' title 'true t', "
       "'scatter.dat' using 4:5:6 with points pt 7 ps 0.6 lc rgb '#80d0392b' title 'model t', "
       "'scatter.dat' every ::0::0 using 7:8:9 with points pt 9 ps 3 lc rgb 'black' title 'naive "
       "t_bar'\n"
    << "set title 'predicted vs true, per component (diagonal = perfect)'\n"
    << "set xlabel 'true component (m)'\nset ylabel 'predicted component (m)'\nset size ratio -1\n"
    << "plot 'scatter.dat' using 1:4 with points pt 7 ps 0.4 lc rgb '#c0392b' title 'x', "
       "'scatter.dat' using 2:5 with points pt 7 ps 0.4 lc rgb '#27ae60' title 'y', "
       "'scatter.dat' using 3:6 with points pt 7 ps 0.4 lc rgb '#2e6fba' title 'z', "
       "x with lines dt 2 lc rgb '#606060' title 'y = x'\n"
    << "unset multiplot\n";
  return s.str();
}

// The figures about the pairs and predictions (the sweep's own come from sweep_report.h).
struct PairFigures {
  std::string scatter;
  std::string histogram;
};

PairFigures draw_pair_figures(ReportWriter& writer, const std::vector<PairPrediction>& predictions,
                              const SweepOptions& options, const EvalReportInfo& info) {
  PairFigures figures;
  if (!writer.plots()) return figures;
  if (!predictions.empty()) {
    writer.write_plot_data("scatter.dat", scatter_dat(predictions, kScatterPoints));
    const size_t step =
        std::max<size_t>(1, (predictions.size() + kScatterPoints - 1) / kScatterPoints);
    figures.scatter =
        writer.figure("translation_scatter",
                      scatter_script(predictions.size(), (predictions.size() + step - 1) / step));
  }
  PairSet set;
  set.info.scene = info.scene.empty() ? "test pairs" : info.scene + " (test x train)";
  set.pairs.resize(predictions.size());
  for (size_t i = 0; i < predictions.size(); ++i) {
    set.pairs[i].score = static_cast<float>(predictions[i].score);
    set_label(&set.pairs[i], predictions[i].truth);
  }
  try {
    writer.add_file(plot_overlap_histogram({compute_pair_stats(set, options.thresholds)},
                                           writer.plots_dir(), "pair_histogram"));
    figures.histogram = "plots/pair_histogram.png";
  } catch (const InputError& e) {
    writer.warn(str_cat("figure pair_histogram.png not drawn: ", e.what()));
  }
  return figures;
}

std::string eval_markdown(const std::string& dir, const SweepResult& sweep,
                          const SweepOptions& options, size_t pairs, const NaivePrediction& naive,
                          const EvalReportInfo& info, const SweepFigures& sweep_figures,
                          const PairFigures& pair_figures) {
  std::ostringstream md;
  md << "# Relative pose evaluation" << (info.scene.empty() ? "" : ": " + info.scene) << "\n\n"
     << "- checkpoint: `" << info.checkpoint << "`\n"
     << "- model: `" << info.model << "`\n"
     << "- naive model: " << info.naive_source << "; predicts t_bar = ("
     << format_metric(naive.translation.x()) << ", " << format_metric(naive.translation.y()) << ", "
     << format_metric(naive.translation.z()) << ") m\n"
     << "- config: " << (info.config.empty() ? "built-in defaults" : "`" + info.config + "`")
     << "\n"
     << "- pairs: " << pairs << " test x train pairs (" << info.pairs_source << ")";
  if (info.skipped_pairs > 0) {
    md << "; " << info.skipped_pairs << " pairs skipped because " << info.missing_images.size()
       << " frames have no image (missing_images.txt)";
  }
  md << "\n- MASE / MAPSE reference t_bar: "
     << (options.mase_reference == MaseReference::kTrain
             ? "the naive model (mean of the training labels); the naive model scores 1 by "
               "construction"
             : "the mean label of the pairs evaluated at each threshold")
     << "\n- inference: " << info.images << " images through the backbone in "
     << seconds_text(info.descriptor_seconds) << ", the decoder on " << pairs
     << " pairs (both models) in " << seconds_text(info.decode_seconds) << "\n\n";
  md << "Lower is better for every metric except the \"within\" fractions. MASE and MAPSE below 1 "
        "mean better than the naive model on the same pairs; unlike median and mean errors they do "
        "not shrink just because a high threshold keeps only nearby pairs.\n\n";
  md << "## Overview\n\n"
     << sweep_overview_markdown(sweep) << "\n"
     << markdown_image("translation errors vs threshold", sweep_figures.errors_translation)
     << markdown_image("rotation errors vs threshold", sweep_figures.errors_rotation);
  md << "## Area under the curve (over the thresholds " << options.thresholds.front() << " .. "
     << options.thresholds.back() << ")\n\n"
     << auc_markdown(sweep, options) << "\n"
     << markdown_image("AUC comparison", sweep_figures.auc);
  md << "## Pairs\n\n"
     << markdown_image("pair histogram", pair_figures.histogram)
     << markdown_image("subspace diameter", sweep_figures.subspace_diameter);
  if (!pair_figures.scatter.empty()) {
    md << "## Predicted relative translations\n\n"
       << markdown_image("translation scatter", pair_figures.scatter);
  }
  md << "## Every metric per threshold\n\n" << sweep_tables_markdown(sweep, options);
  md << "## Files\n\n"
     << "- `metrics.json`, `metrics.csv`: every metric per threshold, model and naive; `auc.csv`\n"
     << "- `predictions.npy`, `predictions.csv`: one row per pair (anchor, query, score, true "
        "t/q, model t/q, naive t/q); `/usr/bin/python3 tools/recompute_metrics.py "
     << dir << "` recomputes the metrics from them\n"
     << "- `plots/`: the figures with their gnuplot data (.dat) and scripts (.gp)\n";
  return md.str();
}

}  // namespace

ReportFiles write_eval_report(const std::string& dir, const SweepResult& sweep,
                              const SweepOptions& options,
                              const std::vector<PairPrediction>& predictions,
                              const NaivePrediction& naive, const EvalReportInfo& info) {
  ReportWriter writer(dir, info.plots);
  const std::vector<MetricDefinition> defs = metric_definitions(options.metrics);
  writer.write("metrics.json",
               eval_json(sweep, options, defs, predictions.size(), naive, info).dump(1) + "\n");
  writer.write("metrics.csv", sweep_csv_header(defs) + sweep_csv_rows(sweep, defs));
  writer.write("auc.csv", auc_csv(sweep));
  const SweepFigures sweep_figures = draw_sweep_figures(writer, sweep, defs);
  const PairFigures pair_figures = draw_pair_figures(writer, predictions, options, info);
  return writer.finish(eval_markdown(dir, sweep, options, predictions.size(), naive, info,
                                     sweep_figures, pair_figures),
                       info.missing_images);
}

}  // namespace rpr
