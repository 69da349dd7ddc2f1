#include "eval/calibration_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "util/error.h"
#include "util/gnuplot.h"

namespace rpr {

namespace {

std::string tau_text(double tau) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", tau);
  return buffer;
}

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

std::string yaml_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

std::string csv_quote(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// "overlap.far=10 overlap.depth_spacing=volume" without the "overlap." prefixes.
std::string setting_text(const CalibrationSetting& setting, const std::string& separator) {
  std::string text;
  for (const auto& [key, value] : setting.values) {
    const std::string name = key.rfind("overlap.", 0) == 0 ? key.substr(8) : key;
    text += (text.empty() ? "" : separator) + name + "=" + value;
  }
  return text;
}

std::string scene_list(const CalibrationRun& run, const FamilyCalibration& family) {
  std::string list;
  for (size_t s : family.scenes) list += (list.empty() ? "" : ", ") + run.scenes[s].scene;
  return list;
}

std::string subsample_text(const CalibrationRun& run, const FamilyCalibration& family) {
  std::string text;
  for (size_t s : family.scenes) {
    const CalibrationScene& scene = run.scenes[s];
    text += str_cat(text.empty() ? "" : ", ", scene.scene, " ", scene.anchors(), "/",
                    scene.frames.size());
    if (scene.stride > 1) text += str_cat(" (every ", scene.stride, "th)");
  }
  return text;
}

std::string subsample_check_text(const FamilyCalibration& family) {
  if (family.best_on_all_frames.empty()) {
    return "no scene was subsampled, or the check was switched off (pairs.calibrate.check_full)";
  }
  return str_cat(
      "the best setting re-mined on all frames: the subsample moves its diameters by at "
      "most ",
      fixed(100.0 * family.subsample_max_change, 2), "%");
}

std::string ranking_markdown(const CalibrationRun& run, const FamilyCalibration& family,
                             size_t rows) {
  std::ostringstream out;
  out << "| rank | setting | worst factor | at | mean abs log r |\n|---:|---|---:|---|---:|\n";
  for (size_t r = 0; r < family.results.size() && r < rows; ++r) {
    const SettingResult& result = family.results[r];
    out << "| " << r + 1 << " | " << setting_text(family.settings[result.setting], " ") << " | "
        << fixed(result.worst_factor, 3) << " | " << result.worst_cell << " | "
        << fixed(result.mean_abs_log, 3) << " |\n";
  }
  if (family.results.size() > rows) {
    out << "\n(" << family.results.size() - rows << " more settings in ranking.csv)\n";
  }
  return out.str();
}

std::string calibration_csv(const CalibrationRun& run) {
  std::ostringstream out;
  out << "dataset,rank,setting,worst_factor,mean_abs_log_ratio,scene,tau,rpr_m,rpr_pairs,target_m,"
         "ratio\n";
  for (const FamilyCalibration& family : run.families) {
    for (size_t r = 0; r < family.results.size(); ++r) {
      const SettingResult& result = family.results[r];
      for (size_t i = 0; i < family.scenes.size(); ++i) {
        const CalibrationScene& scene = run.scenes[family.scenes[i]];
        const DiameterTarget* target = run.table.find(scene.scene);
        for (size_t k = 0; k < run.table.thresholds.size(); ++k) {
          out << family.dataset << ',' << r + 1 << ','
              << csv_quote(setting_text(family.settings[result.setting], " ")) << ','
              << csv_number(result.worst_factor) << ',' << csv_number(result.mean_abs_log) << ','
              << csv_quote(scene.scene) << ',' << tau_text(run.table.thresholds[k]) << ','
              << csv_number(result.scenes[i].diameter[k]) << ',' << result.scenes[i].pairs[k] << ','
              << csv_number(target->diameters[k]) << ',' << csv_number(result.ratios[i][k]) << '\n';
        }
      }
    }
  }
  return out.str();
}

std::string ranking_csv(const CalibrationRun& run) {
  std::ostringstream out;
  out << "dataset,rank,setting,worst_factor,worst_at,mean_abs_log_ratio\n";
  for (const FamilyCalibration& family : run.families) {
    for (size_t r = 0; r < family.results.size(); ++r) {
      const SettingResult& result = family.results[r];
      out << family.dataset << ',' << r + 1 << ','
          << csv_quote(setting_text(family.settings[result.setting], " ")) << ','
          << csv_number(result.worst_factor) << ',' << csv_quote(result.worst_cell) << ','
          << csv_number(result.mean_abs_log) << '\n';
    }
  }
  return out.str();
}

// Diameter vs tau per scene: rpr's best setting (solid) and the target (dashed), one colour each.
std::string diameter_figure(ReportWriter& writer, const CalibrationRun& run,
                            const FamilyCalibration& family) {
  const SettingResult& best = family.results.front();
  std::ostringstream data;
  data << "tau";
  for (size_t s : family.scenes) {
    data << '\t' << gnuplot_quote("rpr " + run.scenes[s].scene) << '\t'
         << gnuplot_quote("target " + run.scenes[s].scene);
  }
  data << '\n';
  for (size_t k = 0; k < run.table.thresholds.size(); ++k) {
    data << dat_number(run.table.thresholds[k]);
    for (size_t i = 0; i < family.scenes.size(); ++i) {
      const DiameterTarget* target = run.table.find(run.scenes[family.scenes[i]].scene);
      data << '\t' << dat_number(best.scenes[i].diameter[k]) << '\t'
           << dat_number(target->diameters[k]);
    }
    data << '\n';
  }
  const std::string stem = "diameter_" + family.dataset;
  writer.write_plot_data(stem + ".dat", data.str());
  std::ostringstream script;
  script << gnuplot_terminal(1000, 620) << "set output '" << stem << ".png'\n"
         << "set title "
         << gnuplot_quote(str_cat("Subspace diameter vs overlap threshold, ", family.dataset,
                                  ": rpr (solid, best setting ",
                                  setting_text(family.settings[best.setting], " "),
                                  ") vs target (dashed)"))
         << "\nset xlabel 'overlap threshold tau'\nset ylabel 'subspace diameter (m)'\n"
         << "set grid\nset key outside right top\nset datafile missing 'NaN'\n"
         << "set yrange [0:*]\nplot ";
  for (size_t i = 0; i < family.scenes.size(); ++i) {
    const std::string& name = run.scenes[family.scenes[i]].scene;
    script << (i ? ", \\\n     " : "") << "'" << stem << ".dat' using 1:" << 2 + 2 * i
           << " with linespoints lw 2 pt 7 lc " << i + 1 << " title " << gnuplot_quote(name)
           << ", '" << stem << ".dat' using 1:" << 3 + 2 * i
           << " with linespoints lw 2 dt 2 pt 6 lc " << i + 1 << " title "
           << gnuplot_quote(name + " (target)");
  }
  script << '\n';
  return writer.figure(stem, script.str());
}

std::string report_page(const CalibrationRun& run, const std::vector<std::string>& figures) {
  std::ostringstream out;
  out << "# Frustum-overlap calibration against " << run.table.source << "\n\n"
      << "Searched: ";
  for (size_t i = 0; i < run.searches.size(); ++i) {
    out << (i ? ", " : "") << "`--search " << run.searches[i] << "`";
  }
  out << " over the base config " << (run.config_path.empty() ? "(none)" : run.config_path)
      << ". Poses: the train splits under `" << run.options.root
      << "` (7scenes/<scene>/pgt_dslam, cambridge/<Scene>/dataset_train.txt); every ordered "
         "train x train pair of the kept frames is mined. Settings are ranked per dataset by the "
         "worst factor max(r, 1/r) over scenes and thresholds (r = rpr / target), then by the "
         "mean |log r|. Search time "
      << seconds_text(run.seconds) << ".\n\n";
  for (size_t f = 0; f < run.families.size(); ++f) {
    const FamilyCalibration& family = run.families[f];
    const SettingResult& best = family.results.front();
    out << "## " << family.dataset << ": fitted to " << scene_list(run, family) << "\n\n"
        << "Best of " << family.settings.size() << " settings: `"
        << setting_text(family.settings[best.setting], " ") << "`, worst factor "
        << fixed(best.worst_factor, 3) << " (at " << best.worst_cell << "), mean |log r| "
        << fixed(best.mean_abs_log, 3) << "; overlay `best_" << family.dataset << ".yaml`.\n\n"
        << "Anchor frames (each paired with every frame of its scene): "
        << subsample_text(run, family) << "; " << subsample_check_text(family) << ".\n\n"
        << "Diameters of the best setting, rpr / target = ratio (metres):\n\n"
        << best_ratio_markdown(run, family) << "\n"
        << markdown_image("diameter vs tau, " + family.dataset, figures[f]) << "Ranking:\n\n"
        << ranking_markdown(run, family, 15) << "\n";
  }
  return out.str();
}

}  // namespace

std::string overlap_yaml(const OverlapOptions& o) {
  std::ostringstream out;
  out << "overlap:\n"
      << "  method: frustum\n"
      << "  near: " << yaml_number(o.frustum.near) << "\n"
      << "  near_plane: " << to_string(o.frustum.near_plane) << "\n"
      << "  far: " << yaml_number(o.frustum.far) << "\n"
      << "  grid_u: " << o.frustum.grid_u << "\n"
      << "  grid_v: " << o.frustum.grid_v << "\n"
      << "  grid_depth: " << o.frustum.grid_depth << "\n"
      << "  depth_spacing: " << to_string(o.frustum.depth_spacing) << "\n"
      << "  max_rotation_deg: " << yaml_number(o.max_rotation_deg) << "\n"
      << "  symmetric: " << to_string(o.symmetry) << "\n";
  return out.str();
}

std::string calibration_overlay_yaml(const CalibrationRun& run, const FamilyCalibration& family) {
  const SettingResult& best = family.results.front();
  std::ostringstream out;
  out << "# Frustum-overlap settings fitted by `rpr pairs calibrate` to the subspace diameters of\n"
      << "# " << run.table.source << ", dataset " << family.dataset << ": the best of "
      << family.settings.size() << " settings searched\n"
      << "# (" << setting_text(family.settings[best.setting], ", ") << ").\n"
      << "# Fitted scenes (train x train pairs): " << scene_list(run, family) << ".\n"
      << "# Worst factor max(r, 1/r) over those scenes and thresholds: "
      << fixed(best.worst_factor, 3) << " (at " << best.worst_cell << "); mean |log r| "
      << fixed(best.mean_abs_log, 3) << ".\n"
      << "# Anchor frames: " << subsample_text(run, family) << "; " << subsample_check_text(family)
      << ".\n"
      << "# Use: rpr pairs --config THIS_FILE --set dataset.root=... (other keys as usual)\n"
      << overlap_yaml(family.settings[best.setting].overlap);
  return out.str();
}

std::string best_ratio_markdown(const CalibrationRun& run, const FamilyCalibration& family) {
  const SettingResult& best = family.results.front();
  std::ostringstream out;
  out << "| scene |";
  for (double tau : run.table.thresholds) out << " tau " << tau_text(tau) << " |";
  out << "\n|---|";
  for (size_t k = 0; k < run.table.thresholds.size(); ++k) out << "---:|";
  out << '\n';
  for (size_t i = 0; i < family.scenes.size(); ++i) {
    const std::string& scene = run.scenes[family.scenes[i]].scene;
    const DiameterTarget* target = run.table.find(scene);
    out << "| " << scene << " |";
    for (size_t k = 0; k < run.table.thresholds.size(); ++k) {
      out << ' ' << fixed(best.scenes[i].diameter[k], 2) << " / " << fixed(target->diameters[k], 2)
          << " = " << fixed(best.ratios[i][k], 2) << " |";
    }
    out << '\n';
  }
  return out.str();
}

ReportFiles write_calibration_report(const std::string& dir, const CalibrationRun& run,
                                     bool plots) {
  ReportWriter writer(dir, plots);
  writer.write("calibration.csv", calibration_csv(run));
  writer.write("ranking.csv", ranking_csv(run));
  std::vector<std::string> figures;
  for (const FamilyCalibration& family : run.families) {
    writer.write("best_" + family.dataset + ".yaml", calibration_overlay_yaml(run, family));
    figures.push_back(plots ? diameter_figure(writer, run, family) : "");
  }
  return writer.finish(report_page(run, figures), {});
}

std::string target_ratio_markdown(const std::vector<PairStats>& stats, const DiameterTable& table) {
  std::ostringstream out;
  out << "Subspace diameter, rpr / target = ratio (metres; target " << table.source
      << "):\n\n| scene |";
  for (double tau : table.thresholds) out << " tau " << tau_text(tau) << " |";
  out << "\n|---|";
  for (size_t k = 0; k < table.thresholds.size(); ++k) out << "---:|";
  out << '\n';
  double worst = 1.0;
  std::string worst_cell;
  for (const PairStats& s : stats) {
    const DiameterTarget* target = table.find(s.scene);
    out << "| " << s.scene << (target ? "" : " (not in the table)") << " |";
    for (size_t k = 0; k < table.thresholds.size(); ++k) {
      const double rpr = k < s.diameter_at.size() ? s.diameter_at[k] : NAN;
      out << ' ' << fixed(rpr, 2);
      if (target && std::isfinite(target->diameters[k])) {
        const double ratio = rpr / target->diameters[k];
        out << " / " << fixed(target->diameters[k], 2) << " = " << fixed(ratio, 2);
        if (ratio_factor(ratio) > worst) {
          worst = ratio_factor(ratio);
          worst_cell = str_cat(s.scene, " tau ", tau_text(table.thresholds[k]));
        }
      }
      out << " |";
    }
    out << '\n';
  }
  out << "\nWorst factor max(r, 1/r) over the scenes in the table: " << fixed(worst, 3)
      << (worst_cell.empty() ? "" : " (at " + worst_cell + ")") << ".\n";
  return out.str();
}

std::string target_ratio_csv(const std::vector<PairStats>& stats, const DiameterTable& table) {
  std::ostringstream out;
  out << "scene,dataset,tau,rpr_m,target_m,ratio\n";
  for (const PairStats& s : stats) {
    const DiameterTarget* target = table.find(s.scene);
    for (size_t k = 0; k < table.thresholds.size(); ++k) {
      const double rpr = k < s.diameter_at.size() ? s.diameter_at[k] : NAN;
      const double value = target ? target->diameters[k] : NAN;
      out << csv_quote(s.scene) << ',' << (target ? target->dataset : "") << ','
          << tau_text(table.thresholds[k]) << ',' << csv_number(rpr) << ',' << csv_number(value)
          << ',' << csv_number(rpr / value) << '\n';
    }
  }
  return out.str();
}

}  // namespace rpr
