#include "train/run_status.h"

#include "model/checkpoint.h"
#include "train/trainer.h"
#include "train/trainer_state.h"
#include "util/error.h"
#include "util/files.h"

namespace rpr {

RunStatus run_status(const std::string& run_dir, const std::string& config_yaml, int epochs) {
  RunStatus status;
  const std::string last = join_path(run_dir, kLastCheckpointFile);
  if (!is_file(last)) return status;
  TrainerRunInfo run;
  TrainerState state;
  try {
    torch::serialize::InputArchive archive = open_archive(last);
    state = read_trainer_entry(archive, last, &run);
  } catch (const InputError& e) {
    status.state = RunState::kUnreadable;
    status.detail = e.what();
    return status;
  } catch (const c10::Error& e) {  // an entry of the wrong type
    status.state = RunState::kUnreadable;
    status.detail = str_cat(last, ": ", e.what_without_backtrace());
    return status;
  }
  status.step = state.step;
  status.epoch = state.epoch;
  const std::string hash = config_hash(config_yaml);
  if (run.config_hash != hash) {
    status.state = RunState::kOtherConfig;
    status.detail = str_cat(last, " was trained with configuration hash ", run.config_hash,
                            ", this one is ", hash);
  } else {
    status.state = state.epoch >= epochs ? RunState::kFinished : RunState::kUnfinished;
  }
  return status;
}

}  // namespace rpr
