#include "eval/sweep_report.h"

#include <cmath>
#include <sstream>

#include "util/error.h"
#include "util/gnuplot.h"

namespace rpr {

namespace {

std::string value_text(const MetricDefinition& def, double value) {
  return def.unit == "fraction" ? fraction_text(value) : format_metric(value);
}

std::string unit_suffix(const MetricDefinition& def) {
  if (def.unit == "m" || def.unit == "deg") return " (" + def.unit + ")";
  return "";
}

const MetricDefinition& find_metric(const std::vector<MetricDefinition>& defs,
                                    const std::string& key) {
  for (const MetricDefinition& d : defs) {
    if (d.key == key) return d;
  }
  throw InputError(str_cat("report: unknown metric '", key, "'"));
}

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
  s << gnuplot_terminal(1500, 900) << "set output '" << stem << ".png'\n"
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
  s << gnuplot_terminal(1600, 800) << "set output 'auc.png'\n"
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

}  // namespace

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

nlohmann::json auc_json(const SweepResult& sweep) {
  nlohmann::json out = nlohmann::json::object();
  for (const MetricAuc& a : sweep.auc) {
    out[a.key] = {
        {"model", number_json(a.model)}, {"naive", number_json(a.naive)}, {"points", a.points}};
  }
  return out;
}

std::string sweep_csv_header(const std::vector<MetricDefinition>& defs) {
  std::string header = "threshold,model,pairs,subspace_diameter";
  for (const MetricDefinition& d : defs) header += ',' + d.key;
  return header + '\n';
}

std::string sweep_csv_rows(const SweepResult& sweep, const std::vector<MetricDefinition>& defs,
                           const std::string& lead) {
  std::ostringstream csv;
  for (const ThresholdRow& row : sweep.rows) {
    for (const char* which : {"model", "naive"}) {
      const MetricReport& m = which[0] == 'm' ? row.model : row.naive;
      csv << lead << csv_number(row.threshold) << ',' << which << ',' << row.pairs << ','
          << csv_number(row.subspace_diameter);
      for (const MetricDefinition& d : defs) csv << ',' << csv_number(row.pairs ? d.value(m) : NAN);
      csv << '\n';
    }
  }
  return csv.str();
}

std::string auc_csv(const SweepResult& sweep) {
  std::ostringstream csv;
  csv << "metric,model,naive,points\n";
  for (const MetricAuc& a : sweep.auc) {
    csv << a.key << ',' << csv_number(a.model) << ',' << csv_number(a.naive) << ',' << a.points
        << '\n';
  }
  return csv.str();
}

SweepFigures draw_sweep_figures(ReportWriter& writer, const SweepResult& sweep,
                                const std::vector<MetricDefinition>& defs) {
  SweepFigures figures;
  if (!writer.plots()) return figures;
  writer.write_plot_data("sweep.dat", sweep_dat(sweep, defs));
  figures.errors_translation = writer.figure(
      "errors_translation",
      errors_script(defs, "errors_translation",
                    "Translation error vs overlap threshold: standard (top left) vs normalised "
                    "metrics, model vs naive",
                    "t", "metres", diameter_panel()));
  const std::string pairs_panel =
      "set title 'pairs per threshold'\nset ylabel 'pairs'\nset yrange [*:*]\nset logscale y\n"
      "plot 'sweep.dat' using 1:($2 > 0 ? $2 : NaN) with linespoints lw 2 pt 7 "
      "lc rgb '#707070' title 'pairs with overlap >= tau'\nunset logscale y\n";
  figures.errors_rotation = writer.figure(
      "errors_rotation",
      errors_script(defs, "errors_rotation",
                    "Rotation error vs overlap threshold (MAPE/MASE/MAPSE on Euler angles), model "
                    "vs naive",
                    "r", "degrees", pairs_panel));
  figures.auc = writer.figure("auc", auc_script(sweep, defs));
  figures.subspace_diameter = writer.figure(
      "subspace_diameter",
      gnuplot_terminal(900, 600) + "set output 'subspace_diameter.png'\n" +
          "set datafile missing 'NaN'\nset grid\nset key top right\nset xrange [0:1]\n" +
          "set xlabel 'overlap threshold tau'\n" + diameter_panel());
  return figures;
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

}  // namespace rpr
