#pragma once
// Reads the model, loss and training option structs from a Config (the training side of
// config/options_io.h; built only with RPR_WITH_TORCH, but without the torch headers). Range
// errors name the full key path ("train.lr must be > 0 (got 0)").

#include <string>

#include "config/config.h"
#include "data/dataset.h"
#include "model/model_options.h"
#include "train/train_config.h"  // TrainConfig, SceneSetup
#include "train/train_data.h"
#include "train/train_options.h"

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

// With several scenes (datasets), scenes holds each and dataset / mining the first's; both
// dataset and datasets set is a ConfigError, unless dataset_overrides_list (rpr eval, reloc,
// score: a run trained on a list is evaluated on the scene given by dataset.*, the list is
// then not read).
TrainConfig read_train_config(Config& config, bool dataset_overrides_list = false);
// Everything read_train_config reads except the dataset section (left at its defaults with
// `format`, which picks the overlap defaults): for commands whose scenes come from elsewhere.
TrainConfig read_train_settings(Config& config, DatasetFormat format);

}  // namespace rpr
