#include "train/trainer_state.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <mutex>

#include "util/error.h"

namespace rpr {

void write_trainer_entry(torch::serialize::OutputArchive& checkpoint, const TrainerState& state,
                         const TrainerRunInfo& run) {
  torch::serialize::OutputArchive trainer;
  trainer.write("format", c10::IValue(kTrainerFormat));
  trainer.write("step", c10::IValue(state.step));
  trainer.write("epoch", c10::IValue(state.epoch));
  trainer.write("batch", c10::IValue(state.batch));
  trainer.write("epoch_loss", c10::IValue(state.epoch_loss));
  trainer.write("epoch_loss_t", c10::IValue(state.epoch_loss_t));
  trainer.write("epoch_loss_q", c10::IValue(state.epoch_loss_q));
  trainer.write("epoch_steps", c10::IValue(state.epoch_steps));
  trainer.write("epoch_seconds", c10::IValue(state.epoch_seconds));
  trainer.write("best_score", c10::IValue(state.best_score));
  trainer.write("best_epoch", c10::IValue(state.best_epoch));
  trainer.write("steps_per_epoch", c10::IValue(run.steps_per_epoch));
  trainer.write("world_size", c10::IValue(run.world_size));
  trainer.write("config_hash", c10::IValue(run.config_hash));
  checkpoint.write("trainer", trainer);
}

TrainerState read_trainer_entry(torch::serialize::InputArchive& checkpoint, const std::string& file,
                                TrainerRunInfo* run) {
  torch::serialize::InputArchive trainer;
  if (!checkpoint.try_read("trainer", trainer)) {
    throw InputError(str_cat(file,
                             ": not a training checkpoint (no 'trainer' entry; a model "
                             "checkpoint such as naive.pt cannot be resumed)"));
  }
  auto read = [&](const char* key) {
    c10::IValue value;
    if (!trainer.try_read(key, value)) {
      throw InputError(str_cat(file, ": training checkpoint lacks '", key, "'"));
    }
    return value;
  };
  const c10::IValue format = read("format");
  if (!format.isInt() || format.toInt() != kTrainerFormat) {
    throw InputError(str_cat(
        file, ": training checkpoint format ",
        format.isInt() ? std::to_string(format.toInt()) : std::string("of an unknown type"),
        ", this rpr reads format ", kTrainerFormat,
        " (a checkpoint of another rpr version; train again or use the rpr that wrote it)"));
  }
  run->config_hash = read("config_hash").toStringRef();
  run->world_size = read("world_size").toInt();
  run->steps_per_epoch = read("steps_per_epoch").toInt();
  TrainerState state;
  state.step = read("step").toInt();
  state.epoch = read("epoch").toInt();
  state.batch = read("batch").toInt();
  state.epoch_loss = read("epoch_loss").toDouble();
  state.epoch_loss_t = read("epoch_loss_t").toDouble();
  state.epoch_loss_q = read("epoch_loss_q").toDouble();
  state.epoch_steps = read("epoch_steps").toInt();
  state.epoch_seconds = read("epoch_seconds").toDouble();
  state.best_score = read("best_score").toDouble();
  state.best_epoch = read("best_epoch").toInt();
  return state;
}

void write_rng_entry(torch::serialize::OutputArchive& checkpoint) {
  torch::serialize::OutputArchive rng;
  {
    at::Generator generator = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(generator.mutex());
    rng.write("torch_cpu", generator.get_state(), /*is_buffer=*/true);
  }
  checkpoint.write("rng", rng);
}

bool read_rng_entry(torch::serialize::InputArchive& checkpoint, const std::string& file,
                    bool allow_missing) {
  torch::serialize::InputArchive rng;
  torch::Tensor generator_state;
  if (checkpoint.try_read("rng", rng) && rng.try_read("torch_cpu", generator_state, true)) {
    at::Generator generator = at::detail::getDefaultCPUGenerator();
    std::lock_guard<std::mutex> lock(generator.mutex());
    generator.set_state(generator_state);
    return true;
  }
  if (!allow_missing) {
    throw InputError(str_cat(file,
                             ": training checkpoint lacks the random generator state ('rng'), "
                             "so the run cannot continue exactly; --force continues anyway"));
  }
  spdlog::warn("{}: no random generator state ('rng'); the run continues, not exactly", file);
  return false;
}

std::string config_hash(const std::string& config_yaml) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : config_yaml) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof(buffer), "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

}  // namespace rpr
