#pragma once
// The trainer (SPEC section 5, issue 4): Adam on the Siamese model and the learned-weight loss,
// over a PairLoader, with validation against the naive model, checkpoints, exact resume and
// distributed data-parallel training.
//
// Run directory (only rank 0 writes; every file is written atomically, temp + rename, except the
// CSV logs, which are appended row by row and cut back to the checkpoint on resume):
//   config.yaml          the resolved configuration (TrainJob::config_yaml)
//   log_steps.csv        step,epoch,loss,loss_t,loss_q,alpha,beta,lr,pairs_per_s (means over
//                        the log_every steps up to `step`)
//   log_epochs.csv       epoch,step,loss,loss_t,loss_q,alpha,beta,lr,val_pairs,val_median_t_m,
//                        val_median_r_deg,val_mase_t,val_mase_r,val_mase_t_l2,val_mase_r_l2,
//                        seconds (val_* empty when the epoch did not validate; MASE is L1
//                        unless marked l2, relative to the naive model on the same pairs)
//   naive.pt             the naive model fit on the training labels (model/model.h checkpoint)
//   checkpoints/last.pt  the latest checkpoint (every checkpoint_every_epochs epochs, every
//                        checkpoint_every_steps steps, at the end and when stopped)
//   checkpoints/best.pt  the checkpoint of the epoch with the lowest validation score
//                        (mean of the L1 translation and rotation MASE)
//   checkpoints/epoch_NNNN.pt  with keep_epoch_checkpoints
// A checkpoint is a torch archive that load_model() (model/model.h) reads as a model, with the
// trainer's entries beside the model's: "loss" (alpha, beta), "optimizer" (Adam's state),
// "trainer" (format version, step, epoch, next batch of the epoch, epoch sums, best score, config
// hash) and "rng" (torch's CPU generator state); train/trainer_state.h reads and writes them. A
// checkpoint of another format is refused; one without "rng" is refused by --resume (it cannot
// continue exactly) unless --force, which warns. The pair order and the augmentation derive from
// (seed, epoch, pair index) alone, so the loader position (epoch, batch) restores them.
//
// Exact resume: with TrainOptions::deterministic (one thread), a run interrupted at any step and
// resumed ends with bit-identical weights to an uninterrupted run.
//
// Distributed: with DistributedOptions::world_size > 1 each process trains on its shard of every
// epoch's pairs (LoaderOptions rank/world_size) with loader.batch_size pairs per step, so the
// effective batch is world_size * batch_size; parameters and buffers start from rank 0's, the
// gradients (and the logged losses) are averaged over the ranks after every backward pass in one
// flat buffer. BatchNorm statistics are per rank (as in PyTorch DDP without SyncBatchNorm);
// freeze_batchnorm removes that difference. Every rank reads the checkpoint to resume (a shared
// run directory).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "data/pair_loader.h"
#include "model/loss.h"
#include "model/model.h"
#include "train/compute_policy.h"  // the CPU compute policy (precision, channels-last)
#include "train/distributed.h"
#include "train/lr_schedule.h"  // scheduled_lr
#include "train/train_data.h"
#include "train/train_options.h"
#include "train/trainer_state.h"  // the checkpoint's trainer entries, config_hash

