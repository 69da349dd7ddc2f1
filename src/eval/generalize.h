#pragma once
// Cross-scene generalization (SPEC sections 1 and 6), torch-free part: the scene x scene
// result of models trained on one scene and evaluated on every scene, and the descriptor
// cosine-similarity statistics between the image sets of two scenes.

#include <cmath>
#include <string>
#include <vector>

#include "eval/retrieval.h"
#include "metrics/sweep.h"

namespace rpr {

// Cosine similarity statistics between the descriptors of two image sets.
struct SimilarityStats {
  double min = NAN;
  double mean = NAN;
  double max = NAN;
  size_t pairs = 0;  // descriptor pairs compared
};

// Over every (i, j) with a row i of `a` and a row j of `b`; when `same_set` (a and b are the
// same images) the pairs i == j are left out. Rows are normalised here. An empty set gives
// pairs = 0 and NaN statistics.
SimilarityStats descriptor_similarity(const DescriptorMatrix& a, const DescriptorMatrix& b,
                                      bool same_set);

// `count` indices spread evenly over [0, n) (all of them when n <= count).
std::vector<size_t> even_sample(size_t n, size_t count);

// One model (trained on train_scene) evaluated on one scene.
struct GeneralizeCell {
  std::string train_scene;
  std::string eval_scene;
  SweepResult sweep;  // over GeneralizeResult::sweep thresholds; MASE against the eval scene's
                      // naive model (the mean of that scene's training labels)
};

struct GeneralizeResult {
  std::vector<std::string> scenes;                 // evaluated scenes (columns)
  std::vector<std::string> trained;                // scenes with a model (rows)
  std::vector<std::string> checkpoints;            // the checkpoint of each row
  std::vector<std::vector<GeneralizeCell>> cells;  // [trained][scenes]
  SweepOptions sweep;                              // thresholds and metric options of every cell
  double threshold = 0.3;         // the threshold of the scene x scene tables (one of sweep's)
  std::string similarity_model;   // the row whose descriptors the similarity matrix uses
  size_t similarity_samples = 0;  // images sampled per scene
  std::vector<std::vector<SimilarityStats>> similarity;  // [scenes][scenes]

  // Index of `threshold` in sweep.thresholds; throws ConfigError when it is not one of them.
  size_t threshold_index() const;
};

}  // namespace rpr
