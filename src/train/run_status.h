#pragma once
// What a training run directory holds, for commands that train a model only when no finished run
// of the same configuration is there (rpr generalize's rows): its checkpoints/last.pt read back
// (train/trainer_state.h) and compared with the configuration about to be trained.

#include <cstdint>
#include <string>

namespace rpr {

enum class RunState {
  kEmpty,        // no checkpoints/last.pt: train
  kFinished,     // same configuration hash, every epoch done: reuse the model
  kUnfinished,   // same configuration hash, stopped before the last epoch (interrupted): resume
  kOtherConfig,  // trained with another configuration (hash differs): train again
  kUnreadable,   // not a training checkpoint this rpr reads (torn, other format): train again
};

struct RunStatus {
  RunState state = RunState::kEmpty;
  int64_t step = 0;    // steps done (kFinished, kUnfinished, kOtherConfig)
  int64_t epoch = 0;   // epochs done (ditto)
  std::string detail;  // why (kOtherConfig: both hashes; kUnreadable: the reader's error)
};

// The state of `run_dir` for a run of `config_yaml` (the resolved configuration whose
// config_hash() checkpoints store) over `epochs` epochs.
RunStatus run_status(const std::string& run_dir, const std::string& config_yaml, int epochs);

}  // namespace rpr
