#pragma once
// What `rpr train` trains, as plain option structs without libtorch: read from YAML by
// config/train_options_io.h, built in code by commands whose scenes come from elsewhere (such as
// rpr generalize). train/train_setup.h makes the trainer's job of them.

#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/image.h"
#include "data/pair_loader.h"
#include "data/pair_mining.h"
#include "model/model_options.h"
#include "train/train_data.h"
#include "train/train_options.h"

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

}  // namespace rpr
