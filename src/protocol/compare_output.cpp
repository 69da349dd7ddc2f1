// rpr compare: the card's outputs, compare.csv, compare.json, the figures and the Markdown page
// (protocol/compare.h).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "protocol/compare.h"
#include "protocol/compare_internal.h"
#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"
#include "util/text.h"

namespace rpr {

using nlohmann::json;

namespace {

std::string threshold_text(double threshold) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", threshold);
  return buffer;
}

json metrics_json(const CompareMetrics& m) {
  return {{"median_t", number_json(m.median_t)},
          {"median_r", number_json(m.median_r)},
          {"mase_t", number_json(m.mase_t)},
          {"mase_r", number_json(m.mase_r)}};
}

std::string kind_text(RunKind kind) {
  return kind == RunKind::kAbsolute ? "world-to-camera poses of the test queries, scored per query"
                                    : "anchor_from_query of test x train pairs, scored per pair";
}

std::string source_text(const CompareEntry& e) {
  if (e.source == "model") return "the run's predictions";
  if (e.source == "naive") return "naive model of `" + e.run + "`";
  return "closest map frame of `" + e.run + "` (oracle retrieval)";
}

// "format `7scenes`, name `chess`" for an object's fields (the keys in `skip` left out).
std::string fields_text(const json& object, const std::vector<std::string>& skip = {}) {
  std::string out;
  for (const std::string& key : ordered_keys(object)) {
    if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
    const json& value = object[key];
    if (!out.empty()) out += ", ";
    out += key + " " + (value.is_string() ? "`" + value.get<std::string>() + "`" : value.dump());
  }
  return out.empty() ? "(none recorded)" : out;
}

std::string protocol_markdown(const Comparison& c) {
  std::ostringstream md;
  md << "## Protocol"
     << (c.differences.empty() ? "" : " of `" + c.runs.front() + "` (the others differ: below)")
     << "\n\n";
  const json& p = c.protocol;
  if (!p.is_object()) {
    md << "- not recorded: `" << c.runs.front()
       << "`'s metrics.json has no \"protocol\" (written by an older rpr)\n";
  } else {
    const auto field = [&](const char* key) -> const json* {
      const auto it = p.find(key);
      return it == p.end() ? nullptr : &*it;
    };
    const json* kind = field("kind");
    md << "- kind: " << (kind && kind->is_string() ? kind->get<std::string>() : to_string(c.kind))
       << " (" << kind_text(c.kind) << ")\n";
    if (const json* dataset = field("dataset"); dataset && dataset->is_object()) {
      md << "- dataset: " << fields_text(*dataset, {"train_source", "test_source"}) << "\n";
      const auto source = [&](const char* key) {
        const auto it = dataset->find(key);
        return it == dataset->end()
                   ? std::string("(not recorded)")
                   : "`" + (it->is_string() ? it->get<std::string>() : it->dump()) + "`";
      };
      md << "- ground truth: train (map) " << source("train_source") << ", test "
         << source("test_source") << "\n";
    } else {
      md << "- dataset: not recorded\n";
    }
    if (const json* overlap = field("overlap"); overlap && overlap->is_object()) {
      md << "- overlap: " << fields_text(*overlap) << "\n";
    } else {
      md << "- overlap: not recorded\n";
    }
    if (const json* thresholds = field("thresholds")) {
      std::string list;
      if (thresholds->is_array()) {
        for (const json& t : *thresholds) {
          list += (list.empty() ? "" : ", ") +
                  (t.is_number() ? threshold_text(t.get<double>()) : t.dump());
        }
      } else {
        list = thresholds->dump();
      }
      md << "- overlap thresholds tau: " << list << "\n";
    }
    for (const std::string& key : ordered_keys(p)) {
      if (key == "kind" || key == "dataset" || key == "overlap" || key == "thresholds") continue;
      const json& value = p[key];
      md << "- " << key << ": " << (value.is_object() ? fields_text(value) : value.dump()) << "\n";
    }
  }
  md << "\n";
  if (!c.differences.empty()) {
    md << "### Protocol differences (compared with --force)\n\n"
       << "These runs were not evaluated under one protocol: their numbers are not strictly "
          "comparable.\n\n"
       << "| field | `" << c.runs.front() << "` | run | its value |\n|---|---|---|---|\n";
    for (const ProtocolDifference& d : c.differences) {
      md << "| " << d.field << " | " << d.reference_value << " | `" << d.run << "` | " << d.value
         << " |\n";
    }
    md << "\n";
  }
  return md.str();
}

// A wide table: one row per threshold, one column per entry, "value (rank)", rank 1 in bold.
std::string metric_table(const Comparison& c, const std::string& title,
                         double CompareMetrics::*metric, std::vector<int> CompareEntry::*ranks) {
  std::ostringstream md;
  md << "### " << title << "\n\n| overlap >= |";
  for (const CompareEntry& e : c.entries) md << " `" << e.name << "` |";
  md << "\n|---:|";
  for (size_t i = 0; i < c.entries.size(); ++i) md << "---:|";
  md << "\n";
  for (size_t k = 0; k < c.thresholds.size(); ++k) {
    md << "| " << threshold_text(c.thresholds[k]) << " |";
    for (const CompareEntry& e : c.entries) {
      const double value = e.rows[k].*metric;
      const int rank = ranks ? (e.*ranks)[k] : 0;
      std::string cell = format_metric(value);
      if (rank > 0) cell += str_cat(" (", rank, ")");
      md << " " << (rank == 1 ? "**" + cell + "**" : cell) << " |";
    }
    md << "\n";
  }
  return md.str() + "\n";
}

std::string flips_markdown(const Comparison& c) {
  std::ostringstream md;
  md << "## Ranking flips\n\n"
     << "Where two entries swap places from one threshold to the next, a single threshold would "
        "crown a different method.\n\n";
  std::vector<std::pair<std::string, std::string>> metrics = {{"mase_t", "MASE t"},
                                                              {"median_t", "median e_t"}};
  if (!c.rank_metric.empty()) metrics.emplace_back(c.rank_metric, "`" + c.rank_metric + "`");
  for (const auto& [metric, label] : metrics) {
    md << "- by " << label << ": ";
    bool any = false;
    for (const RankFlip& f : c.flips) {
      if (f.metric != metric) continue;
      md << (any ? "; " : "") << "between " << threshold_text(f.from) << " and "
         << threshold_text(f.to) << " `" << f.better_before << "` and `" << f.better_after
         << "` swap (`" << f.better_before << "` better at " << threshold_text(f.from) << ", `"
         << f.better_after << "` at " << threshold_text(f.to) << ")";
      any = true;
    }
    md << (any ? "" : "no strict swap between consecutive thresholds") << "\n";
  }
  return md.str() + "\n";
}

std::string auc_table(const Comparison& c) {
  std::ostringstream md;
  md << "## Area under the curve over the thresholds\n\n"
     << "Each run's own AUCs (trapezoid rule over its thresholds"
     << (c.kind == RunKind::kAbsolute ? "; the all-queries row, threshold 0, left out" : "")
     << "); lower is better.\n\n"
     << "| entry | median e_t (m) | median e_R (deg) | MASE t | MASE R |\n"
     << "|---|---:|---:|---:|---:|\n";
  for (const CompareEntry& e : c.entries) {
    md << "| `" << e.name << "` | " << format_metric(e.auc.median_t) << " | "
       << format_metric(e.auc.median_r) << " | " << format_metric(e.auc.mase_t) << " | "
       << format_metric(e.auc.mase_r) << " |\n";
  }
  return md.str() + "\n";
}

const char* entry_colour(const Comparison& c, size_t index) {
  static const char* kPalette[] = {kModelColour, "#27ae60", "#8e44ad", "#e67e22",
                                   "#16a085",    "#b7950b", "#34495e", "#c2185b"};
  const CompareEntry& e = c.entries[index];
  if (e.source == "naive") return kNaiveColour;
  if (e.source == "closest_map_frame") return "#606060";
  return kPalette[index % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

// Data of compare_errors: threshold, then MASE t and median e_t of every entry.
std::string errors_dat(const Comparison& c) {
  std::ostringstream out;
  out << "# threshold";
  for (const CompareEntry& e : c.entries) out << ", " << e.name << " mase_t, median_t";
  out << "\n";
  for (size_t k = 0; k < c.thresholds.size(); ++k) {
    out << dat_number(c.thresholds[k]);
    for (const CompareEntry& e : c.entries) {
      out << ' ' << dat_number(e.rows[k].mase_t) << ' ' << dat_number(e.rows[k].median_t);
    }
    out << '\n';
  }
  return out.str();
}

std::string errors_script(const Comparison& c) {
  std::ostringstream s;
  s << gnuplot_terminal(1400, 560) << "set output 'compare_errors.png'\n"
    << "set datafile missing 'NaN'\nset grid\nset key outside right top font ',9'\n"
    << "set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n"
    << "set xlabel 'overlap threshold tau'\n"
    << "set multiplot layout 1,2 title 'MASE t and median e_t vs overlap threshold, per entry'\n";
  for (int panel = 0; panel < 2; ++panel) {
    s << (panel == 0 ? "set title 'MASE t (1 = no better than naive)'\nset ylabel 'MASE t'\n"
                     : "set title 'median e_t'\nset ylabel 'median e_t (m)'\n")
      << "plot ";
    for (size_t i = 0; i < c.entries.size(); ++i) {
      s << (i ? ", " : "") << "'compare_errors.dat' using 1:" << 2 + 2 * i + panel
        << " with linespoints lw 2 pt 7 lc rgb '" << entry_colour(c, i) << "' title "
        << gnuplot_quote(c.entries[i].name);
    }
    s << "\n";
  }
  s << "unset multiplot\n";
  return s.str();
}

// Data of compare_auc: index, name, colour, AUC median_t, median_r, mase_t, mase_r.
std::string auc_dat(const Comparison& c) {
  std::ostringstream out;
  out << "# index name colour auc_median_t auc_median_r auc_mase_t auc_mase_r\n";
  for (size_t i = 0; i < c.entries.size(); ++i) {
    const CompareEntry& e = c.entries[i];
    std::string name = e.name;
    std::replace(name.begin(), name.end(), '"', '\'');
    out << i << " \"" << name << "\" " << std::stoul(entry_colour(c, i) + 1, nullptr, 16) << ' '
        << dat_number(e.auc.median_t) << ' ' << dat_number(e.auc.median_r) << ' '
        << dat_number(e.auc.mase_t) << ' ' << dat_number(e.auc.mase_r) << '\n';
  }
  return out.str();
}

std::string auc_script(const Comparison& c) {
  std::ostringstream s;
  s << gnuplot_terminal(1500, 480) << "set output 'compare_auc.png'\n"
    << "set datafile missing 'NaN'\nset style fill solid 0.85 border -1\nset boxwidth 0.6\n"
    << "set grid ytics\nset yrange [0:*]\nset xrange [-0.6:" << c.entries.size() - 0.4 << "]\n"
    << "set xtics rotate by -30 noenhanced\nunset key\n"
    << "set multiplot layout 1,4 title 'AUC over the overlap thresholds (lower is better)'\n";
  const char* titles[] = {"median e_t (m)", "median e_R (deg)", "MASE t", "MASE R"};
  for (int m = 0; m < 4; ++m) {
    s << "set title '" << titles[m] << "'\n"
      << "plot 'compare_auc.dat' using 1:" << 4 + m << ":3:xtic(2) with boxes lc rgb variable\n";
  }
  s << "unset multiplot\n";
  return s.str();
}

CompareFigures draw_figures(ReportWriter& writer, const Comparison& c) {
  CompareFigures figures;
  if (!writer.plots()) return figures;
  writer.write_plot_data("compare_errors.dat", errors_dat(c));
  figures.errors = writer.figure("compare_errors", errors_script(c));
  writer.write_plot_data("compare_auc.dat", auc_dat(c));
  figures.auc = writer.figure("compare_auc", auc_script(c));
  return figures;
}

}  // namespace

std::string compare_csv(const Comparison& c) {
  std::ostringstream csv;
  csv << "threshold,entry,median_t,median_r,mase_t,mase_r,rank_mase_t,rank_median_t";
  if (!c.rank_metric.empty()) {
    csv << ',' << csv_field(c.rank_metric) << ',' << csv_field("rank_" + c.rank_metric);
  }
  csv << '\n';
  const auto rank = [](int r) { return r > 0 ? std::to_string(r) : std::string(); };
  for (size_t k = 0; k < c.thresholds.size(); ++k) {
    for (const CompareEntry& e : c.entries) {
      const CompareMetrics& m = e.rows[k];
      csv << csv_number(c.thresholds[k]) << ',' << csv_field(e.name) << ','
          << csv_number(m.median_t) << ',' << csv_number(m.median_r) << ',' << csv_number(m.mase_t)
          << ',' << csv_number(m.mase_r) << ',' << rank(e.rank_mase_t[k]) << ','
          << rank(e.rank_median_t[k]);
      if (!c.rank_metric.empty()) {
        csv << ',' << csv_number(m.ranked) << ',' << rank(e.rank_ranked[k]);
      }
      csv << '\n';
    }
  }
  return csv.str();
}

json compare_json(const Comparison& c) {
  json out;
  out["kind"] = to_string(c.kind);
  out["protocol"] = c.protocol;
  out["forced"] = c.forced;
  out["rank_metric"] = c.rank_metric.empty() ? json(nullptr) : json(c.rank_metric);
  out["thresholds"] = c.thresholds;
  out["runs"] = json::array();
  for (size_t i = 0; i < c.runs.size(); ++i) {
    out["runs"].push_back({{"name", c.runs[i]}, {"dir", c.run_dirs[i]}});
  }
  out["entries"] = json::array();
  out["auc"] = json::object();
  for (const CompareEntry& e : c.entries) {
    out["entries"].push_back({{"name", e.name}, {"run", e.run}, {"source", e.source}});
    out["auc"][e.name] = metrics_json(e.auc);
  }
  out["rows"] = json::array();
  for (size_t k = 0; k < c.thresholds.size(); ++k) {
    json row = {{"threshold", c.thresholds[k]}, {"entries", json::object()}};
    for (const CompareEntry& e : c.entries) {
      json m = metrics_json(e.rows[k]);
      m["count"] = number_json(e.counts[k]);
      m["rank_mase_t"] = e.rank_mase_t[k] > 0 ? json(e.rank_mase_t[k]) : json(nullptr);
      m["rank_median_t"] = e.rank_median_t[k] > 0 ? json(e.rank_median_t[k]) : json(nullptr);
      if (!c.rank_metric.empty()) {
        m[c.rank_metric] = number_json(e.rows[k].ranked);
        m["rank_" + c.rank_metric] = e.rank_ranked[k] > 0 ? json(e.rank_ranked[k]) : json(nullptr);
      }
      row["entries"][e.name] = m;
    }
    out["rows"].push_back(row);
  }
  out["flips"] = json::array();
  for (const RankFlip& f : c.flips) {
    out["flips"].push_back({{"metric", f.metric},
                            {"from", f.from},
                            {"to", f.to},
                            {"better_before", f.better_before},
                            {"better_after", f.better_after}});
  }
  out["protocol_differences"] = json::array();
  for (const ProtocolDifference& d : c.differences) {
    out["protocol_differences"].push_back({{"field", d.field},
                                           {"reference_run", d.reference_run},
                                           {"reference_value", d.reference_value},
                                           {"run", d.run},
                                           {"value", d.value}});
  }
  return out;
}

std::string compare_markdown(const Comparison& c, const CompareFigures& figures) {
  std::ostringstream md;
  md << "# Protocol card" << (c.scene.empty() ? "" : ": " + c.scene) << ", " << c.entries.size()
     << " entries (" << to_string(c.kind) << " poses)\n\n"
     << "| entry | run directory | what |\n|---|---|---|\n";
  for (const CompareEntry& e : c.entries) {
    const size_t run =
        static_cast<size_t>(std::find(c.runs.begin(), c.runs.end(), e.run) - c.runs.begin());
    md << "| `" << e.name << "` | `" << c.run_dirs[run] << "` | " << source_text(e) << " |\n";
  }
  md << "\n" << protocol_markdown(c);
  md << "## Per threshold\n\n"
     << "Lower is better. In parentheses the entry's rank at that threshold (1 = best, in bold; "
        "equal values share a rank); MASE below 1 beats the naive model on the same "
     << (c.kind == RunKind::kAbsolute ? "queries" : "pairs") << ".\n\n"
     << metric_table(c, "MASE t (rank by MASE t)", &CompareMetrics::mase_t,
                     &CompareEntry::rank_mase_t)
     << metric_table(c,
                     c.direction ? "median e_t in degrees, the angle between translation "
                                   "directions (rank by median e_t)"
                                 : "median e_t in metres (rank by median e_t)",
                     &CompareMetrics::median_t, &CompareEntry::rank_median_t)
     << metric_table(c, "MASE R", &CompareMetrics::mase_r, nullptr)
     << metric_table(c, "median e_R in degrees", &CompareMetrics::median_r, nullptr)
     << (c.rank_metric.empty()
             ? std::string()
             : metric_table(
                   c,
                   str_cat("`", c.rank_metric, "` (rank by it; ",
                           higher_is_better(c.rank_metric) ? "higher" : "lower", " is better)"),
                   &CompareMetrics::ranked, &CompareEntry::rank_ranked))
     << markdown_image("MASE t and median e_t vs threshold", figures.errors);
  md << flips_markdown(c) << auc_table(c) << markdown_image("AUC per entry", figures.auc);
  md << "## Files\n\n"
     << "- `compare.csv`: one row per threshold and entry (median_t, median_r, mase_t, mase_r, "
        "rank_mase_t, rank_median_t)\n"
     << "- `compare.json`: the protocol, entries, rows, AUCs, flips and protocol differences\n"
     << "- `plots/`: the figures with their gnuplot data (.dat) and scripts (.gp)\n";
  return md.str();
}

ReportFiles write_compare_report(const std::string& dir, const Comparison& comparison, bool plots) {
  for (const std::string& run : comparison.run_dirs) {
    std::error_code error;
    if (std::filesystem::equivalent(dir, run, error)) {
      throw InputError(str_cat("--out ", dir, " is the compared run directory ", run,
                               ": its report.md would be overwritten; write the card elsewhere"));
    }
  }
  ReportWriter writer(dir, plots);
  writer.write("compare.csv", compare_csv(comparison));
  writer.write("compare.json", compare_json(comparison).dump(1) + "\n");
  const CompareFigures figures = draw_figures(writer, comparison);
  ReportFiles files = writer.finish(compare_markdown(comparison, figures), {});
  // compare.md (and compare.html) are the pages as finish() wrote them, warnings included.
  for (const auto& [page, copy] : {std::pair<std::string, std::string>{"report.md", "compare.md"},
                                   {"report.html", "compare.html"}}) {
    const std::string from = join_path(dir, page);
    if (!is_file(from)) continue;
    write_text_atomic(join_path(dir, copy), read_file(from));
    files.files.push_back(join_path(dir, copy));
  }
  return files;
}

}  // namespace rpr
