#pragma once
// What `rpr train` trains, as plain option structs (read from YAML by config/train_options_io.h,
// built in code by commands whose scenes come from elsewhere, such as rpr generalize), and the
// trainer's job made of them.

#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/image.h"
#include "data/pair_loader.h"
#include "data/pair_mining.h"
#include "model/loss.h"
#include "model/model.h"
#include "train/train_data.h"
#include "train/train_options.h"
#include "train/trainer.h"

namespace rpr {

// One scene of a run: its dataset and how its pairs are mined.
struct SceneSetup {
  DatasetOptions dataset;
  PairMiningOptions mining;
};

// Everything `rpr train` reads.
struct TrainConfig {
  std::vector<SceneSetup> scenes;      // the dataset section, or each element of datasets (its
                                       // overlap section over the top-level one); at least one
  DatasetOptions dataset;              // the first scene's (what eval, reloc and score evaluate)
  PairMiningOptions mining;            // overlap.*; its score range follows train.min/max_overlap
                                       // unless pairs.min_score / pairs.max_score are set
  std::string pairs_file;              // train.pairs: a pair file of the train split to use
                                       // instead of mining; empty: mine
  PairSelectionOptions selection;      // train.min_overlap, ...
  ValidationOptions validation;        // validation.*
  ImageTransformOptions train_images;  // images.train.*
  ImageTransformOptions validation_images;  // images.eval.*
  LoaderOptions loader;                     // loader.*
  PairDatasetOptions samples;               // loader.swap_probability, cache, ...
  ModelOptions model;                       // model.*
  LossOptions loss;                         // loss.*
  TrainOptions train;                       // train.*, seed, threads
  double distributed_timeout_s = 300.0;     // distributed.timeout_s: collective timeout, > 0
};

// The trainer's job for `setup` on the divided pairs of the train split `frames`: model, loss,
// optimiser and loader settings, the training pairs with the training transform, the validation
// pairs (if any) with the evaluation transform and no pair swap. `pair_source` names the pairs
// in messages. The caller sets the distributed options.
TrainJob make_train_job(const TrainConfig& setup, const TrainValidationPairs& split,
                        const std::vector<Frame>& frames, const std::string& run_dir,
                        const std::string& config_yaml, const std::string& pair_source);

}  // namespace rpr
