// rpr eval: relative-pose evaluation of a checkpoint on the ground-truth test x train pairs,
// across a sweep of overlap thresholds, against the naive model (SPEC section 6), with the
// per-pair predictions and a report.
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
#include "data/pair_loader.h"
#include "data/pair_mining.h"
#include "eval/eval_report.h"
#include "eval/predictions.h"
#include "eval/sweep_report.h"
#include "inference/evaluate.h"
#include "util/error.h"
#include "util/files.h"
#include "util/progress.h"

namespace rpr {

namespace {

struct EvalFlags {
  CommonFlags common;
  std::string checkpoint;
  std::string naive;
  std::string pairs;
  std::string out_dir = "runs/eval";
  bool no_plots = false;
};

int run_eval(const EvalFlags& flags) {
  setup_logging(flags.common);
  Config config = Config::load(flags.common.config_path, flags.common.overrides);
  const bool config_has_model = config.has("model");
  const TrainConfig setup = read_train_config(config, true);
  EvalRunOptions options = read_eval_run_options(config);
  if (!flags.pairs.empty()) options.pairs = flags.pairs;
  if (!flags.naive.empty()) options.naive = flags.naive;
  if (flags.no_plots) options.plots = false;
  config.check_keys();
  const bool progress = !flags.common.quiet;

  Model model = load_checked_model(flags.checkpoint, config_has_model, setup.model);
  const SplitFrames train = read_split(setup.dataset, "train");
  log_split_warnings(train);
  const SplitFrames test = read_split(setup.dataset, "test");
  log_split_warnings(test);
  const OutputLock lock = lock_output_dir(flags.out_dir, "rpr eval");
  ensure_directory(flags.out_dir);
  write_text_atomic(join_path(flags.out_dir, "config.yaml"), config.resolved_yaml());

  std::string pairs_source;
  const PairSet pairs =
      evaluation_pairs(setup, options, train, test, progress, flags.out_dir, &pairs_source);
  std::string naive_source;
  Model naive =
      resolve_naive(options.naive, flags.checkpoint, setup, train, progress, &naive_source);
  spdlog::info("evaluating {} ({} model) on {} pairs of '{}' at {}x{}", flags.checkpoint,
               to_string(model.options.type), pairs.pairs.size(), setup.dataset.scene_name(),
               setup.validation_images.width, setup.validation_images.height);

  const RelativeEvaluation result =
      evaluate_relative(model, naive, pairs, train.frames, test.frames, setup.validation_images,
                        options.eval, progress_callbacks(progress));
  if (!result.missing_images.empty()) {
    spdlog::warn("{} frames without an image; {} of {} pairs skipped (listed in {})",
                 result.missing_images.size(), result.skipped_pairs, pairs.pairs.size(),
                 join_path(flags.out_dir, "missing_images.txt"));
  }
  spdlog::info("{} images through the backbone in {:.2f} s; decoder on {} pairs in {:.2f} s",
               result.images, result.descriptor_seconds, result.predictions.size(),
               result.decode_seconds);

  write_predictions_npy(join_path(flags.out_dir, "predictions.npy"), result.predictions);
  if (result.predictions.size() <= options.csv_max_pairs) {
    write_predictions_csv(join_path(flags.out_dir, "predictions.csv"), result.predictions,
                          pairs.info.anchor_names, pairs.info.query_names);
  } else {
    spdlog::warn(
        "{} pairs exceed eval.csv_max_pairs = {}: predictions.csv not written (the .npy "
        "has every pair)",
        result.predictions.size(), options.csv_max_pairs);
  }
  EvalReportInfo info = eval_report_info(result, model, flags.checkpoint, pairs.pairs.size());
  info.scene = setup.dataset.scene_name();
  info.config = flags.common.config_path;
  info.naive_source = naive_source;
  info.pairs_source = pairs_source;
  info.plots = options.plots;
  info.protocol = protocol_json("relative", setup, train, test, options.eval.sweep);
  const ReportFiles files = write_eval_report(flags.out_dir, result.sweep, options.eval.sweep,
                                              result.predictions, result.naive, info);
  log_report_warnings(files.warnings);

  std::printf("%s\nAUC over the thresholds\n\n%s\n", sweep_overview_markdown(result.sweep).c_str(),
              auc_markdown(result.sweep, options.eval.sweep).c_str());
  std::printf("evaluation written to %s\n  report:      %s\n  predictions: %s\n",
              flags.out_dir.c_str(), files.markdown.c_str(),
              join_path(flags.out_dir, "predictions.npy").c_str());
  return kExitOk;
}

}  // namespace

int eval_main(int argc, char** argv) {
  CLI::App app(
      "Evaluate a checkpoint on the ground-truth test x train pairs across overlap "
      "thresholds (eval.thresholds), against the naive model: a table per threshold, "
      "the AUC of every metric, per-pair predictions and a report.",
      "rpr eval");
  EvalFlags flags;
  add_common_flags(app, &flags.common);
  app.footer(config_help_footer("eval"));
  app.add_option("--checkpoint", flags.checkpoint,
                 "Model checkpoint (e.g. RUN/checkpoints/best.pt)")
      ->required()
      ->transform(shipped_path_transform());
  app.add_option("--naive", flags.naive,
                 "Naive-model checkpoint (config eval.naive; default: naive.pt of the checkpoint's "
                 "run, else fit on the training pairs)");
  app.add_option("--pairs", flags.pairs,
                 "Test x train pair file (config eval.pairs; default: mine)");
  app.add_option("-o,--out", flags.out_dir, "Output directory")->capture_default_str();
  app.add_flag("--no-plots", flags.no_plots, "Skip the figures (config report.plots)");
  return parse_and_run(app, argc, argv, [&] { return run_eval(flags); });
}

}  // namespace rpr
