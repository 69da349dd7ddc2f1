#include "protocol/compare.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"
#include "util/text.h"

namespace rpr {

namespace {

using nlohmann::json;

constexpr const char* kMetricsFile = "metrics.json";
constexpr double kThresholdTolerance = 1e-9;
constexpr double kTieTolerance = 1e-12;

// The keys of the four compared metrics in a run's rows and AUCs, in CompareMetrics order.
struct MetricKeys {
  const char* median_t;
  const char* median_r;
  const char* mase_t;
  const char* mase_r;
};

// `direction`: rpr score --translation direction, whose translation error is an angle
// (median_t_deg).
MetricKeys metric_keys(RunKind kind, bool direction) {
  const char* median_t = direction ? "median_t_deg" : "median_t";
  if (kind == RunKind::kAbsolute) return {median_t, "median_r", "mase_t", "mase_r"};
  return {median_t, "median_r", "mase_t_l1", "mase_r_l1"};
}

// The baselines a run of each kind may carry, after "model".
std::vector<std::string> baseline_sources(RunKind kind) {
  if (kind == RunKind::kAbsolute) return {"naive", "closest_map_frame"};
  return {"naive"};
}

std::string json_type_text(const json& value) {
  if (value.is_null()) return "null";
  if (value.is_boolean()) return "a boolean";
  if (value.is_number()) return "a number";
  if (value.is_string()) return "the string '" + value.get<std::string>() + "'";
  if (value.is_array()) return "an array";
  return "an object";
}

[[noreturn]] void bad_key(const std::string& file, const std::string& key,
                          const std::string& expected, const json* found) {
  throw InputError(str_cat(file, ": key '", key, "': expected ", expected, ", found ",
                           found ? json_type_text(*found) : "nothing (the key is missing)"));
}

std::string key_path(const std::string& parent, const std::string& child) {
  return parent.empty() ? child : parent + "." + child;
}

// object[name], which must exist; `parent` is the object's own key path.
const json& member(const json& object, const std::string& name, const std::string& file,
                   const std::string& parent) {
  const auto it = object.find(name);
  if (it == object.end()) bad_key(file, key_path(parent, name), "a value", nullptr);
  return *it;
}

const json& object_member(const json& object, const std::string& name, const std::string& file,
                          const std::string& parent) {
  const json& value = member(object, name, file, parent);
  if (!value.is_object()) bad_key(file, key_path(parent, name), "an object", &value);
  return value;
}

// A metric value: a number, or null for "no value" (NaN).
double metric_value(const json& object, const std::string& name, const std::string& file,
                    const std::string& parent) {
  const json& value = member(object, name, file, parent);
  if (value.is_null()) return NAN;
  if (!value.is_number()) bad_key(file, key_path(parent, name), "a number or null", &value);
  return value.get<double>();
}

CompareMetrics read_metrics(const json& object, const MetricKeys& keys, const std::string& file,
                            const std::string& parent, const std::string& rank_metric) {
  CompareMetrics m;
  if (!rank_metric.empty()) m.ranked = metric_value(object, rank_metric, file, parent);
  m.median_t = metric_value(object, keys.median_t, file, parent);
  m.median_r = metric_value(object, keys.median_r, file, parent);
  m.mase_t = metric_value(object, keys.mase_t, file, parent);
  m.mase_r = metric_value(object, keys.mase_r, file, parent);
  return m;
}

CompareMetrics read_auc(const json& auc, const MetricKeys& keys, const std::string& source,
                        const std::string& file, const std::string& rank_metric) {
  const auto one = [&](const char* key) {
    return metric_value(object_member(auc, key, file, "auc"), source, file, key_path("auc", key));
  };
  CompareMetrics m;
  m.median_t = one(keys.median_t);
  m.median_r = one(keys.median_r);
  m.mase_t = one(keys.mase_t);
  m.mase_r = one(keys.mase_r);
  if (!rank_metric.empty()) m.ranked = one(rank_metric.c_str());
  return m;
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(str_cat(path, ": cannot be opened for reading"));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(str_cat(path, ": cannot be read"));
  return text.str();
}

json parse_metrics_file(const std::string& dir, const std::string& path) {
  if (!is_directory(dir)) {
    throw InputError(
        str_cat(dir, ": not a directory (expected a run directory of rpr eval or rpr score)"));
  }
  if (!is_file(path)) {
    throw InputError(str_cat(dir, ": no ", kMetricsFile,
                             " (expected a run directory of rpr eval or rpr score)"));
  }
  json root;
  try {
    root = json::parse(read_whole_file(path));
  } catch (const json::parse_error& e) {
    throw InputError(str_cat(path, ": not valid JSON (", e.what(), ")"));
  }
  if (!root.is_object()) bad_key(path, "(top level)", "an object", &root);
  return root;
}

// "(absent)", 'text' for strings, the JSON text otherwise.
std::string value_text(const json* value) {
  if (!value) return "(absent)";
  if (value->is_string()) return "'" + value->get<std::string>() + "'";
  return value->dump();
}

// The protocol's leaves by dotted key (objects are walked, arrays are one value).
void flatten(const json& value, const std::string& prefix, std::map<std::string, json>* out) {
  if (value.is_object() && !value.empty()) {
    for (const auto& [key, child] : value.items()) flatten(child, key_path(prefix, key), out);
  } else {
    (*out)[prefix] = value;
  }
}

// The position of a key in the card's order of the protocol (as issue 9 lists the fields), the
// keys it does not know after them.
int key_rank(const std::string& key) {
  static const std::vector<std::string> order = {
      "kind",          "dataset",       "format",     "name",          "root",
      "train_source",  "test_source",   "overlap",    "method",        "near",
      "far",           "grid_u",        "grid_v",     "grid_depth",    "max_rotation_deg",
      "symmetric",     "depth",         "downsample", "stride",        "focal",
      "abs_tolerance", "rel_tolerance", "thresholds", "mase_reference"};
  return static_cast<int>(std::find(order.begin(), order.end(), key) - order.begin());
}

// Orders dotted fields ("dataset.name") by key_rank of each component, then by name.
bool field_before(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string ka, kb;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(sa, ka, '.'));
    const bool more_b = static_cast<bool>(std::getline(sb, kb, '.'));
    if (!more_a || !more_b) return !more_a && more_b;
    if (ka != kb) return std::make_pair(key_rank(ka), ka) < std::make_pair(key_rank(kb), kb);
  }
}

