// rpr train through the command line: configuration errors, resume with a changed configuration
// (refused unless --force, which lists the changes), pair files from another dataset or split,
// checkpoints of another architecture.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "config/config.h"
#include "config/train_options_io.h"
#include "data/pair_file.h"
#include "synth/synth.h"
#include "synth/synth_corpus.h"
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
  argv.reserve(args.size());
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
  // The keys of experiments that were removed (docs/keys_audit.md) are unknown keys now.
  for (const char* removed :
       {"model: {decoder_activation: relu}", "model: {correlation_flow: false}",
        "train: {cross_sequence_weight: 1}", "loader: {mirror_probability: 0}",
        "eval: {both_orders: false}"}) {
    const std::string key = std::string(removed).substr(0, std::string(removed).find(':')) + "." +
                            std::string(removed).substr(std::string(removed).find('{') + 1,
                                                        std::string(removed).rfind(':') -
                                                            std::string(removed).find('{') - 1);
    EXPECT_NE(config_error(base + removed + "\n").find("unknown config key '" + key + "'"),
              std::string::npos)
        << removed << ": " << config_error(base + removed + "\n");
  }
  EXPECT_EQ(config_error(base + "train: {channels_last: yes}\n"),
            "train.channels_last must be 'true', 'false' or 'auto' (got 'yes')");
  for (const char* value : {"true", "false", "auto"}) {
    Config config =
        Config::from_text(base + "train: {channels_last: " + value + "}\n", "test.yaml");
    EXPECT_EQ(to_string(read_train_config(config).train.channels_last), value);
  }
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

// ---- several scenes (issue 10) ---------------------------------------------------------------

// tiny_config with the scenes under datasets (names a and b).
std::string two_scene_config(const std::string& a, const std::string& b) {
  std::string text = tiny_config(a);
  const std::string single = "dataset:\n  format: 7scenes\n  root: " + a + "\n";
  const size_t at = text.find(single);
  text.replace(at, single.size(),
               "datasets:\n  - {format: 7scenes, root: " + a +
                   ", name: a}\n"
                   "  - {format: 7scenes, root: " +
                   b + ", name: b, overlap: {far: 2.5}}\n");
  return text;
}

TEST_F(TrainCommandRun, SeveralScenesPerSceneNaiveModelsValidationAndExactResume) {
  const std::string& a = test::tiny_scene_dir();
  const std::string& b = test::tiny_second_scene_dir();
  const std::string config = dir_.file("two.yaml");
  std::string text = two_scene_config(a, b);
  text.replace(text.find("train:\n"), 7, "train:\n  scene_weighting: balanced\n");
  test::write_file(config, text);
  std::string err;
  const std::string full = dir_.file("full");
  ASSERT_EQ(run_train({"--config", config, "--out", full, "--set", "train.epochs=2"}, &err), 0)
      << err;
  for (const char* file : {"naive.pt", "naive_a.pt", "naive_b.pt", "pairs_train_train_a.npy",
                           "pairs_train_train_b.npy", "log_validation_scenes.csv"}) {
    EXPECT_TRUE(is_file(join_path(full, file))) << file;
  }
  // The per-scene overlap section reached scene b's mining, not a's.
  EXPECT_EQ(read_pair_set(join_path(full, "pairs_train_train_b.npy")).info.overlap.frustum.far,
            2.5);
  EXPECT_EQ(read_pair_set(join_path(full, "pairs_train_train_a.npy")).info.overlap.frustum.far,
            3.0);
  // Validation per scene: one row per scene and validated epoch.
  const std::string scenes = read_file(join_path(full, "log_validation_scenes.csv"));
  EXPECT_EQ(scenes.rfind("epoch,step,scene,pairs,median_t,median_r,mase_t,mase_r\n", 0), 0u);
  EXPECT_NE(scenes.find(",a,"), std::string::npos) << scenes;
  EXPECT_NE(scenes.find(",b,"), std::string::npos) << scenes;
  EXPECT_EQ(std::count(scenes.begin(), scenes.end(), '\n'), 1 + 2 * 2) << scenes;

  // Each scene's naive model is the one a run on that scene alone fits.
  for (const auto& [name, root] : {std::pair<std::string, std::string>{"a", a}, {"b", b}}) {
    const std::string single = dir_.file("single_" + name);
    std::string one = tiny_config(root);
    if (name == "b") one += "overlap:\n  far: 2.5\n";
    test::write_file(dir_.file(name + ".yaml"), one);
    ASSERT_EQ(
        run_train({"--config", dir_.file(name + ".yaml"), "--out", single, "--stop-after", "1"},
                  &err),
        0)
        << err;
    test::expect_same_tensors(join_path(full, "naive_" + name + ".pt"),
                              join_path(single, "naive.pt"));
  }

  // Interrupted after 4 of 6 steps and resumed: the same weights as the uninterrupted run.
  const std::string twin = dir_.file("twin");
  ASSERT_EQ(
      run_train({"--config", config, "--out", twin, "--set", "train.epochs=2", "--stop-after", "4"},
                &err),
      0)
      << err;
  ASSERT_EQ(run_train({"--resume", twin}, &err), 0) << err;
  test::expect_same_tensors(join_path(full, "checkpoints/last.pt"),
                            join_path(twin, "checkpoints/last.pt"));
  EXPECT_EQ(read_file(join_path(full, "log_validation_scenes.csv")),
            read_file(join_path(twin, "log_validation_scenes.csv")));
}

