#pragma once
// The protocol card of `rpr compare` (SPEC section 6, "Protocol card"; issue 9): several
// evaluated runs (`rpr eval`, `rpr score`) side by side, per overlap threshold.
//
// A run is a directory with the metrics.json of `rpr eval` / `rpr score`, of one of two kinds:
//   relative (no "kind" key, or "kind": "relative"): rows[i].{threshold, pairs, model, naive},
//     metric keys of metrics/sweep.h (median_t, median_r, mase_t_l1, mase_r_l1, ...);
//   absolute ("kind": "absolute"): rows[i].{threshold, queries, model, naive,
//     closest_map_frame, ...}, keys median_t, median_r, mase_t, mase_r; the row of threshold 0
//     (all queries) is a row like the others, the AUCs leave it out (as `rpr score` writes them).
// Both carry "auc": {metric: {"model", "naive", ["closest_map_frame"]}} and a "protocol" object
// {kind, dataset: {format, root, name, train_source, test_source}, overlap: {...}, thresholds}.
//
// Every run contributes its "model" entry; with_baselines adds the first run's "naive" (and, for
// an absolute run, "closest_map_frame") as entries. Per threshold each entry gets median e_t,
// median e_R, MASE t and MASE R, and a rank by MASE t and by median e_t among the entries with a
// value there (competition ranking "1 2 2 4": equal values share the better rank). A flip is a
// pair of entries whose order is strict at two consecutive thresholds and opposite between them.
//
// Runs are compared only when their protocols agree in every field (a run without "protocol"
// agrees with none); `force` compares them anyway and the card lists the differences.

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "report/report_writer.h"

