// rpr train: train the Siamese relative pose regressor from a YAML config (issue 4). Reads the
// dataset's train split, mines (or loads) its pairs, holds out validation pairs, fits the naive
// model, and runs the trainer (train/trainer.h) into a run directory; --resume continues a run.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <set>
#include <string>

#include "app/cli.h"
#include "app/command_keys.h"
#include "app/commands.h"
#include "app/eval_common.h"
#include "config/config.h"
#include "config/options_io.h"
#include "config/train_options_io.h"
#include "data/pair_mining.h"
#include "train/train_data.h"
#include "train/train_setup.h"  // make_train_job
#include "train/trainer.h"
#include "util/error.h"
#include "util/files.h"
#include "util/progress.h"

namespace rpr {

namespace {

struct TrainFlags {
  CommonFlags common;
  std::string out_dir;
  std::string resume_dir;
  bool force = false;
  bool dry_run = false;
  int64_t stop_after = 0;
};

std::atomic<bool> g_stop_requested{false};

extern "C" void on_stop_signal(int) { g_stop_requested.store(true); }

// The keys whose values differ between two resolved configurations, "key: old -> new".
std::vector<std::string> config_changes(const Config& before, const Config& after) {
  const auto a = before.resolved_values();
  const auto b = after.resolved_values();
  std::vector<std::string> changes;
  size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].first < b[j].first)) {
      changes.push_back(str_cat(a[i].first, ": ", a[i].second, " -> (removed)"));
      ++i;
    } else if (i == a.size() || b[j].first < a[i].first) {
      changes.push_back(str_cat(b[j].first, ": (new) -> ", b[j].second));
      ++j;
    } else {
      if (a[i].second != b[j].second) {
        changes.push_back(str_cat(a[i].first, ": ", a[i].second, " -> ", b[j].second));
      }
      ++i;
      ++j;
    }
  }
  return changes;
}

// The run directory and the config file: --out and --config, or the run's own with --resume.
void resolve_run(const TrainFlags& flags, std::string* run_dir, std::string* config_path) {
  *run_dir = flags.out_dir;
  *config_path = flags.common.config_path;
  if (!flags.resume_dir.empty()) {
    if (!run_dir->empty() && *run_dir != flags.resume_dir) {
      throw ConfigError(str_cat("--out ", *run_dir, " differs from --resume ", flags.resume_dir,
                                ": a resumed run continues in its own directory"));
    }
    *run_dir = flags.resume_dir;
    if (config_path->empty()) *config_path = join_path(*run_dir, kRunConfigFile);
  }
  if (run_dir->empty() && !flags.dry_run) throw ConfigError("--out RUN_DIR is required");
}

void print_dry_run(const std::string& config_path, const TrainConfig& setup) {
  std::printf(
      "%s: configuration is valid (dataset %s '%s', model ResNet-%d width %d, %d epochs, "
      "lr %g, batch %d)\n",
      config_path.empty() ? "<defaults>" : config_path.c_str(),
      to_string(setup.dataset.format).c_str(), setup.dataset.root.c_str(),
      setup.model.siamese.backbone.depth, setup.model.siamese.backbone.width, setup.train.epochs,
      setup.train.lr, setup.loader.batch_size);
}

// --resume: the configuration against the run's stored config.yaml. Returns whether the trainer
// must be forced (a changed configuration with --force); without --force a change is refused.
bool check_resumed_config(const TrainFlags& flags, const std::string& run_dir,
                          const Config& config) {
  const std::string stored_path = join_path(run_dir, kRunConfigFile);
  Config stored = Config::load(stored_path);
  read_train_config(stored);
  const std::vector<std::string> changes = config_changes(stored, config);
  if (changes.empty()) return false;
  std::string list;
  for (const std::string& change : changes) list += "\n  " + change;
  if (!flags.force) {
    throw ConfigError(str_cat("--resume ", run_dir, ": the configuration differs from the run's ",
                              stored_path, " in ", changes.size(), " key(s):", list,
                              "\nresume with the run's own configuration, or add --force to "
                              "continue with the new one"));
  }
  spdlog::warn("--force: resuming {} with a changed configuration ({} key(s)):{}", run_dir,
               changes.size(), list);
  return true;
}