// The object's keys in card order.
std::vector<std::string> ordered_keys(const json& object) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : object.items()) keys.push_back(key);
  std::stable_sort(keys.begin(), keys.end(), field_before);
  return keys;
}

bool same_value(double a, double b) {
  return a == b || std::abs(a - b) <= kTieTolerance * std::max(std::abs(a), std::abs(b));
}

std::string threshold_text(double threshold) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", threshold);
  return buffer;
}

std::string difference_text(const ProtocolDifference& d, const std::string& reference_path,
                            const std::string& path) {
  return str_cat(d.field, ": ", d.reference_value, " in ", d.reference_run, " (", reference_path,
                 "), ", d.value, " in ", d.run, " (", path, ")");
}

size_t threshold_index(const std::vector<double>& thresholds, double threshold) {
  for (size_t i = 0; i < thresholds.size(); ++i) {
    if (std::abs(thresholds[i] - threshold) <= kThresholdTolerance) return i;
  }
  return thresholds.size();
}

std::vector<double> threshold_union(const std::vector<CompareRun>& runs) {
  std::vector<double> all;
  for (const CompareRun& run : runs)
    all.insert(all.end(), run.thresholds.begin(), run.thresholds.end());
  std::sort(all.begin(), all.end());
  std::vector<double> out;
  for (double t : all) {
    if (out.empty() || t - out.back() > kThresholdTolerance) out.push_back(t);
  }
  return out;
}

// The entry of `run` with the given source, aligned to `thresholds`.
CompareEntry make_entry(const CompareRun& run, const RunEntry& source, std::string name,
                        const std::vector<double>& thresholds) {
  CompareEntry entry;
  entry.name = std::move(name);
  entry.run = run.name;
  entry.source = source.source;
  entry.rows.resize(thresholds.size());
  entry.counts.assign(thresholds.size(), NAN);
  for (size_t i = 0; i < run.thresholds.size(); ++i) {
    const size_t k = threshold_index(thresholds, run.thresholds[i]);
    entry.rows[k] = source.rows[i];
    entry.counts[k] = run.counts[i];
  }
  entry.auc = source.auc;
  return entry;
}

