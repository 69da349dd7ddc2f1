#pragma once
// Shared steps of rpr eval, reloc and generalize: loading a checkpoint checked against the
// config, finding (or fitting) the naive model, the training pairs the way rpr train chooses
// them, frames without images, and progress display for the evaluation drivers.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config/config.h"
#include "config/train_options_io.h"
#include "data/dataset.h"
#include "inference/driver_support.h"  // load_checked_model, progress bars, warning logs
#include "inference/evaluate.h"
#include "model/model.h"

namespace rpr {

// The training pairs of the train split as rpr train selects them (train.pairs or mined with
// the overlap settings, cut to train.min/max_overlap, validation held out).
PairSet training_pairs(const TrainConfig& setup, const SplitFrames& train, bool progress);

// The evaluation pairs: options.pairs (checked against the splits: train anchors, test
// queries) or mined test x train with score >= the lowest threshold (written to
// out_dir/pairs_train_test.npy). *source says which, for the report.
PairSet evaluation_pairs(const TrainConfig& setup, const EvalRunOptions& options,
                         const SplitFrames& train, const SplitFrames& test, bool progress,
                         const std::string& out_dir, std::string* source);

// What makes two evaluations comparable (rpr compare): protocol/protocol_record.h's object of
// the config's dataset, overlap settings (with the depth-overlap settings for method depth),
// the sweep's thresholds and MASE reference.
nlohmann::json protocol_json(const std::string& kind, const TrainConfig& setup,
                             const SplitFrames& train, const SplitFrames& test,
                             const SweepOptions& sweep);

// The names of the scenes a run directory's config.yaml trains on (its dataset, or each of its
// datasets); empty when the directory has no config rpr train can read.
std::vector<std::string> run_scenes(const std::string& run_dir);

// The naive model: `explicit_path` when set; else, when the evaluated scene is one the
// checkpoint's run was trained on, the run's naive model of that scene (naive_<scene>.pt of a
// run on several scenes, else naive.pt; beside the checkpoint or one level up, as rpr train
// writes checkpoints/best.pt); else fit on the evaluated scene's own training pairs (MASE 1 by
// construction). *source says which, for the report.
Model resolve_naive(const std::string& explicit_path, const std::string& checkpoint,
                    const TrainConfig& setup, const SplitFrames& train, bool progress,
                    std::string* source);

// The frames of a split that have an image on disk. Frames without one: an InputError listing
// them, unless `skip`, in which case they are left out and their names appended to *missing
// ("<split> <name>").
std::vector<Frame> frames_with_images(const SplitFrames& split, bool skip,
                                      std::vector<std::string>* missing);

}  // namespace rpr
