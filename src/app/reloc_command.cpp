// rpr reloc: full relocalization of the test split against a descriptor database of the train
// split: retrieval, relative pose regression, composition world_from_query = world_from_anchor *
// anchor_from_query, optional top-k fusion, absolute errors and the true overlap of the
// retrieved anchors (SPEC sections 2 and 6).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "app/cli.h"
#include "app/command_keys.h"
#include "app/commands.h"
#include "app/eval_common.h"
#include "config/config.h"
#include "config/options_io.h"
#include "config/train_options_io.h"
#include "eval/reloc_report.h"
#include "inference/evaluate.h"
#include "util/error.h"
#include "util/files.h"

namespace rpr {

namespace {

struct RelocFlags {
  CommonFlags common;
  std::string checkpoint;
  std::string naive;
  std::string out_dir = "runs/reloc";
  int k = 0;
  std::string fusion;
  bool no_plots = false;
};

int run_reloc(const RelocFlags& flags) {
  setup_logging(flags.common);
  Config config = Config::load(flags.common.config_path, flags.common.overrides);
  const bool config_has_model = config.has("model");
  const TrainConfig setup = read_train_config(config, true);
  RelocRunOptions options = read_reloc_run_options(config, setup.dataset.format);
  if (flags.k > 0) options.reloc.retrieval.k = flags.k;
  if (!flags.fusion.empty()) options.reloc.fusion.method = parse_fusion_method(flags.fusion);
  if (!flags.naive.empty()) options.naive = flags.naive;
  if (flags.no_plots) options.plots = false;
  options.check();
  config.check_keys();
  const bool progress = !flags.common.quiet;

  Model model = load_checked_model(flags.checkpoint, config_has_model, setup.model);
  if (!model.siamese) {
    throw InputError(str_cat(flags.checkpoint,
                             ": a naive model has no image descriptors, so it "
                             "cannot retrieve anchors; give a Siamese checkpoint"));
  }
  const SplitFrames train = read_split(setup.dataset, "train");
  log_split_warnings(train);
  const SplitFrames test = read_split(setup.dataset, "test");
  log_split_warnings(test);
  std::vector<std::string> missing;
  const std::vector<Frame> map = frames_with_images(train, options.skip_missing_images, &missing);
  const std::vector<Frame> queries =
      frames_with_images(test, options.skip_missing_images, &missing);
  const OutputLock lock = lock_output_dir(flags.out_dir, "rpr reloc");
  ensure_directory(flags.out_dir);
  write_text_atomic(join_path(flags.out_dir, "config.yaml"), config.resolved_yaml());

  Model naive;
  Model* naive_model = nullptr;
  std::string naive_source;
  if (options.naive != "none") {
    naive = resolve_naive(options.naive, flags.checkpoint, setup, train, progress, &naive_source);
    naive_model = &naive;
  }
  spdlog::info("relocalizing {} test images of '{}' against {} train images (k = {}, {}{})",
               queries.size(), setup.dataset.scene_name(), map.size(), options.reloc.retrieval.k,
               options.reloc.retrieval.method,
               options.reloc.retrieval.k > 1 ? ", fusion " + to_string(options.reloc.fusion.method)
                                             : std::string());
  const RelocResult result =
      relocalize(model, naive_model, map, queries, setup.validation_images, options.reloc,
                 options.inference, progress_callbacks(progress));

  std::vector<std::string> map_names, query_names;
  for (const Frame& f : map) map_names.push_back(f.name);
  for (const Frame& f : queries) query_names.push_back(f.name);
  RelocReportInfo info;
  info.scene = setup.dataset.scene_name();
  info.config = flags.common.config_path;
  info.checkpoint = flags.checkpoint;
  info.naive_source = naive_source;
  info.fusion = to_string(options.reloc.fusion.method);
  info.retrieval_method = options.reloc.retrieval.method;
  info.missing_images = missing;
  info.plots = options.plots;
  const ReportFiles files =
      write_reloc_report(flags.out_dir, result, options.reloc, map_names, query_names, info);
  log_report_warnings(files.warnings);
  std::printf(
      "%s\nretrieved anchors: median true overlap %s, %.1f%% of the queries overlap their "
      "anchor\n",
      reloc_summary_markdown(result, options.reloc.thresholds).c_str(),
      format_metric(result.median_anchor_overlap).c_str(), 100.0 * result.overlapping_fraction);
  std::printf("relocalization written to %s\n  report:  %s\n  queries: %s\n", flags.out_dir.c_str(),
              files.markdown.c_str(), join_path(flags.out_dir, "queries.csv").c_str());
  return kExitOk;
}

}  // namespace

int reloc_main(int argc, char** argv) {
  CLI::App app(
      "Relocalize every test image: retrieve the most similar train images (descriptor "
      "database, cosine similarity), regress the relative pose, compose it with the "
      "anchor's pose (optionally fusing the top-k), and report absolute errors.",
      "rpr reloc");
  RelocFlags flags;
  add_common_flags(app, &flags.common);
  app.footer(config_help_footer("reloc"));
  app.add_option("--checkpoint", flags.checkpoint, "Model checkpoint")
      ->required()
      ->transform(shipped_path_transform());
  app.add_option("--naive", flags.naive,
                 "Naive-model checkpoint for the baseline row, or 'none' (config eval.naive)");
  app.add_option("-k,--k", flags.k, "Anchors retrieved per query (config reloc.k)");
  app.add_option("--fusion", flags.fusion, "top1 | median | trimmed_mean (config reloc.fusion)");
  app.add_option("-o,--out", flags.out_dir, "Output directory")->capture_default_str();
  app.add_flag("--no-plots", flags.no_plots, "Skip the figures (config report.plots)");
  return parse_and_run(app, argc, argv, [&] { return run_reloc(flags); });
}

}  // namespace rpr
