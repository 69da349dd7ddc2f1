#pragma once
// Options of a training run (SPEC section 5, issue 4): the optimiser (Adam with weight decay),
// the learning-rate schedule, epochs, threads, checkpoints, logging, and which pairs train and
// which validate. Plain structs with defaults; check() throws ConfigError naming the field.
// No torch here: config/options_io reads these from YAML without the torch headers.

#include <cstdint>
#include <string>
#include <vector>

namespace rpr {

enum class LrSchedule {
  kConstant,  // "constant": lr throughout (after the warm-up)
  kStep,      // "step": lr * step_gamma^(floor(epoch / step_epochs))
  kCosine,    // "cosine": from lr down to lr * min_lr_factor over the run (half a cosine)
};
// "constant" / "step" / "cosine"; throws ConfigError naming the accepted values.
LrSchedule parse_lr_schedule(const std::string& text);
std::string to_string(LrSchedule schedule);

// The precision of the backbone's convolutions during training (BackboneImpl::set_compute_dtype);
// weights, gradients, Adam, the decoder, the loss, validation and evaluation stay float.
enum class TrainPrecision {
  kFloat32,   // "fp32": float throughout
  kBFloat16,  // "bf16": bfloat16 convolutions (CPU autocast); only on CPUs with bfloat16
              // instructions (util/cpu_features.h), elsewhere an error
  kAuto,      // "auto": bf16 where the CPU has bfloat16 instructions, else fp32
};
// "fp32" / "bf16" / "auto"; throws ConfigError naming the accepted values.
TrainPrecision parse_train_precision(const std::string& text);
std::string to_string(TrainPrecision precision);

// The memory order of the backbone's convolution weights and image batches during training.
enum class ChannelsLast {
  kOff,   // "false": NCHW (torch's default)
  kOn,    // "true": NHWC
  kAuto,  // "auto": NHWC where the CPU has AVX-512 (util/cpu_features.h), NCHW elsewhere
};
// "false" / "true" / "auto"; throws ConfigError naming the accepted values.
ChannelsLast parse_channels_last(const std::string& text);
std::string to_string(ChannelsLast setting);

struct TrainOptions {
  int epochs = 10;            // epochs to train, >= 1
  int steps_per_epoch = 0;    // optimiser steps per epoch; 0: one full pass over this rank's
                              // shard of the training pairs (each epoch draws a new order)
  double lr = 1e-4;           // Adam learning rate (peak, after warm-up), > 0
  double weight_decay = 0.0;  // Adam's L2 weight decay, >= 0
  double adam_beta1 = 0.9;    // Adam's first-moment decay, in [0, 1)
  double adam_beta2 = 0.999;  // Adam's second-moment decay, in [0, 1)
  LrSchedule schedule = LrSchedule::kConstant;  // see LrSchedule
  int warmup_steps = 0;                         // linear warm-up from lr / warmup_steps to lr, >= 0
  int step_epochs = 10;                         // step schedule: epochs between two decays, >= 1
  double step_gamma = 0.1;                      // step schedule: decay factor, in (0, 1]
  double min_lr_factor = 0.0;     // cosine schedule: final lr as a fraction of lr, in [0, 1]
  int threads = 0;                // torch intra-op threads; 0: all cores
  int blas_threads = 1;           // the BLAS library's own pool while training (OpenBLAS,
                                  // BLIS); 0: the library's default. 1 keeps its threads
                                  // from spinning against torch's (util/blas_threads.h)
  bool deterministic = false;     // one thread and one fixed order of work, so that a run and its
                                  // interrupted-and-resumed twin end with identical weights
  uint64_t seed = 0;              // the one seed: torch's generator, pair order, augmentation
  bool freeze_batchnorm = false;  // BatchNorm layers in eval mode (running statistics fixed,
                                  // affine parameters still trained): per-sample gradients do
                                  // not depend on the batch, e.g. for small batches or the
                                  // distributed-equivalence test
  // NHWC or NCHW (see ChannelsLast; use_channels_last() in trainer.h resolves it): the same
  // maths, in oneDNN's faster layout for the CPU. NHWC is 10-20% faster on AVX-512 CPUs and
  // slower on AVX2 ones (ResNet-18 at 224x224: docs/benchmarks.md).
  ChannelsLast channels_last = ChannelsLast::kAuto;
  bool init_from_naive = true;          // start the decoder's heads at the naive model's prediction
                                        // (the mean training label), so training starts at MASE ~1
  int checkpoint_every_steps = 0;       // also write last.pt every N steps; 0: only per epoch
  int checkpoint_every_epochs = 1;      // write last.pt every N epochs (and at the end), >= 1
  bool keep_epoch_checkpoints = false;  // also keep epoch_NNNN.pt of every epoch checkpoint
  int log_every = 10;                   // steps between rows of log_steps.csv and log lines, >= 1

  // The backbone's convolutions while training (see TrainPrecision).
  TrainPrecision precision = TrainPrecision::kFloat32;

  // Throws ConfigError naming the field ("lr must be > 0 (got 0)").
  void check() const;
  // Threads torch should use: 1 when deterministic, else threads (0: all cores).
  int resolved_threads() const;
};

// How the validation pairs are chosen from the training split.
enum class ValidationMode {
  kSequences,  // "sequences": held-out sequences of the train split are queries, the other
               // train frames anchors (like test pairs: the queries' trajectories are unseen)
  kFraction,   // "fraction": a random fraction of the mined pairs (frames are shared with
               // training, so it measures fitting rather than generalisation)
  kNone,       // "none": no validation (no best.pt, no MASE in the log)
};
// "sequences" / "fraction" / "none"; throws ConfigError naming the accepted values.
ValidationMode parse_validation_mode(const std::string& text);
std::string to_string(ValidationMode mode);

struct ValidationOptions {
  ValidationMode mode = ValidationMode::kSequences;  // see ValidationMode
  std::vector<std::string> sequences;  // sequences mode: the held-out sequence names (e.g.
                                       // "seq-10"); empty: the last `holdout` sequences
  int holdout = 1;                     // sequences mode with no names: how many, >= 1
  double fraction = 0.1;               // fraction mode: share of the pairs, in (0, 1)
  int max_pairs = 2000;                // validation pairs evaluated (a fixed random subset); 0: all
  int every_epochs = 1;                // validate every N epochs (and after the last), >= 1

  void check() const;  // throws ConfigError naming the field
};

// How batches draw scenes when a run trains on several (TrainConfig::scenes):
//   proportional: every training pair once per pass, so scenes appear as often as they have pairs;
//   balanced:     each scene's pairs are repeated (in a seeded order) up to the largest scene's
//                 count, so every scene appears equally often.
enum class SceneWeighting { kProportional, kBalanced };

// "proportional" / "balanced"; throws ConfigError naming the accepted values.
SceneWeighting parse_scene_weighting(const std::string& text);
std::string to_string(SceneWeighting weighting);

// Which mined pairs train: the overlap range, and an optional cap.
struct PairSelectionOptions {
  double min_overlap = 0.3;  // training (and validation) pairs have overlap >= this, in [0, 1]
  double max_overlap = 1.0;  // and <= this, in [min_overlap, 1]
  int max_pairs = 0;         // keep a fixed random subset of at most this many training
                             // pairs (per scene); 0: all
  SceneWeighting scene_weighting = SceneWeighting::kProportional;  // several scenes

  void check() const;  // throws ConfigError naming the field
};

}  // namespace rpr
