#pragma once
// The trainer's job made of what `rpr train` reads (train/train_config.h).

#include <string>
#include <vector>

#include "data/dataset.h"
#include "train/train_config.h"
#include "train/train_data.h"
#include "train/trainer.h"

namespace rpr {

// The trainer's job for `setup` on the divided pairs of the train split `frames`: model, loss,
// optimiser and loader settings, the training pairs with the training transform, the validation
// pairs (if any) with the evaluation transform and no pair swap. `pair_source` names the pairs
// in messages. The caller sets the distributed options.
TrainJob make_train_job(const TrainConfig& setup, const TrainValidationPairs& split,
                        const std::vector<Frame>& frames, const std::string& run_dir,
                        const std::string& config_yaml, const std::string& pair_source);

}  // namespace rpr
