#include "train/train_setup.h"

#include <memory>

namespace rpr {

TrainJob make_train_job(const TrainConfig& setup, const TrainValidationPairs& split,
                        const std::vector<Frame>& frames, const std::string& run_dir,
                        const std::string& config_yaml, const std::string& pair_source) {
  TrainJob job;
  job.model = setup.model;
  job.loss = setup.loss;
  job.train = setup.train;
  job.loader = setup.loader;
  job.validation_every_epochs = setup.validation.every_epochs;
  job.run_dir = run_dir;
  job.config_yaml = config_yaml;
  job.train_pairs = std::make_shared<PairDataset>(split.train, frames, frames, setup.train_images,
                                                  setup.samples, pair_source);
  if (!split.validation.pairs.empty()) {
    PairDatasetOptions samples = setup.samples;
    samples.swap_probability = 0.0;
    samples.rotate_deg = 0.0;
    job.validation_pairs =
        std::make_shared<PairDataset>(split.validation, frames, frames, setup.validation_images,
                                      samples, pair_source + " (validation)");
  }
  return job;
}

}  // namespace rpr
