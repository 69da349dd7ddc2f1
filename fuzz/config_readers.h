#pragma once
// Runs every torch-free option reader of config/options_io.h on a Config, each on its own (a
// ConfigError in one section does not hide the others), then the key check (check_keys) and both
// resolved views, as the commands do.

#include "config/config.h"
#include "config/options_io.h"
#include "fuzz_util.h"

namespace rpr::fuzz {

inline void read_every_section(Config& config) {
  DatasetFormat format = DatasetFormat::kSevenScenes;
  expect_clear_errors([&] { format = read_dataset_options(config).format; });
  expect_clear_errors([&] { read_threads(config, 1); });
  expect_clear_errors([&] { read_overlap_options(config, format); });
  expect_clear_errors([&] { read_pair_mining_options(config, format); });
  expect_clear_errors([&] {
    read_image_transform_options(config, "images.train", ImageTransformOptions::train());
  });
  expect_clear_errors(
      [&] { read_image_transform_options(config, "images.eval", ImageTransformOptions::eval()); });
  expect_clear_errors([&] {
    LoaderOptions loader;
    PairDatasetOptions dataset;
    read_loader_options(config, &loader, &dataset);
  });
  expect_clear_errors([&] { read_synth_options(config); });
  expect_clear_errors([&] { read_sweep_options(config); });
  expect_clear_errors([&] { read_inference_options(config); });
  expect_clear_errors([&] { read_eval_run_options(config); });
  expect_clear_errors([&] { read_reloc_run_options(config, format); });
  expect_clear_errors([&] {
    GeneralizeOptions options = read_generalize_options(config);
    read_generalize_checkpoints(config, options.train_scenes, &options);
  });
  expect_clear_errors([&] { config.check_keys(); });
  expect_clear_errors([&] { config.resolved_yaml(); });
  expect_clear_errors([&] { config.resolved_values(); });
}

}  // namespace rpr::fuzz
