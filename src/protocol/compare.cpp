// rpr compare: ranks, flips and the comparison of read runs (protocol/compare.h).
#include "protocol/compare.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "protocol/compare_internal.h"
#include "util/error.h"

namespace rpr {

namespace {

using nlohmann::json;

constexpr double kThresholdTolerance = 1e-9;
constexpr double kTieTolerance = 1e-12;

bool same_value(double a, double b) {
  return a == b || std::abs(a - b) <= kTieTolerance * std::max(std::abs(a), std::abs(b));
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

}  // namespace

std::string to_string(RunKind kind) { return kind == RunKind::kAbsolute ? "absolute" : "relative"; }

bool higher_is_better(const std::string& key) {
  for (const char* prefix : {"precision_", "auc_", "pose_auc_", "within_"}) {
    if (key.rfind(prefix, 0) == 0) return true;
  }
  return key == "frames_estimated";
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

}  // namespace rpr
