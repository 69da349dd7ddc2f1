#pragma once
// Reads the model, loss and training option structs from a Config (the torch side of
// config/options_io.h; built only with RPR_WITH_TORCH). Range errors name the full key path
// ("train.lr must be > 0 (got 0)").

#include <string>

#include "config/config.h"
#include "data/image.h"
#include "data/pair_loader.h"
#include "data/pair_mining.h"
#include "model/loss.h"
#include "model/model.h"
#include "train/train_data.h"
#include "train/train_options.h"
#include "train/trainer.h"

namespace rpr {

// model.{type, backbone.depth, backbone.width, backbone.stem, descriptor_dim, pool_grid,
// decoder_hidden, pretrained}.
ModelOptions read_model_options(Config& config);

// loss.{form, init_alpha, init_beta}.
LossOptions read_loss_options(Config& config);

// train.{epochs, steps_per_epoch, lr, weight_decay, adam_beta1, adam_beta2, schedule,
// warmup_steps, step_epochs, step_gamma, min_lr_factor, deterministic, freeze_batchnorm,
// channels_last, precision, init_from_naive, checkpoint_every_steps, checkpoint_every_epochs,
// keep_epoch_checkpoints, log_every} and the top-level seed and threads.
TrainOptions read_train_options(Config& config);

// validation.{mode, sequences, holdout, fraction, max_pairs, every_epochs}.
ValidationOptions read_validation_options(Config& config);

// train.{min_overlap, max_overlap, max_pairs, scene_weighting}.
PairSelectionOptions read_pair_selection_options(Config& config);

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
// With several scenes (datasets), scenes holds each and dataset / mining the first's; both
// dataset and datasets set is a ConfigError, unless dataset_overrides_list (rpr eval, reloc,
// score: a run trained on a list is evaluated on the scene given by dataset.*, the list is
// then not read).
TrainConfig read_train_config(Config& config, bool dataset_overrides_list = false);
// Everything read_train_config reads except the dataset section (left at its defaults with
// `format`, which picks the overlap defaults): for commands whose scenes come from elsewhere.
TrainConfig read_train_settings(Config& config, DatasetFormat format);

// The trainer's job for `setup` on the divided pairs of the train split `frames`: model, loss,
// optimiser and loader settings, the training pairs with the training transform, the validation
// pairs (if any) with the evaluation transform and no pair swap. `pair_source` names the pairs
// in messages. The caller sets the distributed options.
TrainJob make_train_job(const TrainConfig& setup, const TrainValidationPairs& split,
                        const std::vector<Frame>& frames, const std::string& run_dir,
                        const std::string& config_yaml, const std::string& pair_source);

}  // namespace rpr
