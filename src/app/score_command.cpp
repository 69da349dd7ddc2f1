// rpr score: the overlap-aware protocol (SPEC section 6) for any method's predictions, relative
// pose pairs or absolute query poses (data/pose_file.h, protocol/score.h), against the config's
// dataset: the sweep of rpr eval for relative pairs, the absolute sweep over each query's
// overlap with the map for absolute poses, with the naive model and (absolute) the closest map
// frame as baselines.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>

#include "app/cli.h"
#include "app/command_keys.h"
#include "app/commands.h"
#include "app/eval_common.h"
#include "config/config.h"
#include "config/options_io.h"
#include "config/train_options_io.h"
#include "data/pair_loader.h"
#include "eval/predictions.h"
#include "inference/evaluate.h"
#include "protocol/score.h"
#include "protocol/score_report.h"
#include "util/error.h"
#include "util/files.h"
#include "util/progress.h"

namespace rpr {

namespace {

struct ScoreFlags {
  CommonFlags common;
  std::string predictions;
  std::string out_dir = "runs/score";
  std::string format;  // "" = detect
  std::string convention = "anchor_from_query";
  std::string naive;
  std::string translation = "metric";
  bool skip_invalid = false;
  bool no_plots = false;
};

std::string lines_text(const std::vector<std::string>& lines, size_t shown) {
  std::string out;
  for (size_t i = 0; i < lines.size() && i < shown; ++i) out += "\n  " + lines[i];
  if (lines.size() > shown) out += str_cat("\n  ... and ", lines.size() - shown, " more");
  return out;
}

std::string convention_warning(const std::string& what, double t, double r, double inv_t,
                               double inv_r, const std::string& other) {
  return str_cat("the predictions fit the other convention far better: median errors ",
                 format_metric(t), " m / ", format_metric(r), " deg as given (", what, ") but ",
                 format_metric(inv_t), " m / ", format_metric(inv_r), " deg inverted (", other,
                 "); check the convention");
}

// The naive model of a relative score: the given checkpoint, else a fit on the training pairs.
NaivePrediction relative_naive(const ScoreFlags& flags, const TrainConfig& setup,
                               const EvalRunOptions& options, const SplitFrames& train,
                               std::string* source) {
  const bool progress = !flags.common.quiet;
  if (!options.naive.empty()) {
    return naive_prediction(resolve_naive(options.naive, "", setup, train, progress, source));
  }
  const PairSet training = training_pairs(setup, train, progress);
  *source = str_cat("fit on ", training.pairs.size(), " training pairs (overlap in [",
                    setup.selection.min_overlap, ", ", setup.selection.max_overlap, "])");
  return naive_prediction(fit_naive_model(training));
}

// The convention check of a relative score.
std::vector<std::string> relative_warnings(const RelativeJoin& join,
                                           RelativeConvention convention) {
  std::vector<std::string> warnings;
  if (other_convention_fits_better(join.median_t, join.median_r, join.inverted_median_t,
                                   join.inverted_median_r)) {
    const std::string other = convention == RelativeConvention::kAnchorFromQuery
                                  ? "query_from_anchor"
                                  : "anchor_from_query";
    warnings.push_back(convention_warning(to_string(convention), join.median_t, join.median_r,
                                          join.inverted_median_t, join.inverted_median_r,
                                          "--convention " + other));
  }
  return warnings;
}

std::string missing_pairs_warning(size_t missing, size_t truth_pairs) {
  return str_cat(missing, " of the ", truth_pairs,
                 " ground-truth pairs have no prediction: they count as failures in the rows "
                 "'model' and are left out of 'model_predicted' (to score a chosen subset of "
                 "pairs, give eval.pairs that pair file)");
}

int run_relative_score(const ScoreFlags& flags, const TrainConfig& setup,
                       const EvalRunOptions& options, const SplitFrames& train,
                       const SplitFrames& test, const ResolvedPredictions& resolved,
                       RelativeConvention convention, TranslationMode translation,
                       PhaseTimer* timer) {
  std::string pairs_source, naive_source;
  size_t truth_pairs = 0;
  RelativeJoin join;
  const NaivePrediction naive = relative_naive(flags, setup, options, train, &naive_source);
  timer->mark("naive");
  {
    const PairSet pairs = evaluation_pairs(setup, options, train, test, !flags.common.quiet,
                                           flags.out_dir, &pairs_source);
    timer->mark("pairs");
    truth_pairs = pairs.pairs.size();
    join = join_relative(pairs, resolved.relative, naive);
  }  // the pair set is written and joined: its memory goes before scoring
  for (const Frame& f : test.frames) join.query_cameras.push_back(f.camera);
  if (join.predictions.empty()) {
    throw InputError(str_cat(flags.predictions, ": none of the ", resolved.relative.size(),
                             " predicted pairs is a test x train pair with overlap >= ",
                             options.eval.sweep.thresholds.front(), " (", truth_pairs,
                             " such pairs exist): nothing to score"));
  }
  timer->mark("join");
  const std::vector<std::string> warnings = relative_warnings(join, convention);
  RelativeScoreOptions score_options;
  score_options.sweep = options.eval.sweep;
  score_options.translation = translation;
  score_options.threads = setup.mining.threads;
  const RelativeScore scored = score_relative(join, naive, score_options);
  timer->mark("score");
  write_predictions_npy(join_path(flags.out_dir, "predictions.npy"), join.predictions);
  write_score_summary(flags.out_dir,
                      relative_score_summary_json(flags.predictions, convention, translation,
                                                  resolved, join, truth_pairs, scored, warnings));

  ScoreReportInfo info;
  info.scene = setup.dataset.scene_name();
  info.config = flags.common.config_path;
  info.predictions = flags.predictions;
  info.convention = to_string(convention);
  info.naive_source = naive_source;
  info.pairs_source = str_cat(join.predictions.size(), " of the ", truth_pairs,
                              " ground-truth pairs (", pairs_source, ") predicted; ",
                              join.missing.size(), " missing (failures in the rows 'model'), ",
                              join.outside, " predicted pairs outside the protocol's pairs");
  info.plots = options.plots;
  info.protocol = protocol_json("relative", setup, train, test, options.eval.sweep);
  // Scores of the two modes are not comparable: rpr compare sees a protocol difference.
  if (translation == TranslationMode::kDirection) info.protocol["translation"] = "direction";
  info.warnings = warnings;
  if (!join.missing.empty()) {
    info.warnings.push_back(missing_pairs_warning(join.missing.size(), truth_pairs));
  }
  const ReportFiles files = write_relative_score_report(flags.out_dir, scored, score_options,
                                                        join.predictions, naive, info);
  timer->mark("write");
  log_report_warnings(files.warnings);
  for (const std::string& w : info.warnings) spdlog::warn("{}", w);
  std::printf("%s\n", relative_overview_markdown(scored).c_str());
  std::printf(
      "scored %zu predicted pairs (%zu ground-truth pairs missing, %zu invalid lines)\n"
      "  report: %s\n",
      join.predictions.size(), join.missing.size(), resolved.invalid.size(),
      files.markdown.c_str());
  return kExitOk;
}

int run_absolute_score(const ScoreFlags& flags, const TrainConfig& setup,
                       const EvalRunOptions& options, const SplitFrames& train,
                       const SplitFrames& test, const ResolvedPredictions& resolved,
                       PhaseTimer* timer) {
  AbsoluteScoreOptions score_options;
  score_options.thresholds = options.eval.sweep.thresholds;
  score_options.threads = setup.mining.threads;
  const std::vector<std::pair<double, size_t>> best =
      best_map_overlap(train.frames, test.frames, setup.mining.overlap, score_options.threads);
  timer->mark("overlap");
  const AbsoluteScore score =
      score_absolute(resolved.absolute, train.frames, test.frames, best, score_options);
  timer->mark("score");
  std::vector<std::string> warnings;
  if (other_convention_fits_better(score.median_t, score.median_r, score.inverted_median_t,
                                   score.inverted_median_r)) {
    warnings.push_back(convention_warning("world-to-camera", score.median_t, score.median_r,
                                          score.inverted_median_t, score.inverted_median_r,
                                          "read as camera-to-world"));
  }
  const size_t missing = test.frames.size() - resolved.absolute.size();
  write_absolute_predictions_npy(join_path(flags.out_dir, "predictions.npy"), score);
  write_score_summary(
      flags.out_dir,
      absolute_score_summary_json(flags.predictions, test.frames.size(), resolved, warnings));

  ScoreReportInfo info;
  info.scene = setup.dataset.scene_name();
  info.config = flags.common.config_path;
  info.predictions = flags.predictions;
  info.protocol = protocol_json("absolute", setup, train, test, options.eval.sweep);
  info.warnings = warnings;
  if (missing > 0) {
    info.warnings.push_back(str_cat(missing, " of the ", test.frames.size(),
                                    " test queries have no prediction: they count as failures "
                                    "in the rows 'model' and are left out of 'model_predicted'"));
  }
  info.plots = options.plots;
  const ReportFiles files = write_absolute_score_report(flags.out_dir, score, score_options, info);
  timer->mark("write");
  log_report_warnings(files.warnings);
  for (const std::string& w : info.warnings) spdlog::warn("{}", w);
  const AbsoluteRow& all = score.rows.front();
  std::printf(
      "all %zu queries (%zu predicted): median %s m / %s deg; naive %s m / %s deg; closest map "
      "frame %s m / %s deg; MASE t %s, MASE R %s\n  report: %s\n",
      all.queries, all.predicted, format_metric(all.model.median_t).c_str(),
      format_metric(all.model.median_r).c_str(), format_metric(all.naive.median_t).c_str(),
      format_metric(all.naive.median_r).c_str(),
      format_metric(all.closest_map_frame.median_t).c_str(),
      format_metric(all.closest_map_frame.median_r).c_str(),
      format_metric(all.model.mase_t).c_str(), format_metric(all.model.mase_r).c_str(),
      files.markdown.c_str());
  return kExitOk;
}

int run_score(const ScoreFlags& flags) {
  setup_logging(flags.common);
  Config config = Config::load(flags.common.config_path, flags.common.overrides);
  const TrainConfig setup = read_train_config(config, true);
  EvalRunOptions options = read_eval_run_options(config);
  if (!flags.naive.empty()) options.naive = flags.naive;
  if (flags.no_plots) options.plots = false;
  config.check_keys();
  std::optional<PoseFileFormat> format;
  if (!flags.format.empty()) format = parse_pose_file_format(flags.format);
  const RelativeConvention convention = parse_relative_convention(flags.convention);
  const TranslationMode translation = parse_translation_mode(flags.translation);

  PhaseTimer timer;
  const SplitFrames train = read_split(setup.dataset, "train");
  log_split_warnings(train);
  const SplitFrames test = read_split(setup.dataset, "test");
  log_split_warnings(test);
  // Everything that can fail on the input is read and resolved before anything is written; the
  // file's text and entries go once resolved.
  PoseFileFormat file_format = PoseFileFormat::kAbsolute;
  std::string file_source;
  const ResolvedPredictions resolved = [&] {
    const PoseFile file =
        read_pose_file(flags.predictions, format, setup.dataset.scene_name(), flags.skip_invalid);
    check_translation_mode(translation, file.format, file.source);
    file_format = file.format;
    file_source = file.source;
    return resolve_predictions(file, train.frames, test.frames, setup.dataset.root, convention,
                               flags.skip_invalid);
  }();
  if (!resolved.invalid.empty()) {
    spdlog::warn("{}: {} invalid lines skipped (--skip-invalid), counted as missing:{}",
                 flags.predictions, resolved.invalid.size(), lines_text(resolved.invalid, 20));
  }
  if (resolved.relative.empty() && resolved.absolute.empty()) {
    throw InputError(str_cat(flags.predictions, ": no valid prediction left"));
  }
  const bool relative = file_format == PoseFileFormat::kRelative;
  spdlog::info("{}: {} {} predictions ({})", file_source,
               resolved.relative.size() + resolved.absolute.size(), to_string(file_format),
               relative ? to_string(convention) : "world-to-camera");
  timer.mark("read");
  const OutputLock lock = lock_output_dir(flags.out_dir, "rpr score");
  ensure_directory(flags.out_dir);
  write_text_atomic(join_path(flags.out_dir, "config.yaml"), config.resolved_yaml());
  const int status = relative
                         ? run_relative_score(flags, setup, options, train, test, resolved,
                                              convention, translation, &timer)
                         : run_absolute_score(flags, setup, options, train, test, resolved, &timer);
  spdlog::info("phases: {}", timer.summary());
  return status;
}

}  // namespace

int score_main(int argc, char** argv) {
  CLI::App app(
      "Score another method's predictions with the overlap-aware protocol: relative pairs "
      "'anchor query qw qx qy qz tx ty tz [confidence]' get rpr eval's sweep against the naive "
      "model; absolute poses 'name qw qx qy qz tx ty tz [confidence]' (world-to-camera; or a "
      "map-free .zip of pose_<scene>.txt) get the sweep over each query's overlap with the "
      "map, against the naive model and the closest map frame.",
      "rpr score");
  ScoreFlags flags;
  add_common_flags(app, &flags.common);
  app.footer(config_help_footer("score"));
  app.add_option("--predictions", flags.predictions, "The predictions file (.txt or .zip)")
      ->required();
  app.add_option("-o,--out", flags.out_dir, "Output directory")->capture_default_str();
  app.add_option("--format", flags.format, "relative | absolute (default: detected)")
      ->check(CLI::IsMember({"relative", "absolute"}));
  app.add_option("--convention", flags.convention,
                 "Relative files: anchor_from_query (rpr's label) | query_from_anchor")
      ->check(CLI::IsMember({"anchor_from_query", "query_from_anchor"}))
      ->capture_default_str();
  app.add_option("--translation", flags.translation,
                 "Translation error: metric (metres) | direction (the angle between the true "
                 "and predicted translation directions, degrees; relative files only, for "
                 "methods without metric scale)")
      ->check(CLI::IsMember({"metric", "direction"}))
      ->capture_default_str();
  app.add_option("--naive", flags.naive,
                 "Relative files: naive-model checkpoint (config eval.naive; default: fit on the "
                 "training pairs)");
  app.add_flag("--skip-invalid", flags.skip_invalid,
               "Treat invalid lines as missing predictions (listed in a warning) instead of "
               "failing");
  app.add_flag("--no-plots", flags.no_plots, "Skip the figures (config report.plots)");
  return parse_and_run(app, argc, argv, [&] { return run_score(flags); });
}

}  // namespace rpr