// One scene's training pairs (train.pairs, or mined train x train and written into the run
// directory by the writer), divided into training and validation pairs within the scene.
// Appends where they came from to *pair_source.
ScenePairs scene_training_pairs(const SceneSetup& scene, const TrainConfig& setup,
                                const std::string& run_dir, bool several, bool progress,
                                bool writer, std::string* pair_source) {
  const SplitFrames frames = read_split(scene.dataset, "train");
  log_split_warnings(frames);
  PairSet pairs;
  std::string source;
  if (!setup.pairs_file.empty()) {
    pairs = read_pair_set(setup.pairs_file);
    source = setup.pairs_file;
    spdlog::info("{} pairs read from {}", pairs.pairs.size(), source);
  } else {
    PairMiningStats stats;
    Progress bar(several ? "mining training pairs of " + scene.dataset.scene_name()
                         : std::string("mining training pairs"),
                 frames.frames.size(), progress);
    std::vector<PairRecord> records = mine_pairs(frames.frames, frames.frames, true, scene.mining,
                                                 &stats, [&](uint64_t rows) { bar.add(rows); });
    bar.finish();
    pairs = make_pair_set(scene.dataset, frames, frames, scene.mining, std::move(records), stats);
    source = join_path(run_dir, several ? "pairs_train_train_" + scene.dataset.scene_name() + ".npy"
                                        : std::string("pairs_train_train.npy"));
    spdlog::info("{}{} train x train pairs with overlap in [{}, {}] mined in {:.1f} s",
                 several ? scene.dataset.scene_name() + ": " : std::string(), pairs.pairs.size(),
                 scene.mining.min_score, scene.mining.max_score, stats.seconds);
    if (pairs.pairs.empty()) {
      throw InputError(str_cat("no pair of the train split of '", scene.dataset.scene_name(),
                               "' has overlap in [", scene.mining.min_score, ", ",
                               scene.mining.max_score, "]: lower train.min_overlap"));
    }
  }
  TrainValidationPairs split = split_train_validation(pairs, frames.frames, setup.selection,
                                                      setup.validation, setup.train.seed, source);
  if (writer && setup.pairs_file.empty()) {
    ensure_directory(run_dir);
    write_pair_set(source, pairs);
  }
  *pair_source += (pair_source->empty() ? "" : ", ") + source;
  return {scene.dataset.scene_name(), frames.frames, std::move(split)};
}

// Logs the training set: pairs, samples per pass, validation pairs and, with several scenes,
// each scene's share.
void log_training_set(const TrainConfig& setup, const CombinedScenes& combined, bool several) {
  const TrainValidationPairs& split = combined.split;
  std::string held;  // each held-out sequence name once (scenes often share them)
  std::set<std::string> listed;
  for (const std::string& name : split.held_out) {
    if (listed.insert(name).second) held += (held.empty() ? "" : ", ") + name;
  }
  const size_t samples = split.train.pairs.size();
  // Why a pass draws more samples than there are pairs: the keys that repeat pairs.
  std::string repeated_by;
  if (several && setup.selection.scene_weighting == SceneWeighting::kBalanced) {
    repeated_by = "train.scene_weighting: balanced";
  }
  spdlog::info("{} training pairs{}, {} validation pairs ({}{}){}", combined.own_train_pairs,
               samples != combined.own_train_pairs
                   ? str_cat(" (", samples, " samples per pass, repeated by ", repeated_by, ")")
                   : std::string(),
               split.validation.pairs.size(), to_string(setup.validation.mode),
               held.empty() ? "" : ": queries from " + held,
               split.capped ? str_cat(" (", split.capped,
                                      " more training pairs left out by "
                                      "train.max_pairs)")
                            : std::string());
  if (!several) return;
  for (const SceneRange& r : combined.scenes) {
    spdlog::info("  scene {}: {} frames, {} training pairs, {} validation pairs", r.name,
                 r.frame_end - r.frame_begin, r.train_end - r.train_begin,
                 r.validation_end - r.validation_begin);
  }
  if (setup.selection.scene_weighting == SceneWeighting::kBalanced) {
    spdlog::info("  balanced: every scene {} samples per pass", samples / combined.scenes.size());
  }
}

void print_summary(const TrainSummary& summary, const std::string& run_dir) {
  std::printf("%s %s after %lld steps (%.1f s, %.1f pairs/s)\n",
              summary.finished ? "training finished" : "training stopped", run_dir.c_str(),
              static_cast<long long>(summary.steps), summary.seconds, summary.pairs_per_second);
  if (!summary.epochs.empty() && summary.epochs.back().validated) {
    const ValidationResult& v = summary.epochs.back().validation;
    std::printf("  validation (%zu pairs): median %.3f m, %.2f deg; MASE t %.3f, MASE R %.3f\n",
                v.pairs, v.median_t, v.median_r, v.mase_t, v.mase_r);
  }
  std::printf("  checkpoint: %s\n", summary.last_checkpoint.c_str());
  if (!summary.best_checkpoint.empty()) {
    std::printf("  best:       %s\n", summary.best_checkpoint.c_str());
  }
  std::printf("  logs:       %s, %s\n", join_path(run_dir, kEpochLogFile).c_str(),
              join_path(run_dir, kStepLogFile).c_str());
  if (!summary.finished) std::printf("  continue with: rpr train --resume %s\n", run_dir.c_str());
}

