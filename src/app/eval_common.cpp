#include "app/eval_common.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "config/options_io.h"
#include "data/pair_loader.h"
#include "data/pair_mining.h"
#include "protocol/protocol_record.h"
#include "train/train_data.h"
#include "train/trainer.h"
#include "util/error.h"
#include "util/files.h"
#include "util/progress.h"

namespace rpr {

PairSet training_pairs(const TrainConfig& setup, const SplitFrames& train, bool progress) {
  PairSet pairs;
  std::string source = setup.pairs_file;
  if (!setup.pairs_file.empty()) {
    pairs = read_pair_set(setup.pairs_file);
  } else {
    // Pairs outside the training range are cut by split_train_validation: mining only the
    // range gives the same training pairs with a fraction of the memory (a superset: the float
    // bounds round outwards or not at all).
    PairMiningOptions mining = setup.mining;
    mining.min_score = std::max(mining.min_score, setup.selection.min_overlap);
    mining.max_score =
        std::max(mining.min_score, std::min(mining.max_score, setup.selection.max_overlap));
    PairMiningStats stats;
    Progress bar("mining training pairs", train.frames.size(), progress);
    std::vector<PairRecord> records = mine_pairs(train.frames, train.frames, true, mining, &stats,
                                                 [&](uint64_t rows) { bar.add(rows); });
    bar.finish();
    pairs = make_pair_set(setup.dataset, train, train, mining, std::move(records), stats);
    source = "mined train x train pairs";
    if (pairs.pairs.empty()) {
      throw InputError(str_cat("no pair of the train split of '", setup.dataset.scene_name(),
                               "' has overlap in [", setup.mining.min_score, ", ",
                               setup.mining.max_score, "]: the naive model cannot be fit"));
    }
  }
  return split_train_validation(pairs, train.frames, setup.selection, setup.validation,
                                setup.train.seed, source)
      .train;
}

PairSet evaluation_pairs(const TrainConfig& setup, const EvalRunOptions& options,
                         const SplitFrames& train, const SplitFrames& test, bool progress,
                         const std::string& out_dir, std::string* source) {
  if (!options.pairs.empty()) {
    PairSet pairs = read_pair_set(options.pairs);
    if (pairs.info.anchor_split != "train" || pairs.info.query_split != "test") {
      throw InputError(
          str_cat(options.pairs,
                  ": eval.pairs must pair train anchors with test "
                  "queries (this file pairs ",
                  pairs.info.anchor_split, " x ", pairs.info.query_split,
                  "); mine them with rpr pairs --anchor-split train --query-split test"));
    }
    check_pairs_match_frames(pairs, train.frames, test.frames, options.pairs);
    *source = "`" + options.pairs + "`";
    return pairs;
  }
  PairMiningOptions mining = setup.mining;
  mining.min_score = options.eval.sweep.thresholds.front();
  mining.max_score = 1.0;
  PairMiningStats stats;
  Progress bar("mining test x train pairs", train.frames.size(), progress);
  std::vector<PairRecord> records = mine_pairs(train.frames, test.frames, false, mining, &stats,
                                               [&](uint64_t rows) { bar.add(rows); });
  bar.finish();
  PairSet pairs = make_pair_set(setup.dataset, train, test, mining, std::move(records), stats);
  if (pairs.pairs.empty()) {
    throw InputError(str_cat("no test frame of '", setup.dataset.scene_name(),
                             "' overlaps a train frame with score >= ", mining.min_score,
                             " (the lowest of eval.thresholds): nothing to evaluate"));
  }
  const std::string path = join_path(out_dir, "pairs_train_test.npy");
  write_pair_set(path, pairs);
  *source = str_cat("mined, overlap >= ", mining.min_score, ", written to `pairs_train_test.npy`");
  spdlog::info("{} test x train pairs with overlap >= {} mined in {:.1f} s", pairs.pairs.size(),
               mining.min_score, stats.seconds);
  return pairs;
}

nlohmann::json protocol_json(const std::string& kind, const TrainConfig& setup,
                             const SplitFrames& train, const SplitFrames& test,
                             const SweepOptions& sweep) {
  ProtocolRecord record;
  record.kind = kind;
  record.dataset = setup.dataset;
  record.train_source = train.source;
  record.test_source = test.source;
  record.mining = setup.mining;
  record.thresholds = sweep.thresholds;
  record.mase_reference = sweep.mase_reference;
  return protocol_json(record);
}

std::vector<std::string> run_scenes(const std::string& run_dir) {
  const std::string path = join_path(run_dir, kRunConfigFile);
  if (!is_file(path)) return {};
  try {
    Config config = Config::load(path);
    std::vector<std::string> names;
    for (const SceneSetup& scene : read_train_config(config).scenes) {
      names.push_back(scene.dataset.scene_name());
    }
    return names;
  } catch (const ConfigError&) {
    return {};  // not a config rpr train reads (an older or hand-made run): unknown
  } catch (const InputError&) {
    return {};  // unreadable: unknown as well
  }
}

Model resolve_naive(const std::string& explicit_path, const std::string& checkpoint,
                    const TrainConfig& setup, const SplitFrames& train, bool progress,
                    std::string* source) {
  if (!explicit_path.empty()) {
    Model naive = load_model(explicit_path);
    if (!naive.naive) {
      throw InputError(str_cat(explicit_path,
                               ": a Siamese checkpoint, expected a naive model "
                               "(rpr train writes it as naive.pt in the run directory)"));
    }
    *source = "`" + explicit_path + "`";
    return naive;
  }
  const std::string scene = setup.dataset.scene_name();
  const std::filesystem::path dir = std::filesystem::path(checkpoint).parent_path();
  for (const std::filesystem::path& run : {dir, dir.parent_path()}) {
    const std::filesystem::path pooled = run / kNaiveCheckpointFile;
    if (!is_file(pooled.string())) continue;
    // The run's naive model serves only a scene the run was trained on: its own naive model
    // (naive_<scene>.pt of a run on several scenes, else naive.pt); any other scene gets a
    // naive model fit on its own training pairs, so that MASE compares like with like.
    const std::vector<std::string> trained = run_scenes(run.string());
    if (!trained.empty() && std::find(trained.begin(), trained.end(), scene) == trained.end()) {
      std::string list;
      for (const std::string& t : trained) list += (list.empty() ? "" : ", ") + t;
      spdlog::info(
          "the checkpoint's run was trained on {}, not on '{}': the naive model is fit on "
          "'{}''s own training pairs",
          list, scene, scene);
      break;
    }
    const std::filesystem::path own = run / scene_naive_file(scene);
    const std::filesystem::path candidate = is_file(own.string()) ? own : pooled;
    Model naive = load_model(candidate.string());
    if (naive.naive) {
      *source = "`" + candidate.string() + "` (the checkpoint's run)";
      return naive;
    }
  }
  const PairSet pairs = training_pairs(setup, train, progress);
  *source = str_cat("fit on ", pairs.pairs.size(), " training pairs (overlap in [",
                    setup.selection.min_overlap, ", ", setup.selection.max_overlap, "])");
  spdlog::info("no naive.pt beside {}: naive model {}", checkpoint, *source);
  return fit_naive_model(pairs);
}

std::vector<Frame> frames_with_images(const SplitFrames& split, bool skip,
                                      std::vector<std::string>* missing) {
  const std::vector<size_t> without = frames_without_images(split.frames);
  if (without.empty()) return split.frames;
  std::string list;
  constexpr size_t kShown = 10;
  for (size_t i = 0; i < without.size() && i < kShown; ++i) {
    list += (i ? ", " : "") + split.frames[without[i]].name;
  }
  if (without.size() > kShown) list += str_cat(" and ", without.size() - kShown, " more");
  if (!skip) {
    throw InputError(str_cat(split.source, ": ", without.size(), " of the ", split.frames.size(),
                             " ", split.split, " frames have no colour image on disk: ", list,
                             "; set eval.skip_missing_images: true to leave them out"));
  }
  spdlog::warn("{}: leaving out {} {} frames without an image: {}", split.source, without.size(),
               split.split, list);
  std::vector<Frame> kept;
  size_t next = 0;
  for (size_t i = 0; i < split.frames.size(); ++i) {
    if (next < without.size() && without[next] == i) {
      missing->push_back(split.split + " " + split.frames[i].name);
      ++next;
      continue;
    }
    kept.push_back(split.frames[i]);
  }
  return kept;
}

}  // namespace rpr