void rank_entries(std::vector<CompareEntry>* entries, size_t thresholds, bool higher_better) {
  for (CompareEntry& e : *entries) {
    e.rank_mase_t.assign(thresholds, 0);
    e.rank_median_t.assign(thresholds, 0);
    e.rank_ranked.assign(thresholds, 0);
  }
  for (size_t k = 0; k < thresholds; ++k) {
    std::vector<double> mase, median, ranked;
    for (const CompareEntry& e : *entries) {
      mase.push_back(e.rows[k].mase_t);
      median.push_back(e.rows[k].median_t);
      ranked.push_back(higher_better ? -e.rows[k].ranked : e.rows[k].ranked);
    }
    const std::vector<int> by_mase = competition_ranks(mase);
    const std::vector<int> by_median = competition_ranks(median);
    const std::vector<int> by_ranked = competition_ranks(ranked);
    for (size_t i = 0; i < entries->size(); ++i) {
      (*entries)[i].rank_mase_t[k] = by_mase[i];
      (*entries)[i].rank_median_t[k] = by_median[i];
      (*entries)[i].rank_ranked[k] = by_ranked[i];
    }
  }
}

std::vector<RankFlip> find_flips(const std::vector<CompareEntry>& entries,
                                 const std::vector<double>& thresholds, const std::string& metric,
                                 std::vector<int> CompareEntry::*ranks) {
  std::vector<RankFlip> flips;
  for (size_t k = 0; k + 1 < thresholds.size(); ++k) {
    for (size_t i = 0; i < entries.size(); ++i) {
      for (size_t j = i + 1; j < entries.size(); ++j) {
        const int a0 = (entries[i].*ranks)[k], b0 = (entries[j].*ranks)[k];
        const int a1 = (entries[i].*ranks)[k + 1], b1 = (entries[j].*ranks)[k + 1];
        if (a0 == 0 || b0 == 0 || a1 == 0 || b1 == 0) continue;
        if ((a0 < b0) == (a1 < b1) || a0 == b0 || a1 == b1) continue;
        const bool i_first = a0 < b0;
        flips.push_back({metric, thresholds[k], thresholds[k + 1],
                         i_first ? entries[i].name : entries[j].name,
                         i_first ? entries[j].name : entries[i].name});
      }
    }
  }
  return flips;
}

// The directory's last component ("runs/a/" -> "a", "." -> the working directory's name).
std::string run_name_of(const std::string& dir) {
  std::filesystem::path path = std::filesystem::absolute(dir).lexically_normal();
  if (path.filename().empty()) path = path.parent_path();
  return path.filename().string();
}

std::vector<std::string> split_names(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const std::string& n : names) {
    std::string part;
    std::istringstream in(n);
    while (std::getline(in, part, ',')) out.push_back(part);
    if (!n.empty() && n.back() == ',') out.push_back("");
  }
  return out;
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

std::string to_string(RunKind kind) { return kind == RunKind::kAbsolute ? "absolute" : "relative"; }

bool higher_is_better(const std::string& key) {
  for (const char* prefix : {"precision_", "auc_", "pose_auc_", "within_"}) {
    if (key.rfind(prefix, 0) == 0) return true;
  }
  return key == "frames_estimated";
}