TEST(TrainConfig, SeveralScenesBadInput) {
  // An entry that fails to read names its index and key.
  EXPECT_NE(config_error("datasets:\n  - {root: /x}\n  - {format: 7scenes}\n")
                .find("datasets.1.root must be set"),
            std::string::npos)
      << config_error("datasets:\n  - {root: /x}\n  - {format: 7scenes}\n");
  EXPECT_NE(config_error("datasets:\n  - {root: /x}\n  - {root: /y, rot: 1}\n")
                .find("unknown config key 'datasets.1.rot' (did you mean 'datasets.1.root'?)"),
            std::string::npos)
      << config_error("datasets:\n  - {root: /x}\n  - {root: /y, rot: 1}\n");
  EXPECT_NE(
      config_error("datasets:\n  - {root: /x, overlap: {far: -1}}\n").find("datasets.0.overlap"),
      std::string::npos);
  // Two scenes with the same name.
  EXPECT_NE(config_error("datasets:\n  - {root: /a/room}\n  - {root: /b/room}\n")
                .find("scene name 'room' is also datasets.0's"),
            std::string::npos)
      << config_error("datasets:\n  - {root: /a/room}\n  - {root: /b/room}\n");
  EXPECT_NE(config_error("dataset: {root: /x}\ndatasets:\n  - {root: /y}\n").find("both set"),
            std::string::npos);
  EXPECT_NE(config_error("datasets: {root: /x}\n").find("expected a list"), std::string::npos)
      << config_error("datasets: {root: /x}\n");
  EXPECT_NE(config_error("datasets:\n  - {root: /x}\ntrain: {scene_weighting: equal}\n")
                .find("train.scene_weighting must be"),
            std::string::npos);
  // A valid list: the first scene is the dataset; each keeps its own settings.
  Config config =
      Config::from_text("datasets:\n  - {root: /x/one}\n  - {format: cambridge, root: /y/two}\n");
  const TrainConfig setup = read_train_config(config);
  ASSERT_EQ(setup.scenes.size(), 2u);
  EXPECT_EQ(setup.dataset.root, "/x/one");
  EXPECT_EQ(setup.scenes[1].dataset.format, DatasetFormat::kCambridge);
  EXPECT_EQ(setup.scenes[1].mining.overlap.frustum.far, 50.0);  // Cambridge's defaults
  EXPECT_EQ(setup.scenes[0].mining.overlap.frustum.far, 3.0);
  EXPECT_NO_THROW(config.check_keys());
  // eval-style reading: a given dataset wins over the list.
  Config both = Config::from_text("dataset: {root: /z}\ndatasets:\n  - {root: /x}\n");
  EXPECT_EQ(read_train_config(both, true).dataset.root, "/z");
}

// A datasets element {corpus: DIR} is every room of an rpr synth --rooms corpus, each its own
// scene named room_<seed>, with the element's overlap section; other keys beside it, a corpus
// under dataset, a directory holding something that is not a room and the same corpus twice
// are clear errors.
TEST(TrainConfig, CorpusElementExpandsToItsRooms) {
  test::TempDir dir;
  SynthOptions tiny;
  tiny.width = 48;
  tiny.height = 36;
  tiny.sequences = 2;
  tiny.frames_per_sequence = 4;
  tiny.test_sequences = {2};
  tiny.shadows = false;
  tiny.texture_samples = 1;
  tiny.threads = 2;
  tiny.seed = 21;
  SynthCorpusOptions corpus_options;
  corpus_options.out_dir = dir.file("corpus");
  corpus_options.rooms = 2;
  write_synth_corpus(tiny, corpus_options);
  const std::string corpus = dir.file("corpus");

  Config config = Config::from_text("datasets:\n  - {corpus: " + corpus +
                                    ", overlap: {far: 2}}\n  - {root: /x/other}\n");
  const TrainConfig setup = read_train_config(config);
  ASSERT_EQ(setup.scenes.size(), 3u);
  EXPECT_EQ(setup.scenes[0].dataset.scene_name(), "room_21");
  EXPECT_EQ(setup.scenes[1].dataset.scene_name(), "room_22");
  EXPECT_EQ(setup.scenes[1].dataset.root, corpus + "/room_22");
  EXPECT_EQ(setup.scenes[1].dataset.format, DatasetFormat::kSevenScenes);
  EXPECT_EQ(setup.scenes[0].mining.overlap.frustum.far, 2.0);
  EXPECT_EQ(setup.scenes[1].mining.overlap.frustum.far, 2.0);
  EXPECT_EQ(setup.scenes[2].mining.overlap.frustum.far, 3.0);
  EXPECT_EQ(setup.dataset.root, corpus + "/room_21");
  EXPECT_NO_THROW(config.check_keys());

  EXPECT_NE(config_error("datasets:\n  - {corpus: " + corpus + ", root: /x}\n")
                .find("datasets.0: a corpus element takes only corpus and overlap"),
            std::string::npos)
      << config_error("datasets:\n  - {corpus: " + corpus + ", root: /x}\n");
  EXPECT_NE(config_error("dataset: {corpus: " + corpus + "}\n").find("list it under datasets"),
            std::string::npos)
      << config_error("dataset: {corpus: " + corpus + "}\n");
  EXPECT_NE(config_error("datasets:\n  - {corpus: " + corpus + "}\n  - {corpus: " + corpus + "}\n")
                .find("scene name 'room_21' is also datasets.0's"),
            std::string::npos);
  test::write_file(join_path(corpus, "notes.txt"), "not a room\n");
  Config stray = Config::from_text("datasets:\n  - {corpus: " + corpus + "}\n");
  try {
    read_train_config(stray);
    FAIL() << "a corpus directory with a stray file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("notes.txt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rpr