int run_train(const TrainFlags& flags) {
  setup_logging(flags.common);
  std::string run_dir;
  std::string config_path;
  resolve_run(flags, &run_dir, &config_path);
  const bool resume = !flags.resume_dir.empty();

  Config config = Config::load(config_path, flags.common.overrides);
  TrainConfig setup = read_train_config(config);
  config.check_keys();
  // train.precision bf16 on a CPU without bfloat16 instructions: refused before any pair is
  // mined or written (the trainer resolves it again for callers of train()).
  backbone_dtype_for(setup.train.precision);
  if (flags.dry_run) {
    print_dry_run(config_path, setup);
    return kExitOk;
  }
  const bool force = resume ? check_resumed_config(flags, run_dir, config) : flags.force;

  const DistributedOptions distributed = distributed_options_from_env(setup.distributed_timeout_s);
  const bool writer = distributed.rank == 0;
  const OutputLock lock = writer ? lock_output_dir(run_dir, "rpr train") : OutputLock();
  if (!writer) spdlog::set_level(spdlog::level::warn);

  // Each scene's pairs, mined and divided within the scene (several scenes: issue 10).
  const bool several = setup.scenes.size() > 1;
  std::vector<ScenePairs> scenes;
  std::string pair_source;
  for (const SceneSetup& scene : setup.scenes) {
    scenes.push_back(scene_training_pairs(scene, setup, run_dir, several,
                                          !flags.common.quiet && writer, writer, &pair_source));
  }
  const CombinedScenes combined = combine_scenes(scenes, setup.selection, setup.train.seed);
  log_training_set(setup, combined, several);

  TrainJob job = make_train_job(setup, combined.split, combined.frames, run_dir,
                                config.resolved_yaml(), pair_source);
  if (several) job.scenes = combined.scenes;
  job.own_train_pairs = combined.own_train_pairs;
  job.distributed = distributed;
  spdlog::info(
      "training ResNet-{} (width {}, {} stem) at {}x{} on {} thread(s){}, batch {} x {} "
      "process(es), {} epochs",
      setup.model.siamese.backbone.depth, setup.model.siamese.backbone.width,
      to_string(setup.model.siamese.backbone.stem), setup.train_images.width,
      setup.train_images.height, setup.train.resolved_threads(),
      setup.train.deterministic ? " (deterministic)" : "", setup.loader.batch_size,
      distributed.world_size, setup.train.epochs);

  TrainControl control;
  control.resume = resume;
  control.force = force;
  control.stop_after_steps = flags.stop_after;
  control.stop_requested = &g_stop_requested;
  control.progress = !flags.common.quiet && writer;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const TrainSummary summary = train(job, control);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  if (writer) print_summary(summary, run_dir);
  if (summary.finished || flags.stop_after > 0) return kExitOk;
  return g_stop_requested.load() ? 130 : kExitInputError;  // 130: stopped by SIGINT / SIGTERM
}

}  // namespace

int train_main(int argc, char** argv) {
  CLI::App app(
      "Train the Siamese relative pose regressor (configs/quick.yaml for a quick CPU "
      "run on a synthetic scene). Distributed: start one process per rank with RANK, "
      "WORLD_SIZE, MASTER_ADDR, MASTER_PORT set (tools/launch_local.sh N rpr train ...).",
      "rpr train");
  TrainFlags flags;
  add_common_flags(app, &flags.common);
  app.footer(config_help_footer("train"));
  app.add_option("-o,--out", flags.out_dir, "Run directory to create");
  app.add_option("--resume", flags.resume_dir,
                 "Continue the run in this directory from checkpoints/last.pt (its config.yaml "
                 "unless --config is given)");
  app.add_flag("--force", flags.force,
               "With --resume: continue even though the configuration changed (lists the changes)");
  app.add_flag("--dry-run", flags.dry_run, "Only read and check the configuration");
  app.add_option("--stop-after", flags.stop_after,
                 "Stop after this many steps in total, writing a checkpoint, as if interrupted");
  return parse_and_run(app, argc, argv, [&] { return run_train(flags); });
}

}  // namespace rpr
