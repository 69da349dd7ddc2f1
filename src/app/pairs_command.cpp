// rpr pairs: mine pairs by frustum or depth overlap, and the pair-file tools (stats, compare,
// filter, csv).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/cli.h"
#include "app/command_keys.h"
#include "app/commands.h"
#include "config/config.h"
#include "config/config_keys.h"
#include "config/options_io.h"
#include "data/pair_calibrate.h"
#include "data/pair_compare.h"
#include "data/pair_mining.h"
#include "data/pair_plots.h"
#include "data/pair_stats.h"
#include "eval/calibration_report.h"
#include "util/error.h"
#include "util/files.h"
#include "util/progress.h"
#include "util/text.h"

namespace rpr {

namespace {

struct MineFlags {
  CommonFlags common;
  std::string out_dir = "runs/pairs";
  std::string anchor_split;
  std::string query_split;
  int threads = -1;
  bool csv = false;
};

void log_warnings(const SplitFrames& split) {
  constexpr size_t kMaxShown = 20;
  for (size_t i = 0; i < split.warnings.size() && i < kMaxShown; ++i) {
    spdlog::warn("{}", split.warnings[i]);
  }
  if (split.warnings.size() > kMaxShown) {
    spdlog::warn("... and {} more warnings in {}", split.warnings.size() - kMaxShown, split.source);
  }
}

int run_mine(const MineFlags& flags) {
  setup_logging(flags.common);
  Config config = Config::load(flags.common.config_path, flags.common.overrides);
  const DatasetOptions dataset = read_dataset_options(config);
  PairMiningOptions mining = read_pair_mining_options(config, dataset.format);
  std::string anchor_split = "train";
  std::string query_split = "train";
  config.read("pairs.anchor_split", &anchor_split);
  config.read("pairs.query_split", &query_split);
  if (!flags.anchor_split.empty()) anchor_split = flags.anchor_split;
  if (!flags.query_split.empty()) query_split = flags.query_split;
  if (flags.threads >= 0) mining.threads = flags.threads;
  for (const std::string* split : {&anchor_split, &query_split}) {
    if (*split != "train" && *split != "test") {
      throw ConfigError(str_cat(
          "pairs.anchor_split / pairs.query_split must be train or test (got '", *split, "')"));
    }
  }
  config.check_keys();

  const OutputLock lock = lock_output_dir(flags.out_dir, "rpr pairs");
  const SplitFrames anchors = read_split(dataset, anchor_split);
  log_warnings(anchors);
  const bool same_split = anchor_split == query_split;
  SplitFrames queries;
  if (!same_split) {
    queries = read_split(dataset, query_split);
    log_warnings(queries);
  }
  const SplitFrames& query_frames = same_split ? anchors : queries;
  spdlog::info("scene '{}' ({}): {} {} frames x {} {} frames", dataset.scene_name(),
               to_string(dataset.format), anchors.frames.size(), anchor_split,
               query_frames.frames.size(), query_split);
  if (mining.method == OverlapMethod::kDepth) {
    spdlog::info(
        "overlap.method depth: loading the depth maps at 1/{} resolution; pairs are "
        "culled by the frustum tests (far {} m, rotation limit {} deg) first",
        mining.depth.downsample, mining.overlap.frustum.far, mining.overlap.max_rotation_deg);
  }

  PairMiningStats stats;
  Progress progress("mining pairs", anchors.frames.size(), !flags.common.quiet);
  std::vector<PairRecord> pairs =
      mine_pairs(anchors.frames, query_frames.frames, same_split, mining, &stats,
                 [&](uint64_t rows) { progress.add(rows); });
  progress.finish();
  spdlog::info(
      "{} candidate pairs, {:.1f}% culled, {} scored, {} kept (score > 0) in {:.2f} s on {} "
      "threads",
      stats.candidate_pairs, 100.0 * stats.culled_fraction(), stats.scored_pairs, stats.kept_pairs,
      stats.seconds, stats.threads);

  PairSet set = make_pair_set(dataset, anchors, query_frames, mining, std::move(pairs), stats);
  if (set.pairs.empty()) {
    if (stats.nonzero_pairs == 0) {
      throw InputError(str_cat("no pair of scene '", set.info.scene,
                               "' overlaps at all: check overlap.near/far, the rotation limit "
                               "and the dataset's poses"));
    }
    throw InputError(str_cat("no pairs with score in [", mining.min_score, ", ", mining.max_score,
                             "] (pairs.min_score / pairs.max_score): the ", stats.nonzero_pairs,
                             " overlapping pairs of scene '", set.info.scene, "' have scores in [",
                             stats.lowest_score, ", ", stats.highest_score, "]"));
  }
  ensure_directory(flags.out_dir);
  const std::string npy =
      join_path(flags.out_dir, str_cat("pairs_", anchor_split, "_", query_split, ".npy"));
  write_pair_set(npy, set);
  write_text_atomic(join_path(flags.out_dir, "config.yaml"), config.resolved_yaml());
  if (flags.csv) write_pairs_csv(npy.substr(0, npy.size() - 4) + ".csv", set);
  std::printf("pairs written to %s (%zu pairs; sidecar %s)\n", npy.c_str(), set.pairs.size(),
              pair_sidecar_path(npy).c_str());
  return kExitOk;
}

struct StatsFlags {
  std::vector<std::string> files;
  std::string out_dir;
  std::string target;  // a diameter table (data/pair_calibrate.h): ratios at its thresholds
  std::vector<double> thresholds = default_thresholds();
  bool quiet = false;
  bool plot = false;
};

int run_stats(const StatsFlags& flags) {
  for (double tau : flags.thresholds) {
    if (!(tau > 0 && tau <= 1)) {
      throw ConfigError(str_cat("--thresholds: each threshold must be in (0, 1] (got ", tau, ")"));
    }
  }
  if (flags.plot && flags.out_dir.empty()) throw ConfigError("--plot needs --out DIR");
  std::optional<DiameterTable> target;
  if (!flags.target.empty()) target = read_diameter_table(flags.target);
  const std::vector<double>& thresholds = target ? target->thresholds : flags.thresholds;
  std::vector<PairStats> stats;
  std::vector<std::string> splits;
  std::vector<std::string> methods;
  for (const std::string& file : flags.files) {
    const PairSet set = read_pair_set(file);
    stats.push_back(compute_pair_stats(set, thresholds));
    splits.push_back(set.info.anchor_split + " x " + set.info.query_split);
    methods.push_back(set.info.method);
  }
  if (std::adjacent_find(methods.begin(), methods.end(), std::not_equal_to<>()) != methods.end()) {
    for (size_t i = 0; i < stats.size(); ++i) stats[i].scene += " [" + methods[i] + "]";
  }
  // Rows are labelled by scene; when the files mix split pairs, by scene and splits.
  if (std::adjacent_find(splits.begin(), splits.end(), std::not_equal_to<>()) != splits.end()) {
    for (size_t i = 0; i < stats.size(); ++i) stats[i].scene += " (" + splits[i] + ")";
  }
  const std::string bins_md = bins_markdown(stats);
  const std::string diameter_md = diameter_markdown(stats);
  std::printf("Pairs per overlap bin\n\n%s\n%s", bins_md.c_str(), diameter_md.c_str());
  const std::string ratio_md = target ? target_ratio_markdown(stats, *target) : "";
  if (target) std::printf("\n%s", ratio_md.c_str());
  if (!flags.out_dir.empty()) {
    const OutputLock lock = lock_output_dir(flags.out_dir, "rpr pairs stats");
    ensure_directory(flags.out_dir);
    write_text_atomic(join_path(flags.out_dir, "pair_bins.csv"), bins_csv(stats));
    write_text_atomic(join_path(flags.out_dir, "pair_bins.md"), bins_md);
    write_text_atomic(join_path(flags.out_dir, "subspace_diameter.csv"), diameter_csv(stats));
    write_text_atomic(join_path(flags.out_dir, "subspace_diameter.md"), diameter_md);
    if (target) {
      write_text_atomic(join_path(flags.out_dir, "target_ratio.csv"),
                        target_ratio_csv(stats, *target));
      write_text_atomic(join_path(flags.out_dir, "target_ratio.md"), ratio_md);
    }
    std::printf("\nstatistics written to %s (pair_bins.{csv,md}, subspace_diameter.{csv,md})\n",
                flags.out_dir.c_str());
    if (flags.plot) {
      std::printf("overlap histogram: %s\n", plot_overlap_histogram(stats, flags.out_dir).c_str());
    }
  }
  return kExitOk;
}

struct CompareFlags {
  std::string a;
  std::string b;
  std::string out_dir;
  bool csv = false;
  bool no_plot = false;
};

int run_compare(const CompareFlags& flags) {
  const PairSet a = read_pair_set(flags.a);
  const PairSet b = read_pair_set(flags.b);
  // Labelled by method (frustum, depth); by file when both use the same one.
  std::string label_a = a.info.method;
  std::string label_b = b.info.method;
  if (label_a == label_b) {
    label_a = "A";
    label_b = "B";
  }
  const PairComparison comparison = compare_pair_sets(a, b, label_a, label_b, flags.a, flags.b);
  const std::string markdown = comparison_markdown(comparison);
  std::printf("A = %s\nB = %s\n\n%s", flags.a.c_str(), flags.b.c_str(), markdown.c_str());
  if (!flags.out_dir.empty()) {
    const OutputLock lock = lock_output_dir(flags.out_dir, "rpr pairs compare");
    ensure_directory(flags.out_dir);
    write_text_atomic(join_path(flags.out_dir, "comparison.md"), markdown);
    write_text_atomic(join_path(flags.out_dir, "comparison.json"), comparison_json(comparison));
    if (flags.csv) {
      write_comparison_csv(join_path(flags.out_dir, "comparison.csv"), comparison, a.info);
    }
    std::printf("\ncomparison written to %s (comparison.{md,json%s})\n", flags.out_dir.c_str(),
                flags.csv ? ",csv" : "");
    if (!flags.no_plot) {
      std::printf("scatter plot: %s\n", plot_score_scatter(comparison, flags.out_dir).c_str());
    }
  }
  return kExitOk;
}

struct FilterFlags {
  std::string in;
  std::string out;
  double min_score = 0.0;
  double max_score = 1.0;
};

int run_filter(const FilterFlags& flags) {
  if (flags.in == flags.out) throw ConfigError("--out must differ from the input pair file");
  const PairSet filtered = filter_pairs(read_pair_set(flags.in), flags.min_score, flags.max_score);
  write_pair_set(flags.out, filtered);
  std::printf("%zu pairs with score in [%g, %g] written to %s\n", filtered.pairs.size(),
              flags.min_score, flags.max_score, flags.out.c_str());
  return kExitOk;
}

struct CsvFlags {
  std::string in;
  std::string out;
  uint64_t max_rows = 1000000;
};

int run_csv(const CsvFlags& flags) {
  const PairSet set = read_pair_set(flags.in);
  if (set.pairs.size() > flags.max_rows) {
    throw InputError(str_cat(flags.in, ": ", set.pairs.size(), " pairs exceed --max-rows ",
                             flags.max_rows,
                             "; filter first (rpr pairs filter) or raise --max-rows"));
  }
  write_pairs_csv(flags.out, set);
  std::printf("%zu pairs written to %s\n", set.pairs.size(), flags.out.c_str());
  return kExitOk;
}

struct CalibrateFlags {
  CommonFlags common;
  std::string target;
  std::vector<std::string> searches;
  std::string out_dir = "runs/calibrate";
  bool no_plot = false;
};

// One --search argument: "[dataset:]key=v1,v2,..." (key with or without "overlap.").
struct Search {
  std::string dataset;  // empty: every dataset of the table
  std::string key;      // "overlap.far"
  std::vector<std::string> values;
};

// The keys a search may vary: the frustum scorer's overlap keys.
std::vector<std::string> searchable_keys() {
  std::vector<std::string> keys;
  for (const ConfigKey& key : config_keys()) {
    const std::string name(key.key);
    if (name.rfind("overlap.", 0) != 0 || name == "overlap.method" ||
        name.rfind("overlap.depth.", 0) == 0) {
      continue;
    }
    keys.push_back(name);
  }
  return keys;
}

Search parse_search(const std::string& text) {
  const std::string where = "--search '" + text + "'";
  Search search;
  std::string rest = text;
  const size_t colon = rest.find(':');
  if (colon != std::string::npos && colon < rest.find('=')) {
    search.dataset = rest.substr(0, colon);
    rest = rest.substr(colon + 1);
    if (search.dataset != "7scenes" && search.dataset != "cambridge") {
      throw ConfigError(
          str_cat(where, ": dataset prefix '", search.dataset, "' is not 7scenes or cambridge"));
    }
  }
  const size_t equals = rest.find('=');
  if (equals == std::string::npos) {
    throw ConfigError(str_cat(where, ": expected [dataset:]key=v1,v2,..."));
  }
  search.key = rest.substr(0, equals);
  if (search.key.rfind("overlap.", 0) != 0) search.key = "overlap." + search.key;
  const std::vector<std::string> keys = searchable_keys();
  if (std::find(keys.begin(), keys.end(), search.key) == keys.end()) {
    std::string list;
    for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
    throw ConfigError(str_cat(where, ": '", rest.substr(0, equals),
                              "' is not an overlap key of the frustum scorer; searchable: ", list));
  }
  std::string value;
  std::istringstream values(rest.substr(equals + 1));
  while (std::getline(values, value, ',')) {
    value = std::string(trim(value));
    if (value.empty()) throw ConfigError(str_cat(where, ": an empty value in the list"));
    search.values.push_back(value);
  }
  if (search.values.empty()) throw ConfigError(str_cat(where, ": no values to search"));
  return search;
}

// The searches that apply to `dataset`: every general one, a dataset's own replacing a general
// one of the same key. Two searches of one key for one dataset are an error.
std::vector<Search> dataset_searches(const std::vector<Search>& searches,
                                     const std::string& dataset) {
  std::vector<Search> chosen;
  for (const bool own : {false, true}) {
    for (const Search& search : searches) {
      if (own ? search.dataset != dataset : !search.dataset.empty()) continue;
      auto same = std::find_if(chosen.begin(), chosen.end(),
                               [&](const Search& s) { return s.key == search.key; });
      if (same != chosen.end() && same->dataset == search.dataset) {
        throw ConfigError(str_cat("--search: ", search.key, " is searched twice",
                                  own ? " for " + dataset : std::string()));
      }
      if (same != chosen.end()) {
        *same = search;
      } else {
        chosen.push_back(search);
      }
    }
  }
  return chosen;
}

// The cartesian product of the searches (the first varies slowest), each setting resolved by
// the overlap reader over the base config and the dataset's defaults.
std::vector<CalibrationSetting> search_settings(const CalibrateFlags& flags,
                                                const std::vector<Search>& searches,
                                                const std::string& dataset) {
  size_t count = 1;
  for (const Search& search : searches) count *= search.values.size();
  std::vector<CalibrationSetting> settings;
  for (size_t index = 0; index < count; ++index) {
    CalibrationSetting setting;
    std::vector<std::string> overrides = flags.common.overrides;
    size_t rest = index;
    for (size_t k = searches.size(); k-- > 0;) {
      const Search& search = searches[k];
      const std::string& value = search.values[rest % search.values.size()];
      rest /= search.values.size();
      setting.values.insert(setting.values.begin(), {search.key, value});
    }
    for (const auto& [key, value] : setting.values) overrides.push_back(key + "=" + value);
    Config config = Config::load(flags.common.config_path, overrides);
    try {
      setting.overlap = read_overlap_options(config, calibration_format(dataset));
    } catch (const ConfigError& e) {
      std::string values;
      for (const std::string& o : overrides) values += " " + o;
      throw ConfigError(str_cat(e.what(), " (searched setting for ", dataset, ":", values, ")"));
    }
    settings.push_back(std::move(setting));
  }
  return settings;
}

int run_calibrate(const CalibrateFlags& flags) {
  setup_logging(flags.common);
  if (flags.searches.empty()) {
    throw ConfigError(
        "rpr pairs calibrate: give at least one --search key=v1,v2,... (for example "
        "--search far=3,4,5)");
  }
  std::vector<Search> searches;
  for (const std::string& text : flags.searches) searches.push_back(parse_search(text));
  Config config = Config::load(flags.common.config_path, flags.common.overrides);
  CalibrationRun run;
  run.options = read_calibration_options(config);
  read_overlap_options(config, DatasetFormat::kPoseList);  // the base overlap keys, checked
  config.check_keys();
  run.config_path = flags.common.config_path;
  run.searches = flags.searches;
  run.table = read_diameter_table(flags.target);
  const std::vector<std::string> datasets = run.table.datasets();
  for (const Search& search : searches) {
    if (!search.dataset.empty() &&
        std::find(datasets.begin(), datasets.end(), search.dataset) == datasets.end()) {
      throw ConfigError(str_cat("--search '", search.dataset, ":", search.key, "=...': the table ",
                                flags.target, " has no ", search.dataset, " scene"));
    }
  }
  std::vector<std::pair<std::string, std::vector<CalibrationSetting>>> settings;
  for (const std::string& dataset : datasets) {
    const std::vector<Search> chosen = dataset_searches(searches, dataset);
    if (chosen.empty()) {
      throw ConfigError(str_cat("--search: nothing to search for the ", dataset,
                                " scenes of the table (every --search names another dataset)"));
    }
    settings.emplace_back(dataset, search_settings(flags, chosen, dataset));
  }
  const OutputLock lock = lock_output_dir(flags.out_dir, "rpr pairs calibrate");
  run.scenes = load_calibration_scenes(run.table, run.options);
  size_t runs = 0;
  for (const auto& [dataset, list] : settings) {
    size_t scenes = 0;
    for (const CalibrationScene& scene : run.scenes) scenes += scene.dataset == dataset;
    spdlog::info("{}: {} settings x {} scenes", dataset, list.size(), scenes);
    runs += list.size() * scenes;
  }
  for (const CalibrationScene& scene : run.scenes) {
    if (scene.stride > 1) {
      spdlog::info(
          "{}: {} of {} train frames as anchors (every {}th, pairs.calibrate.max_frames {}), "
          "each paired with every frame",
          scene.scene, scene.anchors(), scene.frames.size(), scene.stride, run.options.max_frames);
    }
  }
  const auto start = std::chrono::steady_clock::now();
  Progress progress("mining settings x scenes", runs, !flags.common.quiet);
  run.families = calibrate(run.table, run.scenes, settings, run.options,
                           [&](size_t, size_t) { progress.add(1); });
  progress.finish();
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const ReportFiles files = write_calibration_report(flags.out_dir, run, !flags.no_plot);
  write_text_atomic(join_path(flags.out_dir, "config.yaml"), config.resolved_yaml());
  for (const FamilyCalibration& family : run.families) {
    std::printf("%s\n", best_ratio_markdown(run, family).c_str());
    const SettingResult& best = family.results.front();
    std::printf("%s: best of %zu settings: worst factor %.3f (at %s), mean |log r| %.3f -> %s\n",
                family.dataset.c_str(), family.settings.size(), best.worst_factor,
                best.worst_cell.c_str(), best.mean_abs_log,
                join_path(flags.out_dir, "best_" + family.dataset + ".yaml").c_str());
    if (!family.best_on_all_frames.empty()) {
      std::printf(
          "%s: anchors subsampled (pairs.calibrate.max_frames %d); with every frame as an "
          "anchor the best setting's diameters differ by at most %.2f%%\n",
          family.dataset.c_str(), run.options.max_frames, 100.0 * family.subsample_max_change);
    }
  }
  for (const std::string& warning : files.warnings) spdlog::warn("{}", warning);
  std::printf(
      "calibration written to %s (calibration.csv, ranking.csv, report.md, report.html) "
      "in %.1f s\n",
      flags.out_dir.c_str(), run.seconds);
  return kExitOk;
}

}  // namespace

int pairs_main(int argc, char** argv) {
  CLI::App app(
      "Mine image pairs by frustum overlap (poses) or depth reprojection, and inspect "
      "pair files. Without a subcommand: mine.",
      "rpr pairs");
  MineFlags mine;
  add_common_flags(app, &mine.common);
  app.footer(config_help_footer("pairs"));
  app.add_option("-o,--out", mine.out_dir, "Output directory")->capture_default_str();
  app.add_option("--anchor-split", mine.anchor_split, "train or test (config pairs.anchor_split)");
  app.add_option("--query-split", mine.query_split, "train or test (config pairs.query_split)");
  app.add_option("-j,--threads", mine.threads, "Threads (0 = all cores; config threads)");
  app.add_flag("--csv", mine.csv, "Also write the pairs as CSV");

  StatsFlags stats;
  CLI::App* stats_cmd = app.add_subcommand("stats",
                                           "Pair counts per overlap bin and subspace "
                                           "diameter per threshold, one row per file");
  stats_cmd->add_option("files", stats.files, "Pair files (.npy)")
      ->required()
      ->check(CLI::ExistingFile);
  stats_cmd->add_option("-o,--out", stats.out_dir, "Write CSV and Markdown tables here");
  stats_cmd->add_option("--thresholds", stats.thresholds, "Overlap thresholds")->delimiter(',');
  stats_cmd->add_flag("--plot", stats.plot, "Also draw overlap_histogram.png into --out (gnuplot)");
  stats_cmd
      ->add_option("--target", stats.target,
                   "A diameter table (dataset,scene,tau_<t>,...): also print rpr / target per "
                   "scene at its thresholds (written as target_ratio.{csv,md} with --out)")
      ->check(CLI::ExistingFile);

  CompareFlags compare;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare",
      "Relate the scores of two pair files of the same frames (e.g. frustum vs depth "
      "overlap): correlations, mean score per bin, scatter plot");
  compare_cmd->add_option("a", compare.a, "Pair file A (.npy)")
      ->required()
      ->check(CLI::ExistingFile);
  compare_cmd->add_option("b", compare.b, "Pair file B (.npy)")
      ->required()
      ->check(CLI::ExistingFile);
  compare_cmd->add_option("-o,--out", compare.out_dir,
                          "Write comparison.{md,json} and score_scatter.png here");
  compare_cmd->add_flag("--csv", compare.csv, "Also write the joined scores as comparison.csv");
  compare_cmd->add_flag("--no-plot", compare.no_plot, "Skip the scatter plot");