CompareRun read_compare_run(const std::string& dir, const std::string& name,
                            const std::string& rank_metric) {
  CompareRun run;
  run.dir = dir;
  run.path = join_path(dir, kMetricsFile);
  run.name = name;
  const std::string& file = run.path;
  const json root = parse_metrics_file(dir, file);

  if (const auto it = root.find("kind"); it != root.end()) {
    if (!it->is_string() || (*it != "relative" && *it != "absolute")) {
      bad_key(file, "kind", "\"relative\" or \"absolute\"", &*it);
    }
    run.kind = *it == "absolute" ? RunKind::kAbsolute : RunKind::kRelative;
  }
  if (const auto it = root.find("scene"); it != root.end() && it->is_string()) run.scene = *it;
  if (const auto it = root.find("translation"); it != root.end()) {
    if (!it->is_string() || (*it != "metric" && *it != "direction")) {
      bad_key(file, "translation", "\"metric\" or \"direction\"", &*it);
    }
    run.direction = *it == "direction";
  }
  if (const auto it = root.find("protocol"); it != root.end() && !it->is_null()) {
    if (!it->is_object()) bad_key(file, "protocol", "an object", &*it);
    run.protocol = *it;
  }

  const json& rows = member(root, "rows", file, "");
  if (!rows.is_array() || rows.empty()) bad_key(file, "rows", "a non-empty array", &rows);
  const MetricKeys keys = metric_keys(run.kind, run.direction);
  const char* count_key = run.kind == RunKind::kAbsolute ? "queries" : "pairs";
  run.entries.push_back({"model", {}, {}});
  for (const std::string& source : baseline_sources(run.kind)) {
    if (rows[0].is_object() && rows[0].contains(source)) run.entries.push_back({source, {}, {}});
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::string row_key = str_cat("rows[", i, "]");
    const json& row = rows[i];
    if (!row.is_object()) bad_key(file, row_key, "an object", &row);
    const json& threshold = member(row, "threshold", file, row_key);
    if (!threshold.is_number()) {
      bad_key(file, key_path(row_key, "threshold"), "a number", &threshold);
    }
    const double t = threshold.get<double>();
    if (!std::isfinite(t) || (!run.thresholds.empty() && t <= run.thresholds.back())) {
      throw InputError(str_cat(file, ": key '", row_key, ".threshold': ", t,
                               " is not a finite threshold above the previous row's (",
                               run.thresholds.empty() ? NAN : run.thresholds.back(), ")"));
    }
    run.thresholds.push_back(t);
    const auto count = row.find(count_key);
    run.counts.push_back(count != row.end() && count->is_number() ? count->get<double>() : NAN);
    for (RunEntry& entry : run.entries) {
      const std::string entry_key = key_path(row_key, entry.source);
      entry.rows.push_back(read_metrics(object_member(row, entry.source, file, row_key), keys, file,
                                        entry_key, rank_metric));
    }
  }
  const json& auc = object_member(root, "auc", file, "");
  for (RunEntry& entry : run.entries) {
    entry.auc = read_auc(auc, keys, entry.source, file, rank_metric);
  }
  return run;
}

std::vector<ProtocolDifference> protocol_differences(const CompareRun& reference,
                                                     const CompareRun& run) {
  std::vector<ProtocolDifference> out;
  if (!reference.protocol.is_object() || !run.protocol.is_object()) {
    const auto presence = [](const CompareRun& r) {
      return r.protocol.is_object() ? std::string("present") : std::string("(absent)");
    };
    out.push_back({"protocol", reference.name, presence(reference), run.name, presence(run)});
    return out;
  }
  std::map<std::string, json> a, b;
  flatten(reference.protocol, "", &a);
  flatten(run.protocol, "", &b);
  std::vector<std::string> fields;
  fields.reserve(a.size() + b.size());
  for (const auto& [key, value] : a) fields.push_back(key);
  for (const auto& [key, value] : b) {
    if (!a.count(key)) fields.push_back(key);
  }
  std::stable_sort(fields.begin(), fields.end(), field_before);
  for (const std::string& field : fields) {
    const auto ia = a.find(field), ib = b.find(field);
    const json* va = ia == a.end() ? nullptr : &ia->second;
    const json* vb = ib == b.end() ? nullptr : &ib->second;
    if (va && vb && *va == *vb) continue;
    out.push_back({field, reference.name, value_text(va), run.name, value_text(vb)});
  }
  if (reference.kind != run.kind && !a.count("kind")) {
    out.push_back({"kind", reference.name, "'" + to_string(reference.kind) + "'", run.name,
                   "'" + to_string(run.kind) + "'"});
  }
  return out;
}

std::vector<int> competition_ranks(const std::vector<double>& values) {
  std::vector<size_t> order;
  for (size_t i = 0; i < values.size(); ++i) {
    if (std::isfinite(values[i])) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return values[a] < values[b]; });
  std::vector<int> ranks(values.size(), 0);
  for (size_t p = 0; p < order.size(); ++p) {
    const bool tie = p > 0 && same_value(values[order[p]], values[order[p - 1]]);
    ranks[order[p]] = tie ? ranks[order[p - 1]] : static_cast<int>(p + 1);
  }
  return ranks;
}

