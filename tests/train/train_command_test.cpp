// rpr train through the command line: configuration errors, resume with a changed configuration
// (refused unless --force, which lists the changes), pair files from another dataset or split,
// checkpoints of another architecture.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/commands.h"
#include "app/config.h"
#include "app/train_options_io.h"
#include "data/pair_file.h"
#include "train_test_util.h"
#include "util/error.h"
#include "util/files.h"

namespace rpr {
namespace {

using test::TempDir;

std::string tiny_config(const std::string& scene) {
  return "seed: 3\n"
         "threads: 1\n"
         "dataset:\n"
         "  format: 7scenes\n"
         "  root: " +
         scene +
         "\n"
         "train:\n"
         "  epochs: 1\n"
         "  steps_per_epoch: 3\n"
         "  lr: 0.001\n"
         "  min_overlap: 0.2\n"
         "  deterministic: true\n"
         "  log_every: 1\n"
         "validation:\n"
         "  max_pairs: 16\n"
         "images:\n"
         "  train: {width: 32, height: 24, resize: 24, scale_min: 1.0}\n"
         "  eval: {width: 32, height: 24, resize: 24}\n"
         "loader:\n"
         "  batch_size: 2\n"
         "  workers: 1\n"
         "model:\n"
         "  backbone: {width: 4, stem: light}\n"
         "  descriptor_dim: 16\n"
         "  decoder_hidden: [32]\n";
}

// Runs `rpr train args...`; returns the exit code and fills *err with what it printed to stderr.
int run_train(std::vector<std::string> args, std::string* err) {
  args.insert(args.begin(), "train");
  args.push_back("--quiet");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const int code = train_main(static_cast<int>(argv.size()), argv.data());
  testing::internal::GetCapturedStdout();
  *err = testing::internal::GetCapturedStderr();
  return code;
}

std::string config_error(const std::string& yaml) {
  try {
    Config config = Config::from_text(yaml, "test.yaml");
    read_train_config(config);
    config.check_keys();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(TrainConfig, ErrorsNameTheKey) {
  const std::string base = "dataset: {root: /data/x}\n";
  EXPECT_NE(config_error(base + "train: {epoch: 3}\n").find("unknown config key 'train.epoch'"),
            std::string::npos);
  EXPECT_NE(
      config_error(base + "train: {lr: fast}\n").find("key 'train.lr': expected a finite number"),
      std::string::npos)
      << config_error(base + "train: {lr: fast}\n");
  EXPECT_EQ(config_error(base + "train: {lr: -1}\n"), "train.lr must be > 0 (got -1)");
  EXPECT_NE(config_error(base + "train: {schedule: linear}\n").find("train.schedule must be"),
            std::string::npos);
  EXPECT_NE(config_error(base + "model: {backbone: {depth: 20}}\n").find("model.backbone.depth"),
            std::string::npos);
  EXPECT_NE(config_error(base + "train: {min_overlap: 1.5}\n").find("train.min_overlap"),
            std::string::npos);
  EXPECT_NE(config_error(base + "validation: {mode: random}\n").find("validation.mode"),
            std::string::npos);
  EXPECT_EQ(config_error(base), "");
}

TEST(TrainCommand, DryRunChecksTheConfigWithoutData) {
  TempDir dir;
  test::write_file(dir.file("bad.yaml"), "dataset: {root: /data/x}\ntrain: {epochs: 0}\n");
  std::string err;
  EXPECT_EQ(run_train({"--config", dir.file("bad.yaml"), "--dry-run"}, &err), 2);
  EXPECT_NE(err.find("train.epochs must be >= 1"), std::string::npos) << err;
  test::write_file(dir.file("good.yaml"), "dataset: {root: /data/x}\n");
  EXPECT_EQ(run_train({"--config", dir.file("good.yaml"), "--dry-run"}, &err), 0) << err;
  // One config for the whole pipeline (issue 11): the other commands' sections are accepted, a
  // misspelled key in any of them is not.
  const std::string pipeline =
      "dataset: {root: /data/x}\neval: {thresholds: [0.2, 0.4]}\nreloc: {k: 2}\n"
      "pairs: {anchor_split: test}\nsynth: {width: 64}\ngeneralize: {threshold: 0.2}\n";
  test::write_file(dir.file("pipeline.yaml"), pipeline);
  EXPECT_EQ(run_train({"--config", dir.file("pipeline.yaml"), "--dry-run"}, &err), 0) << err;
  test::write_file(dir.file("typo.yaml"), pipeline + "eval_: {naive: x}\n");
  EXPECT_EQ(run_train({"--config", dir.file("typo.yaml"), "--dry-run"}, &err), 2);
  EXPECT_NE(err.find("unknown config key 'eval_' (did you mean 'eval'?)"), std::string::npos)
      << err;
}

TEST(TrainConfig, EveryShippedTrainingConfigParses) {
  std::vector<std::string> names = {"quick"};
  for (const char* scene :
       {"chess", "fire", "heads", "office", "pumpkin", "redkitchen", "stairs"}) {
    names.push_back(std::string("7scenes_") + scene);
  }
  for (const char* scene :
       {"GreatCourt", "KingsCollege", "OldHospital", "ShopFacade", "StMarysChurch", "Street"}) {
    names.push_back(std::string("cambridge_") + scene);
  }
  for (const std::string& name : names) {
    const std::string path = test::source_dir() + "/configs/" + name + ".yaml";
    SCOPED_TRACE(path);
    ASSERT_TRUE(is_file(path));
    Config config = Config::load(path);
    const TrainConfig setup = read_train_config(config);
    EXPECT_NO_THROW(config.check_keys());
    if (name == "quick") {
      EXPECT_EQ(setup.model.siamese.backbone.width, 16);
      EXPECT_TRUE(setup.samples.cache);
      continue;
    }
    // Paper-like: ResNet-18 at 224x224 from ImageNet weights, 256-d descriptors.
    EXPECT_EQ(setup.model.siamese.backbone.depth, 18);
    EXPECT_EQ(setup.model.siamese.backbone.width, 64);
    EXPECT_EQ(setup.model.siamese.descriptor_dim, 256);
    EXPECT_EQ(setup.train_images.width, 224);
    EXPECT_FALSE(setup.model.pretrained.empty());
    EXPECT_EQ(setup.dataset.format, name.rfind("7scenes", 0) == 0 ? DatasetFormat::kSevenScenes
                                                                  : DatasetFormat::kCambridge);
  }
}

class TrainCommandRun : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = dir_.file("tiny.yaml");
    test::write_file(config_, tiny_config(test::tiny_scene_dir()));
    run_ = dir_.file("run");
  }
  TempDir dir_;
  std::string config_;
  std::string run_;
};

TEST_F(TrainCommandRun, ResumeWithAChangedConfigNeedsForceWhichSaysWhatChanged) {
  std::string err;
  ASSERT_EQ(run_train({"--config", config_, "--out", run_, "--stop-after", "1"}, &err), 0) << err;
  ASSERT_TRUE(is_file(run_ + "/checkpoints/last.pt"));
  ASSERT_TRUE(is_file(run_ + "/naive.pt"));
  ASSERT_TRUE(is_file(run_ + "/config.yaml"));
  ASSERT_TRUE(is_file(run_ + "/pairs_train_train.npy"));

  EXPECT_EQ(run_train({"--resume", run_, "--set", "train.lr=0.01"}, &err), 2);
  EXPECT_NE(err.find("train.lr: 0.001 -> 0.01"), std::string::npos) << err;
  EXPECT_NE(err.find("--force"), std::string::npos) << err;

  EXPECT_EQ(run_train({"--resume", run_, "--set", "train.lr=0.01", "--force"}, &err), 0) << err;
  EXPECT_NE(err.find("train.lr: 0.001 -> 0.01"), std::string::npos) << err;
  Config reread = Config::load(run_ + "/config.yaml");
  EXPECT_DOUBLE_EQ(read_train_config(reread).train.lr, 0.01);
  // The unchanged configuration resumes without --force (a finished run: nothing left to do).
  EXPECT_EQ(run_train({"--resume", run_}, &err), 0) << err;
}

TEST_F(TrainCommandRun, ACheckpointOfAnotherArchitectureIsRefusedWithTheKeys) {
  std::string err;
  ASSERT_EQ(run_train({"--config", config_, "--out", run_, "--stop-after", "1"}, &err), 0) << err;
  EXPECT_EQ(run_train({"--resume", run_, "--set", "model.backbone.width=8", "--force"}, &err), 1);
  EXPECT_NE(err.find("checkpoint of another architecture"), std::string::npos) << err;
  EXPECT_NE(err.find("backbone.conv1.weight"), std::string::npos) << err;
}

TEST_F(TrainCommandRun, APairFileFromAnotherDatasetOrSplitIsRefused) {
  PairSet other;
  other.info.scene = "elsewhere";
  other.info.anchor_split = other.info.query_split = "train";
  other.info.anchor_names = other.info.query_names = {"seq-01/frame-000000", "seq-09/frame-000001"};
  PairRecord record;
  record.anchor = 0;
  record.query = 1;
  record.score = 0.5f;
  other.pairs = {record};
  write_pair_set(dir_.file("other.npy"), other);
  std::string err;
  EXPECT_EQ(run_train({"--config", config_, "--out", run_, "--set",
                       "train.pairs=" + dir_.file("other.npy")},
                      &err),
            1);
  EXPECT_NE(err.find("pair file from another dataset or split"), std::string::npos) << err;
  EXPECT_NE(err.find("other.npy"), std::string::npos) << err;

  other.info.query_split = "test";
  write_pair_set(dir_.file("cross.npy"), other);
  EXPECT_EQ(run_train({"--config", config_, "--out", run_, "--set",
                       "train.pairs=" + dir_.file("cross.npy")},
                      &err),
            1);
  EXPECT_NE(err.find("within one split"), std::string::npos) << err;
}

}  // namespace
}  // namespace rpr