  FilterFlags filter;
  CLI::App* filter_cmd = app.add_subcommand("filter", "Keep the pairs with score in [min, max]");
  filter_cmd->add_option("input", filter.in, "Pair file (.npy)")->required();
  filter_cmd->add_option("-o,--out", filter.out, "Output pair file (.npy)")->required();
  filter_cmd->add_option("--min", filter.min_score, "Lowest score kept")->capture_default_str();
  filter_cmd->add_option("--max", filter.max_score, "Highest score kept")->capture_default_str();

  CsvFlags csv;
  CLI::App* csv_cmd = app.add_subcommand("csv", "Export a (small) pair file as CSV");
  csv_cmd->add_option("input", csv.in, "Pair file (.npy)")->required();
  csv_cmd->add_option("-o,--out", csv.out, "Output CSV")->required();
  csv_cmd->add_option("--max-rows", csv.max_rows, "Refuse larger files")->capture_default_str();

  CalibrateFlags calibrate;
  CLI::App* calibrate_cmd = app.add_subcommand(
      "calibrate",
      "Search overlap settings for the subspace diameters of a published table (dataset,scene,"
      "tau_<t>,... in metres): mines every table scene's train poses (pairs.calibrate.root) for "
      "each setting, ranks settings per dataset by the worst factor max(r, 1/r) of r = rpr / "
      "target, writes calibration.csv, ranking.csv, a report and best_<dataset>.yaml");
  add_common_flags(*calibrate_cmd, &calibrate.common);
  calibrate_cmd->add_option("--target", calibrate.target, "Target diameter table (CSV)")
      ->required()
      ->check(CLI::ExistingFile);
  calibrate_cmd->add_option("--search", calibrate.searches,
                            "[7scenes:|cambridge:]key=v1,v2,... an overlap key and its values "
                            "(repeatable; the settings are their product)");
  calibrate_cmd->add_option("-o,--out", calibrate.out_dir, "Output directory")
      ->capture_default_str();
  calibrate_cmd->add_flag("--no-plot", calibrate.no_plot, "Skip the diameter figures");

  app.require_subcommand(0, 1);
  return parse_and_run(app, argc, argv, [&] {
    if (stats_cmd->parsed()) return run_stats(stats);
    if (compare_cmd->parsed()) return run_compare(compare);
    if (filter_cmd->parsed()) return run_filter(filter);
    if (csv_cmd->parsed()) return run_csv(csv);
    if (calibrate_cmd->parsed()) return run_calibrate(calibrate);
    return run_mine(mine);
  });
}

}  // namespace rpr