namespace rpr {

struct TrainJob {
  ModelOptions model;    // the Siamese model to train
  LossOptions loss;      // its loss
  TrainOptions train;    // optimiser, schedule, checkpoints, ...
  LoaderOptions loader;  // batch_size per process, workers, ... (rank and world_size
                         // are set from `distributed`)
  std::shared_ptr<const PairDataset> train_pairs;       // training samples (train transform)
  std::shared_ptr<const PairDataset> validation_pairs;  // validation samples (eval transform);
                                                        // null or empty: no validation
  int validation_every_epochs = 1;  // validate every N epochs and after the last
  // Several scenes (combine_scenes): where each scene's pairs are. Empty: one scene. With
  // scenes, each scene gets its own naive model (naive_<scene>.pt) and validation is reported
  // per scene too (log_validation_scenes.csv, each against its scene's naive model).
  std::vector<SceneRange> scenes;
  // The naive model is fit on the first own_train_pairs training pairs, each pair once (not
  // the balanced or cross-sequence repeats after them); 0: on every training pair.
  size_t own_train_pairs = 0;
  std::string run_dir;             // the run directory (created)
  std::string config_yaml;         // the resolved configuration, written as config.yaml; its
                                   // hash is stored in checkpoints
  DistributedOptions distributed;  // single process by default
};

// Run-time controls that are not part of the configuration.
struct TrainControl {
  bool resume = false;           // continue from <run_dir>/checkpoints/last.pt
  bool force = false;            // resume even though the configuration's hash differs
  int64_t stop_after_steps = 0;  // stop (writing last.pt) once this many steps are done, as if
                                 // interrupted; 0: train to the end
  const std::atomic<bool>* stop_requested = nullptr;  // when set (e.g. by SIGINT): write last.pt
                                                      // after the current step and stop
  bool progress = true;                               // progress bar and log lines (rank 0)
  struct StepInfo {
    int64_t step = 0;  // steps done
    int epoch = 0;     // 0-based epoch of the step
    double loss = 0;   // the step's loss (averaged over the ranks)
  };
  std::function<void(const StepInfo&)> on_step;  // after every optimiser step (tests, tools)
};

// The validation result of one epoch.
struct ValidationResult {
  size_t pairs = 0;
  double median_t = 0;  // metres
  double median_r = 0;  // degrees
  double mase_t = 0;    // L1 MASE of the translation vs the naive model
  double mase_r = 0;    // L1 MASE of the rotation (Euler angles) vs the naive model
  double mase_t_l2 = 0;
  double mase_r_l2 = 0;
  double score() const { return 0.5 * (mase_t + mase_r); }  // best.pt picks the lowest
  struct Scene {
    std::string name;
    size_t pairs = 0;
    double median_t = 0, median_r = 0, mase_t = 0, mase_r = 0;  // vs the scene's naive model
  };
  std::vector<Scene> scenes;  // several scenes: each one's validation pairs
};

struct EpochRecord {
  int epoch = 0;                            // 1-based
  int64_t step = 0;                         // steps done at its end
  double loss = 0, loss_t = 0, loss_q = 0;  // means over the epoch's steps
  double alpha = 0, beta = 0, lr = 0;       // at its end
  bool validated = false;
  ValidationResult validation;
  double seconds = 0;  // training time of the epoch
};

struct TrainSummary {
  bool finished = false;            // false when stopped early (stop_after_steps, stop_requested)
  int64_t steps = 0;                // steps done in total (including before a resume)
  int64_t resumed_from = -1;        // the step resumed from; -1: a fresh run
  std::vector<EpochRecord> epochs;  // the epochs completed by this call
  double best_score = 0;            // lowest validation score so far (+inf without validation)
  double seconds = 0;               // wall time of this call
  double pairs_per_second = 0;      // training pairs per second over this call (all ranks)
  std::string last_checkpoint;      // paths (rank 0)
  std::string best_checkpoint;      // empty when no validation ran
};

// Trains as the job says. Throws ConfigError for inconsistent options, InputError for a run
// directory that already holds a run (without resume), a missing or mismatched checkpoint, a
// changed configuration on resume (without force), an unwritable run directory, or a non-finite
// loss (the message names the step and the last good checkpoint, which is left as it was), and
// DistributedError when another rank fails.
TrainSummary train(const TrainJob& job, const TrainControl& control = {});

// The run directory's file names.
inline constexpr const char* kRunConfigFile = "config.yaml";
inline constexpr const char* kStepLogFile = "log_steps.csv";
inline constexpr const char* kEpochLogFile = "log_epochs.csv";
inline constexpr const char* kSceneLogFile = "log_validation_scenes.csv";  // several scenes
// "naive_<scene>.pt": a scene's own naive model in a run trained on several scenes.
std::string scene_naive_file(const std::string& scene);
inline constexpr const char* kNaiveCheckpointFile = "naive.pt";
inline constexpr const char* kLastCheckpointFile = "checkpoints/last.pt";
inline constexpr const char* kBestCheckpointFile = "checkpoints/best.pt";

}  // namespace rpr
