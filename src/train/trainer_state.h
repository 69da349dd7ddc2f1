#pragma once
// The trainer's entries of a training checkpoint (train/trainer.h lists the whole archive):
//   "trainer"  format (kTrainerFormat), step, epoch, batch (next batch of the epoch), the epoch's
//              loss sums, steps and seconds, best score and epoch, steps_per_epoch, world_size,
//              config_hash (FNV-1a of the resolved configuration)
//   "rng"      torch_cpu: the state of torch's default CPU generator
// A checkpoint whose format is not kTrainerFormat (a newer rpr's) is refused by name. Without
// "rng" a run cannot continue exactly (dropout and any torch-drawn randomness would differ):
// resuming refuses it unless forced, and then warns.

#include <torch/torch.h>

#include <cstdint>
#include <limits>
#include <string>

namespace rpr {

// The format version written in "trainer"/format; bump it when the entries change meaning.
inline constexpr int64_t kTrainerFormat = 1;

// Where the training loop stands, saved in every checkpoint.
struct TrainerState {
  int64_t step = 0;                                           // optimiser steps done
  int64_t epoch = 0;                                          // current epoch (0-based)
  int64_t batch = 0;                                          // next batch of the current epoch
  double epoch_loss = 0, epoch_loss_t = 0, epoch_loss_q = 0;  // sums over the epoch's steps
  int64_t epoch_steps = 0;
  double epoch_seconds = 0;
  double best_score = std::numeric_limits<double>::infinity();
  int64_t best_epoch = 0;
};

// What the run looked like when the checkpoint was written (checked on resume).
struct TrainerRunInfo {
  int64_t steps_per_epoch = 0;
  int64_t world_size = 1;
  std::string config_hash;  // config_hash() of the resolved configuration
};

// Writes the "trainer" entry into `checkpoint`.
void write_trainer_entry(torch::serialize::OutputArchive& checkpoint, const TrainerState& state,
                         const TrainerRunInfo& run);

// Reads the "trainer" entry. Throws InputError naming `file` when it is missing (a model
// checkpoint such as naive.pt), lacks a key, or has another format than kTrainerFormat.
TrainerState read_trainer_entry(torch::serialize::InputArchive& checkpoint, const std::string& file,
                                TrainerRunInfo* run);

// Writes the "rng" entry: torch's default CPU generator state.
void write_rng_entry(torch::serialize::OutputArchive& checkpoint);

// Restores torch's default CPU generator from the "rng" entry and returns true. When the entry
// is missing: throws InputError naming `file` (the resume would not be exact) unless
// `allow_missing`, in which case it logs a warning, leaves the generator as it is and returns
// false.
bool read_rng_entry(torch::serialize::InputArchive& checkpoint, const std::string& file,
                    bool allow_missing);

// FNV-1a hash of the configuration text, as 16 hex digits (stored in checkpoints).
std::string config_hash(const std::string& config_yaml);

}  // namespace rpr
