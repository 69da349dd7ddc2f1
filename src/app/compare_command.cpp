// rpr compare: the protocol card (SPEC section 6), several evaluated runs (rpr eval, rpr score)
// side by side per overlap threshold, with ranks, ranking flips and AUCs.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "app/cli.h"
#include "app/commands.h"
#include "protocol/compare.h"

namespace rpr {

namespace {

struct CompareFlags {
  CommonFlags common;
  std::vector<std::string> dirs;
  std::string out_dir;
  std::string names;
  CompareOptions options;
  bool no_plots = false;
};

int run_compare(CompareFlags flags) {
  setup_logging(flags.common);
  if (!flags.common.config_path.empty() || !flags.common.overrides.empty()) {
    spdlog::warn("rpr compare reads no config: --config and --set are ignored");
  }
  if (!flags.names.empty()) flags.options.names = {flags.names};
  flags.options.plots = !flags.no_plots;
  const Comparison comparison = load_comparison(flags.dirs, flags.options);
  for (const ProtocolDifference& d : comparison.differences) {
    spdlog::warn("--force: protocol field {} is {} in {} but {} in {}", d.field, d.reference_value,
                 d.reference_run, d.value, d.run);
  }
  const OutputLock lock = lock_output_dir(flags.out_dir, "rpr compare");
  const ReportFiles files = write_compare_report(flags.out_dir, comparison, flags.options.plots);
  for (const std::string& warning : files.warnings) spdlog::warn("{}", warning);
  size_t flips = 0;
  for (const RankFlip& f : comparison.flips) flips += f.metric == "mase_t";
  std::printf("%zu entries over %zu thresholds; the MASE t ranking flips %zu times\n",
              comparison.entries.size(), comparison.thresholds.size(), flips);
  std::printf("protocol card written to %s\n  card: %s\n", flags.out_dir.c_str(),
              files.markdown.c_str());
  return kExitOk;
}

}  // namespace

int compare_main(int argc, char** argv) {
  CLI::App app(
      "Compare evaluated runs (rpr eval / rpr score output directories) side by side per overlap "
      "threshold: median errors, MASE, ranks, the thresholds where the ranking flips, and AUCs "
      "(the protocol card). Runs whose protocols differ are refused unless --force.",
      "rpr compare");
  CompareFlags flags;
  add_common_flags(app, &flags.common);
  app.add_option("dirs", flags.dirs, "Run directories, each with a metrics.json (2 or more)")
      ->required();
  app.add_option("-o,--out", flags.out_dir, "Output directory of the card")->required();
  app.add_option("--names", flags.names,
                 "Entry names, comma-separated, one per run (default: each directory's name)");
  app.add_flag("--force", flags.options.force,
               "Compare runs whose protocols differ (the card lists the differences)");
  app.add_flag("--with-baselines", flags.options.with_baselines,
               "Add the first run's naive model (and closest map frame) as entries");
  app.add_option("--rank-by", flags.options.rank_metric,
                 "One more metric to show and rank by, any per-entry key of the runs' "
                 "metrics.json (e.g. precision_25cm_5deg, auc_vcre_90px, pose_auc_10deg)");
  app.add_flag("--no-plots", flags.no_plots, "Skip the figures");
  return parse_and_run(app, argc, argv, [&] { return run_compare(flags); });
}

}  // namespace rpr
