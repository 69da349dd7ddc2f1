#include "train/train_data.h"

#include <algorithm>
#include <numeric>
#include <set>

#include "data/image.h"
#include "data/pair_loader.h"
#include "util/error.h"

namespace rpr {

namespace {

// Stream identifiers for mix_seed, so the subsets do not correlate with the loader's order.
constexpr uint64_t kFractionStream = 0x7661'6c69'6461'7465ULL;
constexpr uint64_t kSubsampleStream = 0x7375'6273'616d'706cULL;
constexpr uint64_t kBalanceStream = 0x6261'6c61'6e63'6521ULL;

PairSet with_pairs(const PairSet& like, std::vector<PairRecord> pairs) {
  PairSet set;
  set.info = like.info;
  set.pairs = std::move(pairs);
  return set;
}

// validation.mode sequences: the train sequences held out (validation.sequences, or the last
// validation.holdout of them in order of first appearance); ConfigError / InputError naming the
// key or `pair_file` when they cannot be.
std::vector<std::string> held_out_sequences(const std::vector<Frame>& frames,
                                            const ValidationOptions& validation,
                                            const std::string& pair_file) {
  std::vector<std::string> sequences;  // in order of first appearance
  for (const Frame& frame : frames) {
    if (std::find(sequences.begin(), sequences.end(), frame.sequence) == sequences.end()) {
      sequences.push_back(frame.sequence);
    }
  }
  if (sequences.size() < 2) {
    throw InputError(str_cat(pair_file,
                             ": validation.mode sequences needs at least two "
                             "sequences in the train split (it has ",
                             sequences.size(), "); use validation.mode fraction or none"));
  }
  std::vector<std::string> names = validation.sequences;
  if (names.empty()) {
    if (static_cast<size_t>(validation.holdout) >= sequences.size()) {
      throw ConfigError(
          str_cat("validation.holdout must be below the number of train "
                  "sequences (",
                  sequences.size(), ") (got ", validation.holdout, ")"));
    }
    names.assign(sequences.end() - validation.holdout, sequences.end());
  }
  std::string available;
  for (const std::string& s : sequences) available += (available.empty() ? "" : ", ") + s;
  for (const std::string& name : names) {
    if (std::find(sequences.begin(), sequences.end(), name) == sequences.end()) {
      throw ConfigError(str_cat("validation.sequences: '", name,
                                "' is not a sequence of the train split (", available, ")"));
    }
  }
  if (names.size() >= sequences.size()) {
    throw ConfigError(str_cat("validation.sequences: holding out every train sequence (", available,
                              ") leaves nothing to train on"));
  }
  return names;
}

// Pairs with neither frame in a held-out sequence train; a training anchor with a held-out query
// validates; the rest (a held-out anchor) is dropped and counted.
void hold_out_sequences(const std::vector<PairRecord>& pairs, const std::vector<Frame>& frames,
                        const std::vector<std::string>& names, std::vector<PairRecord>* train,
                        std::vector<PairRecord>* held, size_t* dropped) {
  const std::set<std::string> held_out(names.begin(), names.end());
  std::vector<uint8_t> is_held(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) is_held[i] = held_out.count(frames[i].sequence);
  for (const PairRecord& record : pairs) {
    const bool anchor_held = is_held[record.anchor] != 0;
    const bool query_held = is_held[record.query] != 0;
    if (!anchor_held && !query_held) {
      train->push_back(record);
    } else if (!anchor_held && query_held) {
      held->push_back(record);
    } else {
      ++*dropped;
    }
  }
}

}  // namespace

PairSet subsample_pairs(const PairSet& pairs, size_t max_pairs, uint64_t seed) {
  if (max_pairs == 0 || pairs.pairs.size() <= max_pairs) return pairs;
  std::vector<uint32_t> order(pairs.pairs.size());
  std::iota(order.begin(), order.end(), 0u);
  Rng rng(mix_seed(seed, kSubsampleStream, pairs.pairs.size(), max_pairs));
  for (size_t i = 0; i < max_pairs; ++i) {  // partial Fisher-Yates
    std::swap(order[i], order[i + rng.below(order.size() - i)]);
  }
  order.resize(max_pairs);
  std::sort(order.begin(), order.end());
  std::vector<PairRecord> kept;
  kept.reserve(max_pairs);
  for (uint32_t i : order) kept.push_back(pairs.pairs[i]);
  return with_pairs(pairs, std::move(kept));
}

std::vector<Rigid3> pair_labels(const PairSet& pairs) {
  std::vector<Rigid3> labels;
  labels.reserve(pairs.pairs.size());
  for (const PairRecord& record : pairs.pairs) labels.push_back(record.anchor_from_query());
  return labels;
}

TrainValidationPairs split_train_validation(const PairSet& pairs, const std::vector<Frame>& frames,
                                            const PairSelectionOptions& selection,
                                            const ValidationOptions& validation, uint64_t seed,
                                            const std::string& pair_file) {
  if (!pairs.info.same_split()) {
    throw InputError(str_cat(pair_file,
                             ": training pairs must lie within one split (this file "
                             "pairs split '",
                             pairs.info.anchor_split, "' with split '", pairs.info.query_split,
                             "')"));
  }
  check_pairs_match_frames(pairs, frames, frames, pair_file);

  TrainValidationPairs out;
  std::vector<PairRecord> in_range;
  in_range.reserve(pairs.pairs.size());  // usually all of them: no copies while growing
  for (const PairRecord& record : pairs.pairs) {
    if (record.score >= selection.min_overlap && record.score <= selection.max_overlap) {
      in_range.push_back(record);
    } else {
      ++out.outside_overlap;
    }
  }

  std::vector<PairRecord> train;
  std::vector<PairRecord> held;
  if (validation.mode == ValidationMode::kSequences) {
    out.held_out = held_out_sequences(frames, validation, pair_file);
    hold_out_sequences(in_range, frames, out.held_out, &train, &held, &out.dropped);
  } else if (validation.mode == ValidationMode::kFraction) {
    train.reserve(in_range.size());
    for (size_t i = 0; i < in_range.size(); ++i) {
      Rng rng(mix_seed(seed, kFractionStream, in_range[i].anchor, in_range[i].query));
      (rng.uniform() < validation.fraction ? held : train).push_back(in_range[i]);
    }
  } else {
    train = std::move(in_range);
  }

  if (train.empty()) {
    throw InputError(str_cat(
        pair_file, ": no training pairs remain with overlap in [", selection.min_overlap, ", ",
        selection.max_overlap, "] (", pairs.pairs.size(), " pairs in the set, ",
        out.outside_overlap, " outside the range",
        validation.mode == ValidationMode::kNone ? ""
                                                 : str_cat(", ", held.size(), " for validation"),
        "): lower train.min_overlap"));
  }
  out.train = with_pairs(pairs, std::move(train));
  if (selection.max_pairs > 0) {
    const size_t before = out.train.pairs.size();
    out.train = subsample_pairs(out.train, static_cast<size_t>(selection.max_pairs), seed);
    out.capped = before - out.train.pairs.size();
  }
  out.validation = with_pairs(pairs, std::move(held));
  if (validation.max_pairs > 0) {
    out.validation =
        subsample_pairs(out.validation, static_cast<size_t>(validation.max_pairs), seed + 1);
  }
  return out;
}

CombinedScenes combine_scenes(const std::vector<ScenePairs>& scenes,
                              const PairSelectionOptions& selection, uint64_t seed) {
  if (scenes.empty()) throw InputError("combine_scenes: no scene");
  CombinedScenes out;
  std::set<std::string> names;
  for (const ScenePairs& scene : scenes) {
    if (!names.insert(scene.name).second) {
      throw InputError(str_cat("two scenes are named '", scene.name,
                               "' (scene names must differ: set dataset.name)"));
    }
  }
  PairSetInfo& info = out.split.train.info;
  info = scenes.front().split.train.info;
  info.scene.clear();
  info.anchor_names.clear();
  info.query_names.clear();
  std::vector<PairRecord>& train = out.split.train.pairs;
  std::vector<PairRecord>& validation = out.split.validation.pairs;
  for (const ScenePairs& scene : scenes) {
    SceneRange range;
    range.name = scene.name;
    range.frame_begin = out.frames.size();
    const uint32_t offset = static_cast<uint32_t>(range.frame_begin);
    out.frames.insert(out.frames.end(), scene.frames.begin(), scene.frames.end());
    range.frame_end = out.frames.size();
    const PairSetInfo& own = scene.split.train.info;
    info.scene += (info.scene.empty() ? "" : "+") + scene.name;
    info.anchor_names.insert(info.anchor_names.end(), own.anchor_names.begin(),
                             own.anchor_names.end());
    info.query_names.insert(info.query_names.end(), own.query_names.begin(), own.query_names.end());
    auto shifted = [offset](PairRecord record) {
      record.anchor += offset;
      record.query += offset;
      return record;
    };
    range.train_begin = train.size();
    for (const PairRecord& r : scene.split.train.pairs) train.push_back(shifted(r));
    range.train_end = train.size();
    range.validation_begin = validation.size();
    for (const PairRecord& r : scene.split.validation.pairs) validation.push_back(shifted(r));
    range.validation_end = validation.size();
    out.split.held_out.insert(out.split.held_out.end(), scene.split.held_out.begin(),
                              scene.split.held_out.end());
    out.split.outside_overlap += scene.split.outside_overlap;
    out.split.dropped += scene.split.dropped;
    out.split.capped += scene.split.capped;
    out.scenes.push_back(range);
  }
  out.own_train_pairs = train.size();
  // Each scene's samples per pass: its own pairs.
  std::vector<std::vector<size_t>> samples(out.scenes.size());
  for (size_t s = 0; s < out.scenes.size(); ++s) {
    const SceneRange& range = out.scenes[s];
    for (size_t i = range.train_begin; i < range.train_end; ++i) samples[s].push_back(i);
  }
  if (selection.scene_weighting == SceneWeighting::kBalanced) {
    size_t largest = 0;
    for (const std::vector<size_t>& own : samples) largest = std::max(largest, own.size());
    for (size_t s = 0; s < out.scenes.size(); ++s) {
      const size_t count = samples[s].size();
      if (count == 0) continue;
      // Whole seeded permutations of the scene's samples until it has `largest`.
      std::vector<size_t> order;
      Rng rng(mix_seed(seed, kBalanceStream, s, count));
      for (size_t added = count; added < largest;) {
        order = samples[s];
        for (size_t i = count - 1; i > 0; --i) std::swap(order[i], order[rng.below(i + 1)]);
        for (size_t i = 0; i < count && added < largest; ++i, ++added) {
          const PairRecord repeat = train[order[i]];  // (push_back may reallocate)
          train.push_back(repeat);
        }
      }
    }
  }
  out.split.validation.info = info;
  return out;
}

}  // namespace rpr
