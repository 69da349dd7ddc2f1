#pragma once
// Fixtures of the training tests: a tiny synthetic scene (rendered once per test process) and a
// tiny training job on it (ResNet-18 of width 4 with the light stem at 32x24, a few steps), so
// every training test runs in seconds.

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/pair_file.h"
#include "data/pair_mining.h"
#include "model/checkpoint.h"
#include "model/model.h"
#include "synth/synth.h"
#include "test_util.h"
#include "train/train_data.h"
#include "train/trainer.h"

namespace rpr::test {

// 4 sequences x 12 frames at 64x48 (sequence 4 is the test split); written once into `dir`.
inline void write_tiny_scene(const std::string& dir, uint64_t seed = 1) {
  SynthOptions options;
  options.seed = seed;
  options.width = 64;
  options.height = 48;
  options.sequences = 4;
  options.frames_per_sequence = 12;
  options.test_sequences = {4};
  options.furniture = 4;
  options.small_objects = 3;
  options.posters = 3;
  options.texture_samples = 1;
  options.shadows = false;
  options.threads = 2;
  SynthOutputOptions output;
  output.out_dir = dir;
  write_synth_scene(options, output);
}

// A second tiny room (seed 2), for runs on several scenes (rendered on first use).
inline const std::string& tiny_second_scene_dir() {
  static TempDir dir;
  static const std::string root = [] {
    std::string path = dir.file("scene2");
    write_tiny_scene(path, 2);
    return path;
  }();
  return root;
}

// The scene directory of this test process (rendered on first use).
inline const std::string& tiny_scene_dir() {
  static TempDir dir;
  static const std::string root = [] {
    std::string path = dir.file("scene");
    write_tiny_scene(path);
    return path;
  }();
  return root;
}

struct TinyData {
  SplitFrames frames;
  TrainValidationPairs pairs;
};

// The train split of the tiny scene, its pairs at overlap >= 0.2, the last train sequence held
// out for validation.
inline TinyData tiny_data(const std::string& root) {
  DatasetOptions dataset;
  dataset.root = root;
  TinyData data;
  data.frames = read_split(dataset, "train");
  PairMiningOptions mining;
  mining.min_score = 0.2;
  mining.threads = 1;
  PairMiningStats stats;
  std::vector<PairRecord> records =
      mine_pairs(data.frames.frames, data.frames.frames, true, mining, &stats);
  const PairSet set =
      make_pair_set(dataset, data.frames, data.frames, mining, std::move(records), stats);
  PairSelectionOptions selection;
  selection.min_overlap = 0.2;
  ValidationOptions validation;
  validation.max_pairs = 24;
  data.pairs = split_train_validation(set, data.frames.frames, selection, validation, 7);
  return data;
}

inline ImageTransformOptions tiny_transform(bool train) {
  ImageTransformOptions t = train ? ImageTransformOptions::train() : ImageTransformOptions::eval();
  t.width = 32;
  t.height = 24;
  t.resize_mode = ResizeMode::kShorterSide;
  t.resize = 24;
  t.scale_min = 1.0;
  t.scale_max = 1.0;
  return t;
}

// A deterministic tiny job: `epochs` epochs of `steps` steps with `batch` pairs per process.
inline TrainJob tiny_job(const TinyData& data, const std::string& run_dir, int epochs, int steps,
                         int batch) {
  TrainJob job;
  job.model.siamese.backbone.width = 4;
  job.model.siamese.backbone.stem = StemType::kLight;
  job.model.siamese.descriptor_dim = 16;
  job.model.siamese.decoder_hidden = {32};
  job.train.epochs = epochs;
  job.train.steps_per_epoch = steps;
  job.train.lr = 1e-3;
  job.train.deterministic = true;
  job.train.seed = 3;
  job.train.log_every = 1;
  job.loader.batch_size = batch;
  job.loader.workers = 2;
  job.loader.prefetch = 2;
  PairDatasetOptions samples;
  samples.seed = 3;
  samples.swap_probability = 0.5;
  samples.cache = true;
  job.train_pairs = std::make_shared<PairDataset>(
      data.pairs.train, data.frames.frames, data.frames.frames, tiny_transform(true), samples);
  samples.swap_probability = 0.0;
  job.validation_pairs =
      std::make_shared<PairDataset>(data.pairs.validation, data.frames.frames, data.frames.frames,
                                    tiny_transform(false), samples);
  job.run_dir = run_dir;
  job.config_yaml = "tiny: test job\n";
  return job;
}

// Every parameter and buffer of a checkpoint's model, by name.
inline std::vector<std::pair<std::string, torch::Tensor>> checkpoint_tensors(
    const std::string& path) {
  Model model = load_model(path);
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& item : model.module()->named_parameters())
    out.emplace_back(item.key(), item.value());
  for (const auto& item : model.module()->named_buffers())
    out.emplace_back(item.key(), item.value());
  return out;
}

// Every parameter and buffer of two checkpoints' models equal, by name.
inline void expect_same_tensors(const std::string& a_path, const std::string& b_path) {
  const auto a = checkpoint_tensors(a_path);
  const auto b = checkpoint_tensors(b_path);
  ASSERT_EQ(a.size(), b.size()) << a_path << " vs " << b_path;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].first, b[i].first);
    EXPECT_TRUE(torch::equal(a[i].second, b[i].second)) << a[i].first << " differs in " << b_path;
  }
}

}  // namespace rpr::test