Comparison compare_runs(const std::vector<CompareRun>& runs, const CompareOptions& options) {
  if (runs.size() < 2) {
    throw InputError(str_cat("rpr compare needs at least 2 run directories, got ", runs.size()));
  }
  Comparison c;
  c.kind = runs.front().kind;
  c.direction = runs.front().direction;
  for (const CompareRun& run : runs) {
    if (run.direction != c.direction) {  // not comparable even with --force: metres vs degrees
      throw InputError(str_cat(run.path, ": translation errors in ",
                               run.direction ? "degrees (--translation direction)" : "metres",
                               ", but ", runs.front().path, "'s are in ",
                               c.direction ? "degrees" : "metres",
                               "; compare runs scored the same way"));
    }
  }
  c.protocol = runs.front().protocol;
  c.scene = runs.front().scene;
  if (c.protocol.is_object() && c.protocol.contains("dataset")) {
    const json& dataset = c.protocol["dataset"];
    if (dataset.is_object() && dataset.contains("name") && dataset["name"].is_string()) {
      c.scene = dataset["name"];
    }
  }
  c.forced = options.force;
  for (const CompareRun& run : runs) {
    c.runs.push_back(run.name);
    c.run_dirs.push_back(run.dir);
  }

  std::vector<std::string> lines;
  for (size_t i = 1; i < runs.size(); ++i) {
    for (ProtocolDifference& d : protocol_differences(runs.front(), runs[i])) {
      lines.push_back(difference_text(d, runs.front().path, runs[i].path));
      c.differences.push_back(std::move(d));
    }
  }
  if (!c.differences.empty() && !options.force) {
    std::string message =
        "the runs were not evaluated under one protocol (compare them anyway with --force):";
    for (const std::string& line : lines) message += "\n  " + line;
    throw InputError(message);
  }

  c.thresholds = threshold_union(runs);
  std::map<std::string, std::string> owner;  // entry name -> where it comes from
  const auto add = [&](const CompareRun& run, const RunEntry& source, const std::string& name) {
    const std::string where = str_cat(run.dir, " (", source.source, ")");
    if (const auto it = owner.find(name); it != owner.end()) {
      throw InputError(str_cat("two entries are named '", name, "': ", it->second, " and ", where,
                               "; name them with --names"));
    }
    owner[name] = where;
    c.entries.push_back(make_entry(run, source, name, c.thresholds));
  };
  for (const CompareRun& run : runs) add(run, run.entries.front(), run.name);
  if (options.with_baselines) {
    const CompareRun& first = runs.front();
    for (const std::string& source : baseline_sources(first.kind)) {
      const auto it = std::find_if(first.entries.begin(), first.entries.end(),
                                   [&](const RunEntry& e) { return e.source == source; });
      if (it == first.entries.end()) {
        bad_key(first.path, "rows[0]." + source, str_cat("an object (--with-baselines)"), nullptr);
      }
      add(first, *it, source);
    }
  }
  c.rank_metric = options.rank_metric;
  rank_entries(&c.entries, c.thresholds.size(), higher_is_better(c.rank_metric));
  c.flips = find_flips(c.entries, c.thresholds, "mase_t", &CompareEntry::rank_mase_t);
  const std::vector<RankFlip> by_median =
      find_flips(c.entries, c.thresholds, "median_t", &CompareEntry::rank_median_t);
  c.flips.insert(c.flips.end(), by_median.begin(), by_median.end());
  if (!c.rank_metric.empty()) {
    const std::vector<RankFlip> by_ranked =
        find_flips(c.entries, c.thresholds, c.rank_metric, &CompareEntry::rank_ranked);
    c.flips.insert(c.flips.end(), by_ranked.begin(), by_ranked.end());
  }
  return c;
}

Comparison load_comparison(const std::vector<std::string>& dirs, const CompareOptions& options) {
  if (dirs.size() < 2) {
    throw InputError(str_cat("rpr compare needs at least 2 run directories, got ", dirs.size()));
  }
  const std::vector<std::string> names = split_names(options.names);
  if (!options.names.empty() && names.size() != dirs.size()) {
    throw InputError(str_cat("--names gives ", names.size(), " names for ", dirs.size(),
                             " run directories; give one name per directory, in order"));
  }
  std::vector<CompareRun> runs;
  for (size_t i = 0; i < dirs.size(); ++i) {
    const std::string name = names.empty() ? run_name_of(dirs[i]) : names[i];
    if (name.empty()) {
      throw InputError(str_cat("--names: name ", i + 1, " (for ", dirs[i], ") is empty"));
    }
    runs.push_back(read_compare_run(dirs[i], name, options.rank_metric));
  }
  return compare_runs(runs, options);
}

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
    write_text_atomic(join_path(dir, copy), read_whole_file(from));
    files.files.push_back(join_path(dir, copy));
  }
  return files;
}

}  // namespace rpr