namespace rpr {

struct CompareOptions {
  std::vector<std::string> names;  // entry names, one per run ("a,b" is split); empty: each
                                   // directory's last component
  bool force = false;              // compare runs whose protocols differ (the card lists them)
  bool with_baselines = false;     // add the first run's naive (and closest_map_frame) entries
  bool plots = true;               // draw the figures
  // One more metric of the runs' rows to show and rank by, any key rpr eval / rpr score write
  // per entry (for example precision_25cm_5deg, auc_vcre_90px, pose_auc_10deg,
  // mapfree median_vcre_px); empty: none. Higher is better for precision_*, auc_*, pose_auc_*,
  // within_* and frames_estimated, lower for every other key.
  std::string rank_metric;
};

// True when a larger value of the metric `key` is better (see CompareOptions::rank_metric).
bool higher_is_better(const std::string& key);

enum class RunKind { kRelative, kAbsolute };
// "relative" / "absolute".
std::string to_string(RunKind kind);

// The four compared metrics of one entry at one threshold (NaN: no value there).
struct CompareMetrics {
  double median_t = NAN;  // metres (absolute: camera-centre distance)
  double median_r = NAN;  // degrees
  double mase_t = NAN;    // relative: MASE t (L1); absolute: MASE t
  double mase_r = NAN;    // relative: MASE R (L1, Euler); absolute: MASE R
  double ranked = NAN;    // CompareOptions::rank_metric (NaN: none or no value)
};

// One entry of one run's metrics.json ("model", "naive" or "closest_map_frame").
struct RunEntry {
  std::string source;                // "model", "naive", "closest_map_frame"
  std::vector<CompareMetrics> rows;  // one per row of the run
  CompareMetrics auc;                // the run's AUCs of the four metrics
};

// One run directory as read from its metrics.json.
struct CompareRun {
  std::string dir;
  std::string path;                   // dir/metrics.json
  std::string name;                   // the entry name of its model
  RunKind kind = RunKind::kRelative;  // from the top-level "kind"
  bool direction = false;             // top-level "translation": "direction" (rpr score
                                      // --translation direction): e_t is an angle, median_t_deg
  nlohmann::json protocol;            // the "protocol" object; null when absent
  std::string scene;                  // top-level "scene" ("" when absent)
  std::vector<double> thresholds;     // rows[i].threshold, strictly increasing
  std::vector<double> counts;         // rows[i].pairs (relative) / queries (absolute); NaN: absent
  std::vector<RunEntry> entries;      // "model" first, then the baselines the file has
};

// A protocol field in which a run differs from the first run.
struct ProtocolDifference {
  std::string field;            // "dataset.name", "overlap.far", "thresholds", "protocol", ...
  std::string reference_run;    // the first run's name
  std::string reference_value;  // its value as text ("(absent)" when it lacks the field)
  std::string run;              // the differing run's name
  std::string value;
};

// Where the ranking of two entries flips between consecutive thresholds.
struct RankFlip {
  std::string metric;         // "mase_t" or "median_t"
  double from = 0.0;          // the lower threshold
  double to = 0.0;            // the next threshold
  std::string better_before;  // the entry ranked better at `from` ...
  std::string better_after;   // ... and the one ranked better at `to`
};

// One compared entry: values and ranks per threshold of Comparison::thresholds.
struct CompareEntry {
  std::string name;                  // unique within the comparison
  std::string run;                   // the run it comes from
  std::string source;                // "model", "naive", "closest_map_frame"
  std::vector<CompareMetrics> rows;  // per Comparison::thresholds
  std::vector<double> counts;        // pairs / queries per threshold (NaN: absent)
  std::vector<int> rank_mase_t;      // 1 = best; 0 = no value at this threshold
  std::vector<int> rank_median_t;
  std::vector<int> rank_ranked;  // by CompareOptions::rank_metric (all 0 without one)
  CompareMetrics auc;
};

struct Comparison {
  RunKind kind = RunKind::kRelative;  // the first run's
  bool direction = false;             // translation errors are angles (all runs alike)
  nlohmann::json protocol;            // the first run's "protocol" (null when absent)
  std::string scene;                  // its protocol's dataset.name, else its "scene"
  std::vector<std::string> runs;      // run names, in order
  std::vector<std::string> run_dirs;
  std::vector<double> thresholds;  // the union of the runs' thresholds, increasing
  std::vector<CompareEntry> entries;
  std::string rank_metric;                      // CompareOptions::rank_metric ("" none)
  std::vector<RankFlip> flips;                  // by metric (mase_t, median_t, rank_metric),
                                                // then threshold
  std::vector<ProtocolDifference> differences;  // empty unless forced
  bool forced = false;
};

// Reads dir/metrics.json (and the `rank_metric` of each row's entries and of "auc", when given).
// Throws InputError naming the file (and the key) for a missing directory or file, invalid JSON,
// or a missing / mistyped key.
CompareRun read_compare_run(const std::string& dir, const std::string& name,
                            const std::string& rank_metric = "");

// Every protocol field in which `run` differs from `reference`, with both values. A missing
// "protocol" differs from every protocol, a missing one included.
std::vector<ProtocolDifference> protocol_differences(const CompareRun& reference,
                                                     const CompareRun& run);

// Competition ranks of values where lower is better ("1 2 2 4"); values equal within a relative
// 1e-12 share a rank; NaN gets 0 and is not counted.
std::vector<int> competition_ranks(const std::vector<double>& values);

// Builds the comparison of already-read runs. Throws InputError for fewer than 2 runs, two
// entries with one name, or (unless options.force) protocol differences, listing every one.
Comparison compare_runs(const std::vector<CompareRun>& runs, const CompareOptions& options);

// Reads the runs (names from options.names, whose count must match) and compares them.
Comparison load_comparison(const std::vector<std::string>& dirs, const CompareOptions& options);

// compare.csv: "threshold,entry,median_t,median_r,mase_t,mase_r,rank_mase_t,rank_median_t",
// then "<rank_metric>,rank_<rank_metric>" with a rank metric. Entry names are CSV-quoted.
std::string compare_csv(const Comparison& comparison);
// compare.json: the protocol, runs, entries, rows, AUCs, flips and differences.
nlohmann::json compare_json(const Comparison& comparison);

// The figures of the card, as paths relative to the report ("" when not drawn).
struct CompareFigures {
  std::string errors;  // MASE t and median e_t vs threshold, one line per entry
  std::string auc;     // AUC bars of the four metrics, one bar per entry
};
// The card (compare.md) as Markdown.
std::string compare_markdown(const Comparison& comparison, const CompareFigures& figures);

// Writes compare.csv, compare.json, the figures, report.md and compare.md (the same page), and
// compare.html beside report.html where the writer makes one, into `dir`, atomically file by
// file. Throws InputError, before writing anything, when `dir` is one
// of the compared run directories (its own report.md would be overwritten).
ReportFiles write_compare_report(const std::string& dir, const Comparison& comparison, bool plots);

}  // namespace rpr
