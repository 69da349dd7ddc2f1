#include "eval/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "data/pair_plots.h"
#include "data/pair_stats.h"
#include "eval/metrics.h"
#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"

namespace rpr {

namespace {

constexpr const char* kModelColour = "#1f5fa8";
constexpr const char* kNaiveColour = "#d0392b";
constexpr const char* kPlotsDir = "plots";

nlohmann::json number_json(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string csv_number(double value) {
  if (!std::isfinite(value)) return "";
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

std::string dat_number(double value) {
  if (!std::isfinite(value)) return "NaN";
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.8g", value);
  return buffer;
}

std::string fraction_text(double value) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.1f%%", 100.0 * value);
  return buffer;
}

std::string seconds_text(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f s", seconds);
  return buffer;
}

std::string value_text(const MetricDefinition& def, double value) {
  return def.unit == "fraction" ? fraction_text(value) : format_metric(value);
}

std::string unit_suffix(const MetricDefinition& def) {
  if (def.unit == "m" || def.unit == "deg") return " (" + def.unit + ")";
  return "";
}

// Draws one figure: writes the script and runs gnuplot; on failure records a warning and
// returns "" (the numbers of a report never depend on its figures).
std::string draw(const std::string& plots_dir, const std::string& stem, const std::string& script,
                 ReportFiles* files) {
  const std::string gp = join_path(plots_dir, stem + ".gp");
  write_text_atomic(gp, script);
  files->files.push_back(gp);
  try {
    run_gnuplot(gp);
  } catch (const InputError& e) {
    files->warnings.push_back(str_cat("figure ", stem, ".png not drawn: ", e.what()));
    return "";
  }
  files->files.push_back(join_path(plots_dir, stem + ".png"));
  return join_path(kPlotsDir, stem + ".png");
}

std::string terminal(int width, int height) {
  return str_cat("set terminal pngcairo noenhanced size ", width, ",", height, " font 'sans,11'\n");
}

void write_file(const std::string& path, const std::string& text, ReportFiles* files) {
  write_text_atomic(path, text);
  files->files.push_back(path);
}

// The end of every report: the figure warnings, report.md, and missing_images.txt when frames
// were skipped for want of an image.
void finish_report(const std::string& dir, std::ostringstream& md,
                   const std::vector<std::string>& missing_images, ReportFiles* files) {
  if (!files->warnings.empty()) {
    md << "\n## Warnings\n\n";
    for (const std::string& w : files->warnings) md << "- " << w << "\n";
  }
  files->markdown = join_path(dir, "report.md");
  write_file(files->markdown, md.str(), files);
  if (!missing_images.empty()) {
    std::string list;
    for (const std::string& name : missing_images) list += name + "\n";
    write_file(join_path(dir, "missing_images.txt"), list, files);
  }
}

const MetricDefinition& find_metric(const std::vector<MetricDefinition>& defs,
                                    const std::string& key) {
  for (const MetricDefinition& d : defs) {
    if (d.key == key) return d;
  }
  throw InputError(str_cat("report: unknown metric '", key, "'"));
}

nlohmann::json metrics_json(const std::vector<MetricDefinition>& defs, const MetricReport& report,
                            bool has_pairs) {
  nlohmann::json out = nlohmann::json::object();
  for (const MetricDefinition& d : defs)
    out[d.key] = number_json(has_pairs ? d.value(report) : NAN);
  out["mape_t_excluded"] = report.translation.excluded;
  out["mape_r_excluded"] = report.rotation.excluded;
  return out;
}

nlohmann::json pose_json(const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
  const Eigen::Vector4d wxyz = Rigid3(q, t).quaternion_wxyz();
  return {{"translation", {t.x(), t.y(), t.z()}},
          {"rotation_wxyz", {wxyz[0], wxyz[1], wxyz[2], wxyz[3]}}};
}

// --- Eval figures ---------------------------------------------------------------------------

// sweep.dat: column 1 tau, 2 pairs, 3 diameter, then (model, naive) per metric definition.
std::string sweep_dat(const SweepResult& sweep, const std::vector<MetricDefinition>& defs) {
  std::ostringstream out;
  out << "# tau pairs subspace_diameter";
  for (const MetricDefinition& d : defs) out << ' ' << d.key << "_model " << d.key << "_naive";
  out << '\n';
  for (const ThresholdRow& row : sweep.rows) {
    out << dat_number(row.threshold) << ' ' << row.pairs << ' '
        << dat_number(row.subspace_diameter);
    for (const MetricDefinition& d : defs) {
      out << ' ' << dat_number(row.pairs ? d.value(row.model) : NAN) << ' '
          << dat_number(row.pairs ? d.value(row.naive) : NAN);
    }
    out << '\n';
  }
  return out.str();
}

int model_column(const std::vector<MetricDefinition>& defs, const std::string& key) {
  for (size_t i = 0; i < defs.size(); ++i) {
    if (defs[i].key == key) return 4 + 2 * static_cast<int>(i);
  }
  throw InputError(str_cat("report: unknown metric '", key, "'"));
}

// One panel: model vs naive of the metrics (solid the first, dashed the second, if any).
std::string metric_panel(const std::vector<MetricDefinition>& defs, const std::string& title,
                         const std::vector<std::string>& keys, bool unit_line) {
  std::ostringstream s;
  s << "set title " << gnuplot_quote(title) << "\n";
  s << (unit_line ? "set arrow 1 from 0,1 to 1,1 nohead dt 3 lc rgb '#606060'\n"
                  : "unset arrow 1\n");
  s << "plot ";
  for (size_t k = 0; k < keys.size(); ++k) {
    const int c = model_column(defs, keys[k]);
    const std::string suffix = keys.size() > 1 ? (k == 0 ? " L1" : " L2") : "";
    const std::string dash = k == 0 ? "" : " dt 2";
    if (k > 0) s << ", ";
    s << "'sweep.dat' using 1:" << c << " with linespoints lw 2 pt 7 ps 0.8 lc rgb '"
      << kModelColour << "'" << dash << " title 'model" << suffix << "', "
      << "'sweep.dat' using 1:" << c + 1 << " with linespoints lw 2 pt 5 ps 0.8 lc rgb '"
      << kNaiveColour << "'" << dash << " title 'naive" << suffix << "'";
  }
  s << "\n";
  return s.str();
}

std::string errors_script(const std::vector<MetricDefinition>& defs, const std::string& stem,
                          const std::string& title, const std::string& q, const std::string& unit,
                          const std::string& sixth_panel) {
  std::ostringstream s;
  s << terminal(1500, 900) << "set output '" << stem << ".png'\n"
    << "set datafile missing 'NaN'\nset grid\nset key top right font ',9'\n"
    << "set xlabel 'overlap threshold tau (pairs with overlap >= tau)'\nset xrange [0:1]\n"
    << "set yrange [0:*]\nset multiplot layout 2,3 title " << gnuplot_quote(title) << "\n";
  const std::string e = q == "t" ? "e_t" : "e_R";
  const std::string name = q == "t" ? "t" : "R";
  s << "set ylabel '" << unit << "'\n";
  s << metric_panel(defs, "median " + e, {"median_" + q}, false);
  s << metric_panel(defs, "mean " + e, {"mean_" + q}, false);
  s << "set ylabel ''\n";
  s << metric_panel(defs, "MAPE " + name + " (mean relative error)",
                    {"mape_" + q + "_l1", "mape_" + q + "_l2"}, false);
  s << metric_panel(defs, "MASE " + name + " (1 = no better than naive)",
                    {"mase_" + q + "_l1", "mase_" + q + "_l2"}, true);
  s << metric_panel(defs, "MAPSE " + name + " (1 = no better than naive)",
                    {"mapse_" + q + "_l1", "mapse_" + q + "_l2"}, true);
  s << "unset arrow 1\n" << sixth_panel << "unset multiplot\n";
  return s.str();
}

std::string diameter_panel() {
  std::ostringstream s;
  s << "set title 'subspace diameter and pairs'\nset ylabel 'subspace diameter (m)'\nset yrange "
       "[0:*]\n"
    << "set y2label 'pairs'\nset y2tics\nset ytics nomirror\nset logscale y2\n"
    << "plot 'sweep.dat' using 1:3 with linespoints lw 2 pt 7 lc rgb '#2a7f3f' title 'subspace "
       "diameter', "
       "'sweep.dat' using 1:($2 > 0 ? $2 : NaN) axes x1y2 with linespoints lw 2 pt 5 dt 2 lc rgb "
       "'#707070' title 'pairs'\n"
    << "unset y2tics\nunset y2label\nunset logscale y2\nset ytics mirror\n";
  return s.str();
}

std::string auc_script(const SweepResult& sweep, const std::vector<MetricDefinition>& defs) {
  const std::vector<std::string> keys = {"median_t",  "mean_t",    "median_r",   "mean_r",
                                         "mape_t_l1", "mase_t_l1", "mapse_t_l1", "mape_r_l1",
                                         "mase_r_l1", "mapse_r_l1"};
  std::ostringstream s;
  s << terminal(1600, 800) << "set output 'auc.png'\n"
    << "set multiplot layout 2,5 title 'Area under the curve over the overlap thresholds "
       "(trapezoid rule; lower is better)'\n"
    << "set style fill solid 0.85 border -1\nset boxwidth 0.6\nset xrange [-0.7:1.7]\n"
    << "set xtics ('model' 0, 'naive' 1)\nset grid ytics\nunset key\nset yrange [0:*]\n";
  for (const std::string& key : keys) {
    const MetricDefinition& def = find_metric(defs, key);
    size_t index = 0;
    while (sweep.auc[index].key != key) ++index;
    const MetricAuc& auc = sweep.auc[index];
    s << "set title " << gnuplot_quote("AUC " + def.label + unit_suffix(def)) << "\n";
    if (!std::isfinite(auc.model) || !std::isfinite(auc.naive)) {
      s << "set label 1 'n/a (fewer than 2 thresholds with pairs)' at 0.5,0.5 center\n"
        << "plot '-' using 1:2 with points pt -1 notitle\n0 0\n1 1\ne\nunset label 1\n";
      continue;
    }
    const double top = std::max(auc.model, auc.naive);
    s << "set yrange [0:" << dat_number(top > 0 ? 1.2 * top : 1.0) << "]\n"
      << "plot '-' using 1:2 with boxes lc rgb '" << kModelColour << "', "
      << "'-' using 1:2 with boxes lc rgb '" << kNaiveColour << "', "
      << "'-' using 1:2:3 with labels offset 0,0.8 font ',10'\n"
      << "0 " << dat_number(auc.model) << "\ne\n1 " << dat_number(auc.naive) << "\ne\n"
      << "0 " << dat_number(auc.model) << " \"" << format_metric(auc.model) << "\"\n"
      << "1 " << dat_number(auc.naive) << " \"" << format_metric(auc.naive) << "\"\ne\n"
      << "set yrange [0:*]\n";
  }
  s << "unset multiplot\n";
  return s.str();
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
  s << terminal(1500, 700) << "set output 'translation_scatter.png'\n"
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

}  // namespace

std::string format_metric(double value) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[40];
  const double a = std::abs(value);
  if (a != 0 && (a < 1e-3 || a >= 1e5)) {
    std::snprintf(buffer, sizeof(buffer), "%.3e", value);
  } else if (a >= 100) {
    std::snprintf(buffer, sizeof(buffer), "%.1f", value);
  } else if (a >= 10) {
    std::snprintf(buffer, sizeof(buffer), "%.2f", value);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.4f", value);
  }
  return buffer;
}

std::string sweep_overview_markdown(const SweepResult& sweep) {
  std::ostringstream out;
  out << "| overlap >= | pairs | subspace diameter (m) | median e_t model (m) | median e_t naive "
         "(m) "
         "| median e_R model (deg) | median e_R naive (deg) | MASE t model | MASE t naive "
         "| MASE R model | MASE R naive |\n"
      << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const ThresholdRow& row : sweep.rows) {
    out << "| " << row.threshold << " | " << row.pairs << " | ";
    if (row.pairs == 0) {
      out << "n/a (no test pairs) | n/a | n/a | n/a | n/a | n/a | n/a | n/a | n/a |\n";
      continue;
    }
    out << format_metric(row.subspace_diameter) << " | " << format_metric(row.model.median_t)
        << " | " << format_metric(row.naive.median_t) << " | " << format_metric(row.model.median_r)
        << " | " << format_metric(row.naive.median_r) << " | "
        << format_metric(row.model.translation.mase_l1) << " | "
        << format_metric(row.naive.translation.mase_l1) << " | "
        << format_metric(row.model.rotation.mase_l1) << " | "
        << format_metric(row.naive.rotation.mase_l1) << " |\n";
  }
  return out.str();
}

std::string sweep_tables_markdown(const SweepResult& sweep, const SweepOptions& options) {
  const std::vector<MetricDefinition> defs = metric_definitions(options.metrics);
  std::ostringstream out;
  for (const ThresholdRow& row : sweep.rows) {
    out << "### overlap >= " << row.threshold << "\n\n";
    if (row.pairs == 0) {
      out << "No test pairs at this threshold: every metric is n/a.\n\n"
          << "| pairs | subspace diameter (m) |\n|---:|---:|\n| 0 | n/a |\n\n";
      continue;
    }
    out << row.pairs << " pairs, subspace diameter " << format_metric(row.subspace_diameter)
        << " m";
    if (options.mase_reference == MaseReference::kEvaluated) {
      out << "; MASE/MAPSE against the mean label of these pairs";
    }
    if (row.model.translation.excluded > 0) {
      out << "; MAPE t leaves out " << row.model.translation.excluded << " pairs with |t| < "
          << options.metrics.epsilon;
    }
    out << ".\n\n| metric | model | naive |\n|---|---:|---:|\n";
    for (const MetricDefinition& d : defs) {
      out << "| " << d.label << unit_suffix(d) << " | " << value_text(d, d.value(row.model))
          << " | " << value_text(d, d.value(row.naive)) << " |\n";
    }
    out << "\n";
  }
  return out.str();
}

std::string auc_markdown(const SweepResult& sweep, const SweepOptions& options) {
  const std::vector<MetricDefinition> defs = metric_definitions(options.metrics);
  std::ostringstream out;
  out << "| metric | AUC model | AUC naive | model - naive | thresholds used |\n"
      << "|---|---:|---:|---:|---:|\n";
  for (size_t i = 0; i < defs.size(); ++i) {
    const MetricAuc& a = sweep.auc[i];
    out << "| " << defs[i].label << unit_suffix(defs[i])
        << (defs[i].lower_is_better ? "" : " (higher is better)") << " | " << format_metric(a.model)
        << " | " << format_metric(a.naive) << " | " << format_metric(a.model - a.naive) << " | "
        << a.points << " |\n";
  }
  return out.str();
}

ReportFiles write_eval_report(const std::string& dir, const SweepResult& sweep,
                              const SweepOptions& options,
                              const std::vector<PairPrediction>& predictions,
                              const NaivePrediction& naive, const EvalReportInfo& info) {
  ReportFiles files;
  ensure_directory(dir);
  const std::vector<MetricDefinition> defs = metric_definitions(options.metrics);

  // JSON.
  nlohmann::json json;
  json["scene"] = info.scene;
  json["config"] = info.config;
  json["checkpoint"] = info.checkpoint;
  json["model"] = info.model;
  json["naive"] = pose_json(naive.translation, naive.rotation);
  json["naive"]["source"] = info.naive_source;
  json["pairs_source"] = info.pairs_source;
  json["pairs"] = predictions.size();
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
  json["auc"] = nlohmann::json::object();
  for (const MetricAuc& a : sweep.auc) {
    json["auc"][a.key] = {
        {"model", number_json(a.model)}, {"naive", number_json(a.naive)}, {"points", a.points}};
  }
  json["timing"] = {{"images", info.images},
                    {"descriptor_seconds", info.descriptor_seconds},
                    {"decode_seconds", info.decode_seconds},
                    {"pairs_per_second", info.decode_seconds > 0
                                             ? number_json(predictions.size() / info.decode_seconds)
                                             : nlohmann::json(nullptr)}};
  write_file(join_path(dir, "metrics.json"), json.dump(1) + "\n", &files);

  // CSV.
  std::ostringstream csv;
  csv << "threshold,model,pairs,subspace_diameter";
  for (const MetricDefinition& d : defs) csv << ',' << d.key;
  csv << '\n';
  for (const ThresholdRow& row : sweep.rows) {
    for (const char* which : {"model", "naive"}) {
      const MetricReport& m = which[0] == 'm' ? row.model : row.naive;
      csv << csv_number(row.threshold) << ',' << which << ',' << row.pairs << ','
          << csv_number(row.subspace_diameter);
      for (const MetricDefinition& d : defs) csv << ',' << csv_number(row.pairs ? d.value(m) : NAN);
      csv << '\n';
    }
  }
  write_file(join_path(dir, "metrics.csv"), csv.str(), &files);
  std::ostringstream auc_csv;
  auc_csv << "metric,model,naive,points\n";
  for (const MetricAuc& a : sweep.auc) {
    auc_csv << a.key << ',' << csv_number(a.model) << ',' << csv_number(a.naive) << ',' << a.points
            << '\n';
  }
  write_file(join_path(dir, "auc.csv"), auc_csv.str(), &files);

  // Figures.
  std::string errors_t, errors_r, auc_png, scatter_png, histogram_png, diameter_png;
  if (info.plots) {
    const std::string plots = join_path(dir, kPlotsDir);
    ensure_directory(plots);
    write_file(join_path(plots, "sweep.dat"), sweep_dat(sweep, defs), &files);
    errors_t = draw(plots, "errors_translation",
                    errors_script(defs, "errors_translation",
                                  "Translation error vs overlap threshold: standard (top left) vs "
                                  "normalised metrics, model vs naive",
                                  "t", "metres", diameter_panel()),
                    &files);
    std::ostringstream pairs_panel;
    pairs_panel
        << "set title 'pairs per threshold'\nset ylabel 'pairs'\nset yrange [*:*]\nset logscale y\n"
        << "plot 'sweep.dat' using 1:($2 > 0 ? $2 : NaN) with linespoints lw 2 pt 7 "
           "lc rgb '#707070' title 'pairs with overlap >= tau'\nunset logscale y\n";
    errors_r = draw(plots, "errors_rotation",
                    errors_script(defs, "errors_rotation",
                                  "Rotation error vs overlap threshold (MAPE/MASE/MAPSE on Euler "
                                  "angles), model vs naive",
                                  "r", "degrees", pairs_panel.str()),
                    &files);
    auc_png = draw(plots, "auc", auc_script(sweep, defs), &files);
    constexpr size_t kScatterPoints = 3000;
    if (!predictions.empty()) {
      write_file(join_path(plots, "scatter.dat"), scatter_dat(predictions, kScatterPoints), &files);
      const size_t step =
          std::max<size_t>(1, (predictions.size() + kScatterPoints - 1) / kScatterPoints);
      scatter_png =
          draw(plots, "translation_scatter",
               scatter_script(predictions.size(), (predictions.size() + step - 1) / step), &files);
    }
    std::ostringstream diameter;
    diameter << terminal(900, 600) << "set output 'subspace_diameter.png'\n"
             << "set datafile missing 'NaN'\nset grid\nset key top right\nset xrange [0:1]\n"
             << "set xlabel 'overlap threshold tau'\n"
             << diameter_panel();
    diameter_png = draw(plots, "subspace_diameter", diameter.str(), &files);
    PairSet set;
    set.info.scene = info.scene.empty() ? "test pairs" : info.scene + " (test x train)";
    set.pairs.resize(predictions.size());
    for (size_t i = 0; i < predictions.size(); ++i) {
      set.pairs[i].score = static_cast<float>(predictions[i].score);
      set_label(&set.pairs[i], predictions[i].truth);
    }
    try {
      histogram_png = plot_overlap_histogram({compute_pair_stats(set, options.thresholds)}, plots,
                                             "pair_histogram");
      files.files.push_back(histogram_png);
      histogram_png = join_path(kPlotsDir, "pair_histogram.png");
    } catch (const InputError& e) {
      files.warnings.push_back(str_cat("figure pair_histogram.png not drawn: ", e.what()));
      histogram_png.clear();
    }
  }

  // Markdown.
  std::ostringstream md;
  md << "# Relative pose evaluation" << (info.scene.empty() ? "" : ": " + info.scene) << "\n\n"
     << "- checkpoint: `" << info.checkpoint << "`\n"
     << "- model: `" << info.model << "`\n"
     << "- naive model: " << info.naive_source << "; predicts t_bar = ("
     << format_metric(naive.translation.x()) << ", " << format_metric(naive.translation.y()) << ", "
     << format_metric(naive.translation.z()) << ") m\n"
     << "- config: " << (info.config.empty() ? "built-in defaults" : "`" + info.config + "`")
     << "\n"
     << "- pairs: " << predictions.size() << " test x train pairs (" << info.pairs_source << ")";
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
     << seconds_text(info.descriptor_seconds) << ", the decoder on " << predictions.size()
     << " pairs (both models) in " << seconds_text(info.decode_seconds) << "\n\n";
  md << "Lower is better for every metric except the \"within\" fractions. MASE and MAPSE below 1 "
        "mean better than the naive model on the same pairs; unlike median and mean errors they do "
        "not shrink just because a high threshold keeps only nearby pairs.\n\n";
  md << "## Overview\n\n" << sweep_overview_markdown(sweep) << "\n";
  if (!errors_t.empty()) md << "![translation errors vs threshold](" << errors_t << ")\n\n";
  if (!errors_r.empty()) md << "![rotation errors vs threshold](" << errors_r << ")\n\n";
  md << "## Area under the curve (over the thresholds " << options.thresholds.front() << " .. "
     << options.thresholds.back() << ")\n\n"
     << auc_markdown(sweep, options) << "\n";
  if (!auc_png.empty()) md << "![AUC comparison](" << auc_png << ")\n\n";
  md << "## Pairs\n\n";
  if (!histogram_png.empty()) md << "![pair histogram](" << histogram_png << ")\n\n";
  if (!diameter_png.empty()) md << "![subspace diameter](" << diameter_png << ")\n\n";
  if (!scatter_png.empty()) {
    md << "## Predicted relative translations\n\n![translation scatter](" << scatter_png << ")\n\n";
  }
  md << "## Every metric per threshold\n\n" << sweep_tables_markdown(sweep, options);
  md << "## Files\n\n"
     << "- `metrics.json`, `metrics.csv`: every metric per threshold, model and naive; `auc.csv`\n"
     << "- `predictions.npy`, `predictions.csv`: one row per pair (anchor, query, score, true "
        "t/q, model t/q, naive t/q); `python3 tools/recompute_metrics.py "
     << dir << "` recomputes the metrics from them\n"
     << "- `plots/`: the figures with their gnuplot data (.dat) and scripts (.gp)\n";
  finish_report(dir, md, info.missing_images, &files);
  return files;
}

// --- Reloc ---------------------------------------------------------------------------------

namespace {

struct Estimate {
  std::string key;
  std::string label;
  const RelocSummary* summary;
  Rigid3 RelocQuery::*pose;
};

std::vector<Estimate> estimates(const RelocResult& r) {
  std::vector<Estimate> out = {
      {"retrieval", "retrieval only (anchor pose)", &r.retrieval, &RelocQuery::retrieval},
      {"top1", "model, top-1 anchor", &r.top1, &RelocQuery::top1}};
  if (r.k > 1)
    out.push_back({"fused", str_cat("model, fused top-", r.k), &r.fused, &RelocQuery::fused});
  if (r.has_naive)
    out.push_back({"naive", "naive model, top-1 anchor", &r.naive, &RelocQuery::naive});
  return out;
}

nlohmann::json summary_json(const RelocSummary& s,
                            const std::vector<std::pair<double, double>>& thresholds) {
  nlohmann::json j = {{"count", s.count},
                      {"median_t", number_json(s.median_t)},
                      {"mean_t", number_json(s.mean_t)},
                      {"median_r", number_json(s.median_r)},
                      {"mean_r", number_json(s.mean_r)}};
  for (size_t i = 0; i < thresholds.size() && i < s.within.size(); ++i) {
    j["within_" + within_key(thresholds[i].first, thresholds[i].second)] = number_json(s.within[i]);
  }
  return j;
}

std::string pose_csv(const Rigid3& pose) {
  const Eigen::Vector4d q = pose.quaternion_wxyz();
  return str_cat(csv_number(pose.translation.x()), ',', csv_number(pose.translation.y()), ',',
                 csv_number(pose.translation.z()), ',', csv_number(q[0]), ',', csv_number(q[1]),
                 ',', csv_number(q[2]), ',', csv_number(q[3]));
}

}  // namespace

std::string reloc_summary_markdown(const RelocResult& result,
                                   const std::vector<std::pair<double, double>>& thresholds) {
  std::ostringstream out;
  out << "| estimate | queries | median e_t (m) | median e_R (deg) | mean e_t (m) | mean e_R (deg)";
  for (const auto& [m, d] : thresholds) out << " | within " << m << " m, " << d << " deg";
  out << " |\n|---|---:|---:|---:|---:|---:";
  for (size_t i = 0; i < thresholds.size(); ++i) out << "|---:";
  out << "|\n";
  for (const Estimate& e : estimates(result)) {
    const RelocSummary& s = *e.summary;
    out << "| " << e.label << " | " << s.count << " | " << format_metric(s.median_t) << " | "
        << format_metric(s.median_r) << " | " << format_metric(s.mean_t) << " | "
        << format_metric(s.mean_r);
    for (size_t i = 0; i < thresholds.size(); ++i) {
      out << " | " << fraction_text(i < s.within.size() ? s.within[i] : NAN);
    }
    out << " |\n";
  }
  return out.str();
}

ReportFiles write_reloc_report(const std::string& dir, const RelocResult& result,
                               const RelocOptions& options,
                               const std::vector<std::string>& map_names,
                               const std::vector<std::string>& query_names,
                               const RelocReportInfo& info) {
  ReportFiles files;
  ensure_directory(dir);
  const std::vector<Estimate> list = estimates(result);

  nlohmann::json json;
  json["scene"] = info.scene;
  json["config"] = info.config;
  json["checkpoint"] = info.checkpoint;
  json["naive"] = info.naive_source;
  json["k"] = result.k;
  json["fusion"] = info.fusion;
  json["retrieval_method"] = info.retrieval_method;
  json["map_images"] = map_names.size();
  json["queries"] = result.queries.size();
  json["missing_images"] = info.missing_images;
  for (const Estimate& e : list)
    json["summary"][e.key] = summary_json(*e.summary, options.thresholds);
  json["anchor_overlap"] = {{"median", number_json(result.median_anchor_overlap)},
                            {"mean", number_json(result.mean_anchor_overlap)},
                            {"overlapping_fraction", number_json(result.overlapping_fraction)},
                            {"median_best", number_json(result.median_best_overlap)}};
  write_file(join_path(dir, "reloc.json"), json.dump(1) + "\n", &files);

  std::ostringstream summary_csv;
  summary_csv << "estimate,queries,median_t,median_r,mean_t,mean_r";
  for (const auto& [m, d] : options.thresholds) summary_csv << ",within_" << within_key(m, d);
  summary_csv << '\n';
  for (const Estimate& e : list) {
    const RelocSummary& s = *e.summary;
    summary_csv << e.key << ',' << s.count << ',' << csv_number(s.median_t) << ','
                << csv_number(s.median_r) << ',' << csv_number(s.mean_t) << ','
                << csv_number(s.mean_r);
    for (size_t i = 0; i < options.thresholds.size(); ++i) {
      summary_csv << ',' << csv_number(i < s.within.size() ? s.within[i] : NAN);
    }
    summary_csv << '\n';
  }
  write_file(join_path(dir, "reloc_summary.csv"), summary_csv.str(), &files);

  {
    AtomicFile file(join_path(dir, "queries.csv"), false);
    std::ofstream& out = file.stream();
    out << "query,query_name,anchor,anchor_name,similarity,anchor_overlap,best_overlap,anchors_"
           "topk";
    for (const char* p : {"true", "retrieval", "top1", "fused", "naive"}) {
      for (const char* c : {"tx", "ty", "tz", "qw", "qx", "qy", "qz"}) out << ',' << p << '_' << c;
    }
    for (const Estimate& e : list) out << ',' << e.key << "_e_t," << e.key << "_e_r";
    out << '\n';
    for (const RelocQuery& q : result.queries) {
      std::string topk;
      for (size_t j = 0; j < q.anchors.size(); ++j)
        topk += (j ? " " : "") + std::to_string(q.anchors[j]);
      out << q.query << ',' << (q.query < query_names.size() ? query_names[q.query] : "") << ','
          << q.anchors.front() << ','
          << (q.anchors.front() < map_names.size() ? map_names[q.anchors.front()] : "") << ','
          << csv_number(q.similarity.front()) << ',' << csv_number(q.anchor_overlap) << ','
          << csv_number(q.best_overlap) << ',' << topk << ',' << pose_csv(q.truth) << ','
          << pose_csv(q.retrieval) << ',' << pose_csv(q.top1) << ',' << pose_csv(q.fused) << ','
          << (result.has_naive ? pose_csv(q.naive) : std::string(",,,,,,"));
      for (const Estimate& e : list) {
        out << ',' << csv_number(position_error(q.truth, q.*e.pose)) << ','
            << csv_number(orientation_error_deg(q.truth, q.*e.pose));
      }
      out << '\n';
    }
    file.commit();
    files.files.push_back(join_path(dir, "queries.csv"));
  }

  std::string errors_png, overlap_png;
  if (info.plots && !result.queries.empty()) {
    const std::string plots = join_path(dir, kPlotsDir);
    ensure_directory(plots);
    // Error CDFs: sorted errors of each estimate.
    std::ostringstream cdf;
    cdf << "# fraction";
    for (const Estimate& e : list) cdf << ' ' << e.key << "_e_t " << e.key << "_e_r";
    cdf << '\n';
    const size_t n = result.queries.size();
    std::vector<std::vector<double>> columns;
    for (const Estimate& e : list) {
      std::vector<double> et, er;
      for (const RelocQuery& q : result.queries) {
        et.push_back(std::max(1e-4, position_error(q.truth, q.*e.pose)));
        er.push_back(std::max(1e-3, orientation_error_deg(q.truth, q.*e.pose)));
      }
      std::sort(et.begin(), et.end());
      std::sort(er.begin(), er.end());
      columns.push_back(et);
      columns.push_back(er);
    }
    for (size_t i = 0; i < n; ++i) {
      cdf << dat_number(static_cast<double>(i + 1) / n);
      for (const auto& c : columns) cdf << ' ' << dat_number(c[i]);
      cdf << '\n';
    }
    write_file(join_path(plots, "reloc_cdf.dat"), cdf.str(), &files);
    const char* colours[] = {"#707070", kModelColour, "#2a7f3f", kNaiveColour};
    std::ostringstream s;
    s << terminal(1400, 600) << "set output 'reloc_errors.png'\n"
      << "set multiplot layout 1,2 title "
      << gnuplot_quote(str_cat("Relocalization of ", n, " queries against ", map_names.size(),
                               " map images: cumulative error distribution"))
      << "\nset grid\nset logscale x\nset key below\nset ylabel 'fraction of queries'\n"
      << "set yrange [0:1]\n";
    for (int which = 0; which < 2; ++which) {
      s << "set title '" << (which == 0 ? "position error" : "orientation error") << "'\n"
        << "set xlabel '" << (which == 0 ? "e_t (m)" : "e_R (deg)") << "'\nplot ";
      for (size_t e = 0; e < list.size(); ++e) {
        s << (e ? ", " : "") << "'reloc_cdf.dat' using " << 2 + 2 * e + which
          << ":1 with lines lw 2 lc rgb '" << colours[e % 4] << "' title "
          << gnuplot_quote(list[e].label);
      }
      s << "\n";
    }
    s << "unset multiplot\n";
    errors_png = draw(plots, "reloc_errors", s.str(), &files);

    std::ostringstream ov;
    ov << "# anchor_overlap best_overlap top1_e_t\n";
    for (const RelocQuery& q : result.queries) {
      ov << dat_number(q.anchor_overlap) << ' ' << dat_number(q.best_overlap) << ' '
         << dat_number(std::max(1e-4, position_error(q.truth, q.top1))) << '\n';
    }
    write_file(join_path(plots, "reloc_overlap.dat"), ov.str(), &files);
    std::ostringstream o;
    o << terminal(1400, 600) << "set output 'reloc_overlap.png'\n"
      << "set datafile missing 'NaN'\nset multiplot layout 1,2 title 'True frustum overlap of the "
         "retrieved anchors'\nset grid\n"
      << "set title 'overlap of the top-1 anchor vs the best map frame'\nset xlabel 'overlap "
         "score'\n"
      << "set ylabel 'queries'\nset xrange [-0.05:1.05]\nset style fill solid 0.6 border -1\n"
      << "bin(x) = x <= 0 ? -0.025 : 0.05 + 0.1 * floor(x * 10 >= 10 ? 9 : x * 10)\n"
      << "set boxwidth 0.045\nset key top left\n"
      << "plot 'reloc_overlap.dat' using (bin($1) - 0.0225):(1) smooth frequency with boxes lc rgb "
         "'"
      << kModelColour << "' title 'retrieved (0 = no overlap)', "
      << "'reloc_overlap.dat' using (bin($2) + 0.0225):(1) smooth frequency with boxes lc rgb "
         "'#2a7f3f' "
         "title 'best possible'\n"
      << "set title 'top-1 position error vs anchor overlap'\nset xlabel 'overlap of the retrieved "
         "anchor'\n"
      << "set ylabel 'e_t (m)'\nset logscale y\nunset key\n"
      << "plot 'reloc_overlap.dat' using 1:3 with points pt 7 ps 0.8 lc rgb '#801f5fa8'\n"
      << "unset multiplot\n";
    overlap_png = draw(plots, "reloc_overlap", o.str(), &files);
  }

  std::ostringstream md;
  md << "# Relocalization" << (info.scene.empty() ? "" : ": " + info.scene) << "\n\n"
     << "- checkpoint: `" << info.checkpoint << "`\n"
     << "- map: " << map_names.size() << " train images; queries: " << result.queries.size()
     << " test images\n"
     << "- retrieval: " << info.retrieval_method << " cosine similarity, k = " << result.k;
  if (result.k > 1) md << ", fusion " << info.fusion;
  md << "\n- world_from_query = world_from_anchor * anchor_from_query (SPEC section 2)\n";
  if (!info.naive_source.empty()) md << "- naive model: " << info.naive_source << "\n";
  if (!info.missing_images.empty()) {
    md << "- " << info.missing_images.size()
       << " frames skipped: no image on disk (missing_images.txt)\n";
  }
  md << "- config: " << (info.config.empty() ? "built-in defaults" : "`" + info.config + "`")
     << "\n\n";
  md << "## Absolute pose errors\n\n" << reloc_summary_markdown(result, options.thresholds) << "\n";
  if (!errors_png.empty()) md << "![error distributions](" << errors_png << ")\n\n";
  md << "## Retrieved anchors\n\n"
     << "| median overlap | mean overlap | queries whose anchor overlaps | median best possible "
        "overlap |\n"
     << "|---:|---:|---:|---:|\n| " << format_metric(result.median_anchor_overlap) << " | "
     << format_metric(result.mean_anchor_overlap) << " | "
     << fraction_text(result.overlapping_fraction) << " | "
     << format_metric(result.median_best_overlap) << " |\n\n";
  if (!overlap_png.empty()) md << "![anchor overlap](" << overlap_png << ")\n\n";
  md << "## Files\n\n- `reloc.json`, `reloc_summary.csv`: the tables above\n"
     << "- `queries.csv`: one row per query: retrieved anchor(s), similarity, true overlap, the "
        "poses (world_from_query, t and q (w, x, y, z)) and errors of every estimate\n"
     << "- `plots/`: figures with their gnuplot data and scripts\n";
  finish_report(dir, md, info.missing_images, &files);
  return files;
}

// --- Generalize ----------------------------------------------------------------------------

namespace {

struct CellMetric {
  std::string key;
  std::string label;
  std::function<double(const GeneralizeCell&, size_t)> value;  // (cell, threshold index)
};

std::vector<CellMetric> cell_metrics() {
  const auto at = [](const GeneralizeCell& c, size_t t) -> const ThresholdRow& {
    return c.sweep.rows[t];
  };
  const auto auc = [](const GeneralizeCell& c, const std::string& key) {
    for (const MetricAuc& a : c.sweep.auc) {
      if (a.key == key) return a.model;
    }
    return static_cast<double>(NAN);
  };
  return {
      {"pairs", "test pairs",
       [at](const GeneralizeCell& c, size_t t) { return static_cast<double>(at(c, t).pairs); }},
      {"median_t", "median e_t (m)",
       [at](const GeneralizeCell& c, size_t t) {
         return at(c, t).pairs ? at(c, t).model.median_t : NAN;
       }},
      {"median_r", "median e_R (deg)",
       [at](const GeneralizeCell& c, size_t t) {
         return at(c, t).pairs ? at(c, t).model.median_r : NAN;
       }},
      {"mase_t_l1", "MASE t (L1)",
       [at](const GeneralizeCell& c, size_t t) {
         return at(c, t).pairs ? at(c, t).model.translation.mase_l1 : NAN;
       }},
      {"mase_r_l1", "MASE R (L1)",
       [at](const GeneralizeCell& c, size_t t) {
         return at(c, t).pairs ? at(c, t).model.rotation.mase_l1 : NAN;
       }},
      {"auc_median_t", "AUC of median e_t over the thresholds",
       [auc](const GeneralizeCell& c, size_t) { return auc(c, "median_t"); }},
      {"auc_mase_t_l1", "AUC of MASE t (L1) over the thresholds",
       [auc](const GeneralizeCell& c, size_t) { return auc(c, "mase_t_l1"); }},
  };
}

std::string matrix_markdown(const GeneralizeResult& r, const CellMetric& m, size_t t) {
  std::ostringstream out;
  out << "| trained on \\ evaluated on |";
  for (const std::string& s : r.scenes) out << ' ' << s << " |";
  out << "\n|---|";
  for (size_t i = 0; i < r.scenes.size(); ++i) out << "---:|";
  out << "\n";
  for (size_t i = 0; i < r.trained.size(); ++i) {
    out << "| " << r.trained[i] << " |";
    for (size_t j = 0; j < r.scenes.size(); ++j) {
      const double v = m.value(r.cells[i][j], t);
      out << ' ' << (m.key == "pairs" ? std::to_string(static_cast<size_t>(v)) : format_metric(v));
      if (r.trained[i] == r.scenes[j]) out << " (same)";
      out << " |";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace

std::string generalize_markdown(const GeneralizeResult& r) {
  const size_t t = r.threshold_index();
  std::ostringstream md;
  for (const CellMetric& m : cell_metrics()) {
    md << "### " << m.label;
    if (m.key.rfind("auc", 0) != 0) md << " at overlap >= " << r.threshold;
    md << "\n\n" << matrix_markdown(r, m, t) << "\n";
  }
  md << "### Descriptor cosine similarity (min / mean / max) between scenes\n\n"
     << "Descriptors of the model trained on " << r.similarity_model << ", up to "
     << r.similarity_samples
     << " images sampled evenly per scene (train and test); the diagonal compares a scene's images "
        "with each other.\n\n"
     << "| scene |";
  for (const std::string& s : r.scenes) md << ' ' << s << " |";
  md << "\n|---|";
  for (size_t i = 0; i < r.scenes.size(); ++i) md << "---:|";
  md << "\n";
  for (size_t i = 0; i < r.similarity.size(); ++i) {
    md << "| " << r.scenes[i] << " |";
    for (const SimilarityStats& s : r.similarity[i]) {
      md << ' ' << format_metric(s.min) << " / " << format_metric(s.mean) << " / "
         << format_metric(s.max) << " |";
    }
    md << "\n";
  }
  return md.str();
}

ReportFiles write_generalize_report(const std::string& dir, const GeneralizeResult& r,
                                    const std::string& config, bool plots) {
  ReportFiles files;
  ensure_directory(dir);
  const size_t t_index = r.threshold_index();
  const std::vector<MetricDefinition> defs = metric_definitions(r.sweep.metrics);

  nlohmann::json json;
  json["config"] = config;
  json["scenes"] = r.scenes;
  json["trained"] = r.trained;
  json["checkpoints"] = r.checkpoints;
  json["threshold"] = r.threshold;
  json["thresholds"] = r.sweep.thresholds;
  json["cells"] = nlohmann::json::array();
  for (size_t i = 0; i < r.trained.size(); ++i) {
    for (size_t j = 0; j < r.scenes.size(); ++j) {
      const GeneralizeCell& c = r.cells[i][j];
      nlohmann::json cell = {{"train_scene", c.train_scene}, {"eval_scene", c.eval_scene}};
      cell["rows"] = nlohmann::json::array();
      for (const ThresholdRow& row : c.sweep.rows) {
        cell["rows"].push_back({{"threshold", row.threshold},
                                {"pairs", row.pairs},
                                {"subspace_diameter", number_json(row.subspace_diameter)},
                                {"model", metrics_json(defs, row.model, row.pairs > 0)},
                                {"naive", metrics_json(defs, row.naive, row.pairs > 0)}});
      }
      for (const MetricAuc& a : c.sweep.auc) {
        cell["auc"][a.key] = {{"model", number_json(a.model)}, {"naive", number_json(a.naive)}};
      }
      json["cells"].push_back(cell);
    }
  }
  json["similarity_model"] = r.similarity_model;
  json["similarity_samples"] = r.similarity_samples;
  json["similarity"] = nlohmann::json::array();
  for (size_t i = 0; i < r.similarity.size(); ++i) {
    for (size_t j = 0; j < r.similarity[i].size(); ++j) {
      const SimilarityStats& s = r.similarity[i][j];
      json["similarity"].push_back({{"a", r.scenes[i]},
                                    {"b", r.scenes[j]},
                                    {"min", number_json(s.min)},
                                    {"mean", number_json(s.mean)},
                                    {"max", number_json(s.max)},
                                    {"pairs", s.pairs}});
    }
  }
  write_file(join_path(dir, "generalize.json"), json.dump(1) + "\n", &files);

  std::ostringstream csv;
  csv << "train_scene,eval_scene,threshold,model,pairs,subspace_diameter";
  for (const MetricDefinition& d : defs) csv << ',' << d.key;
  csv << '\n';
  for (size_t i = 0; i < r.trained.size(); ++i) {
    for (size_t j = 0; j < r.scenes.size(); ++j) {
      for (const ThresholdRow& row : r.cells[i][j].sweep.rows) {
        for (const char* which : {"model", "naive"}) {
          const MetricReport& m = which[0] == 'm' ? row.model : row.naive;
          csv << r.trained[i] << ',' << r.scenes[j] << ',' << csv_number(row.threshold) << ','
              << which << ',' << row.pairs << ',' << csv_number(row.subspace_diameter);
          for (const MetricDefinition& d : defs)
            csv << ',' << csv_number(row.pairs ? d.value(m) : NAN);
          csv << '\n';
        }
      }
    }
  }
  write_file(join_path(dir, "generalize.csv"), csv.str(), &files);
  std::ostringstream sim_csv;
  sim_csv << "scene_a,scene_b,min,mean,max,pairs\n";
  for (size_t i = 0; i < r.similarity.size(); ++i) {
    for (size_t j = 0; j < r.similarity[i].size(); ++j) {
      const SimilarityStats& s = r.similarity[i][j];
      sim_csv << r.scenes[i] << ',' << r.scenes[j] << ',' << csv_number(s.min) << ','
              << csv_number(s.mean) << ',' << csv_number(s.max) << ',' << s.pairs << '\n';
    }
  }
  write_file(join_path(dir, "similarity.csv"), sim_csv.str(), &files);

  std::string heatmap_png, similarity_png;
  if (plots && !r.trained.empty() && !r.scenes.empty()) {
    const std::string plot_dir = join_path(dir, kPlotsDir);
    ensure_directory(plot_dir);
    const std::vector<CellMetric> metrics = cell_metrics();
    const int cols = static_cast<int>(r.scenes.size());
    const int rows = static_cast<int>(r.trained.size());
    std::ostringstream tics_x, tics_y;
    for (size_t j = 0; j < r.scenes.size(); ++j)
      tics_x << (j ? ", " : "") << gnuplot_quote(r.scenes[j]) << ' ' << j;
    for (size_t i = 0; i < r.trained.size(); ++i)
      tics_y << (i ? ", " : "") << gnuplot_quote(r.trained[i]) << ' ' << i;
    // Cells are boxes coloured by value (any grid size, NaN cells left blank) with the value
    // written in them.
    const std::string cell_style =
        "set style fill solid 1.0 noborder\nunset colorbox\nset tics scale 0\n";
    std::ostringstream s;
    s << terminal(3 * (130 * cols + 230), 90 * rows + 300)
      << "set output 'generalize_heatmap.png'\n"
      << "set multiplot layout 1,3 title "
      << gnuplot_quote(
             str_cat("Trained on one scene (rows), evaluated on every scene (columns), overlap >= ",
                     r.threshold))
      << "\nset palette defined (0 '#3f9f5f', 0.5 '#f7f7a0', 1 '#e0604f')\n"
      << cell_style << "set xlabel 'evaluated on'\nset ylabel 'trained on'\n"
      << "set xtics (" << tics_x.str() << ") rotate by 30 right\nset ytics (" << tics_y.str()
      << ")\n"
      << "set xrange [-0.5:" << cols - 0.5 << "]\nset yrange [" << rows - 0.5
      << ":-0.5]\nset datafile missing 'NaN'\n";
    for (const std::string key : {"median_t", "median_r", "mase_t_l1"}) {
      const CellMetric* m = nullptr;
      for (const CellMetric& c : metrics) {
        if (c.key == key) m = &c;
      }
      std::ostringstream data;
      for (size_t i = 0; i < r.trained.size(); ++i) {
        for (size_t j = 0; j < r.scenes.size(); ++j) {
          const double v = m->value(r.cells[i][j], t_index);
          data << j << ' ' << i << ' ' << dat_number(v) << " \"" << format_metric(v) << "\"\n";
        }
      }
      write_file(join_path(plot_dir, "generalize_" + key + ".dat"), data.str(), &files);
      s << "set title "
        << gnuplot_quote(m->label + (key == "mase_t_l1" ? " (green < 1 < red)" : "")) << "\n"
        << (key == "mase_t_l1" ? "set cbrange [0:2]\n" : "set cbrange [*:*]\n")
        << "plot 'generalize_" << key
        << ".dat' using 1:2:(0.5):(0.5):3 with boxxyerror fc palette notitle, "
        << "'' using 1:2:4 with labels font ',11' notitle\n";
    }
    s << "unset multiplot\n";
    heatmap_png = draw(plot_dir, "generalize_heatmap", s.str(), &files);

    std::ostringstream data;
    for (size_t i = 0; i < r.similarity.size(); ++i) {
      for (size_t j = 0; j < r.similarity[i].size(); ++j) {
        const SimilarityStats& st = r.similarity[i][j];
        data << j << ' ' << i << ' ' << dat_number(st.mean) << " \"" << format_metric(st.mean)
             << "\" \"[" << format_metric(st.min) << ", " << format_metric(st.max) << "]\"\n";
      }
    }
    write_file(join_path(plot_dir, "similarity.dat"), data.str(), &files);
    std::ostringstream sim;
    sim << terminal(150 * cols + 320, 110 * cols + 260) << "set output 'similarity.png'\n"
        << "set title "
        << gnuplot_quote(
               str_cat("Descriptor cosine similarity between scenes: mean and [min, max] (",
                       r.similarity_model, " model)"))
        << "\nset palette defined (0 '#ffffff', 1 '#5f8fd8')\n"
        << cell_style << "set cbrange [*:*]\nset xtics (" << tics_x.str()
        << ") rotate by 30 right\nset ytics (" << tics_x.str()
        << ")\nset xrange [-0.5:" << cols - 0.5 << "]\nset yrange [" << cols - 0.5
        << ":-0.5]\nset datafile missing 'NaN'\n"
        << "plot 'similarity.dat' using 1:2:(0.5):(0.5):3 with boxxyerror fc palette notitle, "
           "'' using 1:($2 - 0.12):4 with labels font ',12' notitle, "
           "'' using 1:($2 + 0.18):5 with labels font ',9' notitle\n";
    similarity_png = draw(plot_dir, "similarity", sim.str(), &files);
  }

  std::ostringstream md;
  md << "# Cross-scene generalization\n\n"
     << "Each row is a model trained on one scene, each column a scene it is evaluated on (test x "
        "train pairs of that scene). MASE is relative to the evaluated scene's naive model (the "
        "mean "
        "of that scene's training labels): below 1, the model beats predicting the scene's mean "
        "relative pose.\n\n";
  for (size_t i = 0; i < r.trained.size(); ++i) {
    md << "- " << r.trained[i] << ": `" << (i < r.checkpoints.size() ? r.checkpoints[i] : "")
       << "`\n";
  }
  md << "- config: " << (config.empty() ? "built-in defaults" : "`" + config + "`") << "\n\n";
  if (!heatmap_png.empty()) md << "![scene x scene](" << heatmap_png << ")\n\n";
  md << generalize_markdown(r) << "\n";
  if (!similarity_png.empty()) md << "![descriptor similarity](" << similarity_png << ")\n\n";
  md << "## Files\n\n- `generalize.json`, `generalize.csv`: every metric of every (train scene, "
        "evaluated scene, threshold), model and naive\n- `similarity.csv`: the similarity matrix\n"
     << "- `cells/<train>_on_<eval>/`: the full evaluation report of each cell\n";
  finish_report(dir, md, {}, &files);
  return files;
}

}  // namespace rpr
