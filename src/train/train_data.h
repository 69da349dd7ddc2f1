#pragma once
// Which pairs train and which validate (issue 4). The pairs of the train split (mined within the
// split, or read from a pair file) are cut by overlap, then divided:
//   sequences mode: queries from held-out sequences (anchors from the others) validate, pairs
//                   with both frames in the other sequences train, the rest are dropped;
//   fraction mode:  a fixed random share of the pairs validates, the others train;
//   none:           every pair trains.
// Both results keep the input's sidecar (frame lists), so pair indices stay valid for a
// PairDataset built on the same train-split frames. No torch.

#include <cstdint>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/pair_file.h"
#include "geometry/rigid3.h"
#include "train/train_options.h"

namespace rpr {

struct TrainValidationPairs {
  PairSet train;                      // the training pairs
  PairSet validation;                 // the validation pairs (empty in mode none)
  std::vector<std::string> held_out;  // sequences mode: the held-out sequence names
  size_t outside_overlap = 0;         // pairs outside [min_overlap, max_overlap]
  size_t dropped = 0;                 // sequences mode: pairs whose anchor is held out
  size_t capped = 0;                  // training pairs removed by max_pairs
};

// Divides `pairs`, a within-split pair set over `frames` (checked with
// check_pairs_match_frames, `pair_file` names it in errors). Throws InputError when the set is
// not within one split, when no training pair remains, or (mode sequences) when the split has
// fewer than two sequences; ConfigError when a named held-out sequence is not in the split
// (listing the split's sequences). Random choices (fraction, max_pairs) come from `seed`.
TrainValidationPairs split_train_validation(const PairSet& pairs, const std::vector<Frame>& frames,
                                            const PairSelectionOptions& selection,
                                            const ValidationOptions& validation, uint64_t seed,
                                            const std::string& pair_file = "<pairs>");

// A fixed random subset of at most `max_pairs` pairs (all when max_pairs is 0 or the set is
// smaller), in the set's order.
PairSet subsample_pairs(const PairSet& pairs, size_t max_pairs, uint64_t seed);

// The labels anchor_from_query of the set's pairs.
std::vector<Rigid3> pair_labels(const PairSet& pairs);

// Several scenes in one run (issue 10). Each scene's pairs are mined and divided within the
// scene; combine_scenes concatenates the scenes' frames and offsets their pair indices, so a
// pair never joins frames of two scenes.
struct ScenePairs {
  std::string name;            // the scene's name (unique in a run)
  std::vector<Frame> frames;   // its train-split frames
  TrainValidationPairs split;  // its pairs, divided within the scene
};

// Where a scene's pairs sit in the combined sets: training pairs [train_begin, train_end) (its
// own pairs, once; balanced repeats come after every scene's own pairs), validation pairs
// [validation_begin, validation_end), frames [frame_begin, frame_end).
struct SceneRange {
  std::string name;
  size_t frame_begin = 0, frame_end = 0;
  size_t train_begin = 0, train_end = 0;
  size_t validation_begin = 0, validation_end = 0;
};

struct CombinedScenes {
  std::vector<Frame> frames;   // every scene's frames, scene by scene
  TrainValidationPairs split;  // the combined training and validation pairs over `frames`
  std::vector<SceneRange> scenes;
  size_t own_train_pairs = 0;  // training pairs before the balanced repeats
};

// Concatenates the scenes (at least one); the first own_train_pairs training pairs are each
// scene's own pairs once, and every repeat comes after them. A scene's samples per pass are its
// own pairs. With SceneWeighting::kBalanced each scene's samples are then repeated in a seeded
// order (from `seed`) up to the largest scene's count, so every scene has as many; validation pairs
// are never repeated. Throws InputError when two scenes have the same name.
CombinedScenes combine_scenes(const std::vector<ScenePairs>& scenes,
                              const PairSelectionOptions& selection, uint64_t seed);

}  // namespace rpr
