#include "eval/generalize_report.h"

#include <functional>
#include <sstream>

#include "eval/sweep_report.h"
#include "util/error.h"
#include "util/gnuplot.h"

namespace rpr {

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

nlohmann::json generalize_json(const GeneralizeResult& r, const std::string& config,
                               const std::vector<MetricDefinition>& defs) {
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
  return json;
}

std::string generalize_csv(const GeneralizeResult& r, const std::vector<MetricDefinition>& defs) {
  std::ostringstream csv;
  csv << "train_scene,eval_scene," << sweep_csv_header(defs);
  for (size_t i = 0; i < r.trained.size(); ++i) {
    for (size_t j = 0; j < r.scenes.size(); ++j) {
      csv << sweep_csv_rows(r.cells[i][j].sweep, defs, r.trained[i] + ',' + r.scenes[j] + ',');
    }
  }
  return csv.str();
}

std::string similarity_csv(const GeneralizeResult& r) {
  std::ostringstream sim_csv;
  sim_csv << "scene_a,scene_b,min,mean,max,pairs\n";
  for (size_t i = 0; i < r.similarity.size(); ++i) {
    for (size_t j = 0; j < r.similarity[i].size(); ++j) {
      const SimilarityStats& s = r.similarity[i][j];
      sim_csv << r.scenes[i] << ',' << r.scenes[j] << ',' << csv_number(s.min) << ','
              << csv_number(s.mean) << ',' << csv_number(s.max) << ',' << s.pairs << '\n';
    }
  }
  return sim_csv.str();
}

// Gnuplot tic labels of the scenes and the trained models, and the cell style.
struct MatrixAxes {
  std::string tics_x, tics_y;
  int cols = 0, rows = 0;
};

MatrixAxes matrix_axes(const GeneralizeResult& r) {
  const int cols = static_cast<int>(r.scenes.size());
  const int rows = static_cast<int>(r.trained.size());
  std::ostringstream tics_x, tics_y;
  for (size_t j = 0; j < r.scenes.size(); ++j)
    tics_x << (j ? ", " : "") << gnuplot_quote(r.scenes[j]) << ' ' << j;
  for (size_t i = 0; i < r.trained.size(); ++i)
    tics_y << (i ? ", " : "") << gnuplot_quote(r.trained[i]) << ' ' << i;
  return {tics_x.str(), tics_y.str(), cols, rows};
}

// Cells are boxes coloured by value (any grid size, NaN cells left blank) with the value written
// in them.
constexpr const char* kCellStyle =
    "set style fill solid 1.0 noborder\nunset colorbox\nset tics scale 0\n";

std::string draw_heatmap(ReportWriter& writer, const GeneralizeResult& r) {
  const MatrixAxes axes = matrix_axes(r);
  const std::vector<CellMetric> metrics = cell_metrics();
  const size_t t_index = r.threshold_index();
  std::ostringstream s;
  s << gnuplot_terminal(3 * (130 * axes.cols + 230), 90 * axes.rows + 300)
    << "set output 'generalize_heatmap.png'\n"
    << "set multiplot layout 1,3 title "
    << gnuplot_quote(
           str_cat("Trained on one scene (rows), evaluated on every scene (columns), overlap >= ",
                   r.threshold))
    << "\nset palette defined (0 '#3f9f5f', 0.5 '#f7f7a0', 1 '#e0604f')\n"
    << kCellStyle << "set xlabel 'evaluated on'\nset ylabel 'trained on'\n"
    << "set xtics (" << axes.tics_x << ") rotate by 30 right\nset ytics (" << axes.tics_y << ")\n"
    << "set xrange [-0.5:" << axes.cols - 0.5 << "]\nset yrange [" << axes.rows - 0.5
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
    writer.write_plot_data("generalize_" + key + ".dat", data.str());
    s << "set title " << gnuplot_quote(m->label + (key == "mase_t_l1" ? " (green < 1 < red)" : ""))
      << "\n"
      << (key == "mase_t_l1" ? "set cbrange [0:2]\n" : "set cbrange [*:*]\n") << "plot 'generalize_"
      << key << ".dat' using 1:2:(0.5):(0.5):3 with boxxyerror fc palette notitle, "
      << "'' using 1:2:4 with labels font ',11' notitle\n";
  }
  s << "unset multiplot\n";
  return writer.figure("generalize_heatmap", s.str());
}

std::string draw_similarity(ReportWriter& writer, const GeneralizeResult& r) {
  const MatrixAxes axes = matrix_axes(r);
  std::ostringstream data;
  for (size_t i = 0; i < r.similarity.size(); ++i) {
    for (size_t j = 0; j < r.similarity[i].size(); ++j) {
      const SimilarityStats& st = r.similarity[i][j];
      data << j << ' ' << i << ' ' << dat_number(st.mean) << " \"" << format_metric(st.mean)
           << "\" \"[" << format_metric(st.min) << ", " << format_metric(st.max) << "]\"\n";
    }
  }
  writer.write_plot_data("similarity.dat", data.str());
  std::ostringstream sim;
  sim << gnuplot_terminal(150 * axes.cols + 320, 110 * axes.cols + 260)
      << "set output 'similarity.png'\n"
      << "set title "
      << gnuplot_quote(str_cat("Descriptor cosine similarity between scenes: mean and [min, max] (",
                               r.similarity_model, " model)"))
      << "\nset palette defined (0 '#ffffff', 1 '#5f8fd8')\n"
      << kCellStyle << "set cbrange [*:*]\nset xtics (" << axes.tics_x
      << ") rotate by 30 right\nset ytics (" << axes.tics_x
      << ")\nset xrange [-0.5:" << axes.cols - 0.5 << "]\nset yrange [" << axes.cols - 0.5
      << ":-0.5]\nset datafile missing 'NaN'\n"
      << "plot 'similarity.dat' using 1:2:(0.5):(0.5):3 with boxxyerror fc palette notitle, "
         "'' using 1:($2 - 0.12):4 with labels font ',12' notitle, "
         "'' using 1:($2 + 0.18):5 with labels font ',9' notitle\n";
  return writer.figure("similarity", sim.str());
}

struct GeneralizeFigures {
  std::string heatmap;
  std::string similarity;
};

std::string generalize_page(const GeneralizeResult& r, const std::string& config,
                            const GeneralizeFigures& figures) {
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
  md << markdown_image("scene x scene", figures.heatmap);
  md << generalize_markdown(r) << "\n";
  md << markdown_image("descriptor similarity", figures.similarity);
  md << "## Files\n\n- `generalize.json`, `generalize.csv`: every metric of every (train scene, "
        "evaluated scene, threshold), model and naive\n- `similarity.csv`: the similarity matrix\n"
     << "- `cells/<train>_on_<eval>/`: the full evaluation report of each cell\n";
  return md.str();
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
  ReportWriter writer(dir, plots);
  const std::vector<MetricDefinition> defs = metric_definitions(r.sweep.metrics);
  writer.write("generalize.json", generalize_json(r, config, defs).dump(1) + "\n");
  writer.write("generalize.csv", generalize_csv(r, defs));
  writer.write("similarity.csv", similarity_csv(r));
  GeneralizeFigures figures;
  if (writer.plots() && !r.trained.empty() && !r.scenes.empty()) {
    figures.heatmap = draw_heatmap(writer, r);
    figures.similarity = draw_similarity(writer, r);
  }
  return writer.finish(generalize_page(r, config, figures), {});
}

}  // namespace rpr
