#pragma once
// The learning-rate schedule of a training run (TrainOptions: schedule, warm-up).
//
// lr(step, epoch) = train.lr * factor * warm-up, where factor is 1 (constant),
// step_gamma^floor(epoch / step_epochs) (step), or, for cosine,
// min_lr_factor + (1 - min_lr_factor) * (1 + cos(pi * p)) / 2 with
// p = clamp((step - warmup_steps) / max(1, total_steps - warmup_steps), 0, 1); the warm-up
// multiplies by (step + 1) / warmup_steps during the first warmup_steps steps.

#include <cstdint>

#include "train/train_options.h"

namespace rpr {

// The learning rate of step `step` (0-based) in epoch `epoch` (0-based) of a run of
// `total_steps` steps (TrainOptions schedule and warm-up).
double scheduled_lr(const TrainOptions& options, int64_t step, int epoch, int64_t total_steps);

}  // namespace rpr
