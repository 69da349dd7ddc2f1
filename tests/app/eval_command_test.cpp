// rpr eval, reloc and generalize end to end on a tiny synthetic scene with an untrained tiny
// model, and their configuration keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/eval_common.h"
#include "config/config.h"
#include "config/options_io.h"
#include "model/checkpoint.h"
#include "model/model.h"
#include "run_command.h"
#include "test_util.h"
#include "train/train_test_util.h"
#include "util/files.h"
#include "util/gnuplot.h"

namespace rpr {
namespace {

// run_command with the subcommand name as the first argument; run() gives the exit code.
test::CommandResult run_full(int (*command)(int, char**), std::vector<std::string> args) {
  const std::string name = args.front();
  args.erase(args.begin());
  return test::run_command(command, name, std::move(args));
}

int run(int (*command)(int, char**), std::vector<std::string> args) {
  return run_full(command, std::move(args)).code;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const char* kSynthSets[] = {"--set", "seed=5",
                            "--set", "synth.sequences=3",
                            "--set", "synth.frames_per_sequence=16",
                            "--set", "synth.test_sequences=[2]"};

// The config of the tiny scene: model, 64x48 images, training pairs for the naive fit.
std::string config_text(const std::string& root, int width) {
  return "dataset:\n  root: " + root +
         "\ntrain:\n  min_overlap: 0.2\n"
         "images:\n  eval: {width: 64, height: 48, resize_mode: none}\n"
         "model:\n  backbone: {depth: 18, width: " +
         std::to_string(width) +
         ", stem: light}\n  descriptor_dim: 16\n  decoder_hidden: [32]\n"
         "threads: 1\neval:\n  workers: 1\n";
}

struct Fixture {
  test::TempDir dir;
  std::string scene, checkpoint, config, other_config;
};
Fixture* fixture = nullptr;

class EvalCommandTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fixture = new Fixture;
    fixture->scene = fixture->dir.file("scene");
    std::vector<std::string> args = {"synth",    "--quiet",
                                     "--config", test::source_dir() + "/configs/synth_small.yaml",
                                     "--out",    fixture->scene};
    args.insert(args.end(), std::begin(kSynthSets), std::end(kSynthSets));
    ASSERT_EQ(run(synth_main, args), 0);
    ModelOptions model;
    model.siamese.backbone.width = 8;
    model.siamese.backbone.stem = StemType::kLight;
    model.siamese.descriptor_dim = 16;
    model.siamese.decoder_hidden = {32};
    torch::manual_seed(3);
    fixture->checkpoint = fixture->dir.file("run/checkpoints/model.pt");
    ensure_directory(fixture->dir.file("run/checkpoints"));
    save_model(fixture->checkpoint, build_model(model));
    fixture->config = fixture->dir.file("eval.yaml");
    test::write_file(fixture->config, config_text(fixture->scene, 8));
    fixture->other_config = fixture->dir.file("other.yaml");
    test::write_file(fixture->other_config, config_text(fixture->scene, 16));
  }
  static void TearDownTestSuite() {
    delete fixture;
    fixture = nullptr;
  }
};

TEST_F(EvalCommandTest, EvalWritesTablesPredictionsAndReport) {
  const std::string out = fixture->dir.file("eval");
  ASSERT_EQ(run(eval_main, {"eval", "--quiet", "--config", fixture->config, "--checkpoint",
                            fixture->checkpoint, "--out", out}),
            0);
  const nlohmann::json json = nlohmann::json::parse(read(join_path(out, "metrics.json")));
  ASSERT_EQ(json["rows"].size(), 9u);  // every default threshold, 0.1 .. 0.9
  EXPECT_GT(json["rows"][0]["pairs"].get<int>(), 100);
  EXPECT_EQ(json["rows"][8]["pairs"].get<int>(), 0);  // no test pair overlaps that much
  EXPECT_TRUE(json["rows"][8]["model"]["median_t"].is_null());
  EXPECT_NE(json["naive"]["source"].get<std::string>().find("fit on"), std::string::npos);
  for (const char* file : {"report.md", "metrics.csv", "auc.csv", "predictions.npy",
                           "predictions.csv", "pairs_train_test.npy", "config.yaml"}) {
    EXPECT_TRUE(is_file(join_path(out, file))) << file;
  }
  if (gnuplot_available()) {
    EXPECT_TRUE(is_file(join_path(out, "plots/auc.png")));
  }
  if (test::python_with_numpy()) {
    const std::string command =
        "/usr/bin/python3 " + test::source_dir() + "/tools/recompute_metrics.py --quiet " + out;
    EXPECT_EQ(std::system(command.c_str()), 0);
  }
  // The mined pairs can be given back as eval.pairs, with the same result.
  const std::string again = fixture->dir.file("eval_again");
  ASSERT_EQ(run(eval_main, {"eval", "--quiet", "--config", fixture->config, "--checkpoint",
                            fixture->checkpoint, "--pairs", join_path(out, "pairs_train_test.npy"),
                            "--out", again, "--no-plots"}),
            0);
  const nlohmann::json json2 = nlohmann::json::parse(read(join_path(again, "metrics.json")));
  EXPECT_EQ(json2["rows"][2]["model"]["median_t"], json["rows"][2]["model"]["median_t"]);
}

// rpr export keeps the model entries of a trainer-style checkpoint (here the model next to a
// stand-in optimizer state of 2 MB) and drops the rest: the file shrinks and rpr eval on it
// gives the same metrics. A naive model and a missing file are errors that write nothing.
TEST_F(EvalCommandTest, ExportWritesTheModelAloneAndEvaluatesTheSame) {
  const std::string trainer = fixture->dir.file("export/trainer.pt");
  ensure_directory(fixture->dir.file("export"));
  {
    torch::serialize::OutputArchive archive;
    write_model(archive, load_model(fixture->checkpoint));
    archive.write("optimizer", torch::ones({512, 1024}));
    save_archive(archive, trainer);
  }
  const std::string model = fixture->dir.file("export/models/model.pt");
  const test::CommandResult exported =
      run_full(export_main, {"export", "--checkpoint", trainer, "--out", model});
  ASSERT_EQ(exported.code, 0) << exported.err;
  EXPECT_NE(exported.out.find("written to " + model), std::string::npos) << exported.out;
  EXPECT_LT(std::filesystem::file_size(model) + 2000000, std::filesystem::file_size(trainer));
  std::string metrics[2];
  const std::string checkpoints[2] = {trainer, model};
  for (int i = 0; i < 2; ++i) {
    const std::string out = fixture->dir.file("export/eval" + std::to_string(i));
    ASSERT_EQ(run(eval_main, {"eval", "--quiet", "--config", fixture->config, "--checkpoint",
                              checkpoints[i], "--out", out, "--no-plots"}),
              0);
    metrics[i] = read(join_path(out, "metrics.csv"));
  }
  EXPECT_FALSE(metrics[0].empty());
  EXPECT_EQ(metrics[0], metrics[1]);

  const std::string naive = fixture->dir.file("export/naive.pt");
  ModelOptions naive_options;
  naive_options.type = ModelType::kNaive;
  save_model(naive, build_model(naive_options));
  const std::string refused = fixture->dir.file("export/refused.pt");
  const test::CommandResult from_naive =
      run_full(export_main, {"export", "--checkpoint", naive, "--out", refused});
  EXPECT_EQ(from_naive.code, 1);
  EXPECT_NE(from_naive.err.find("a naive model"), std::string::npos) << from_naive.err;
  const test::CommandResult missing = run_full(
      export_main, {"export", "--checkpoint", fixture->dir.file("none.pt"), "--out", refused});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("none.pt: no such file"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(refused));
}

TEST_F(EvalCommandTest, CheckpointThatDoesNotMatchTheConfigFails) {
  const test::CommandResult result =
      run_full(eval_main, {"eval", "--quiet", "--config", fixture->other_config, "--checkpoint",
                           fixture->checkpoint, "--out", fixture->dir.file("bad")});
  const std::string& err = result.err;
  EXPECT_EQ(result.code, 1);
  EXPECT_NE(err.find("does not match the config's model section"), std::string::npos) << err;
  EXPECT_NE(err.find("\"width\":16"), std::string::npos) << err;
}

TEST_F(EvalCommandTest, RelocRejectsKLargerThanTheMapAndRunsWithFusion) {
  const test::CommandResult result = run_full(
      reloc_main, {"reloc", "--quiet", "--config", fixture->config, "--checkpoint",
                   fixture->checkpoint, "-k", "1000", "--out", fixture->dir.file("reloc_bad")});
  const std::string& err = result.err;
  EXPECT_EQ(result.code, 2);
  EXPECT_NE(err.find("reloc.k = 1000 exceeds the 32 images of the map"), std::string::npos) << err;
  const std::string out = fixture->dir.file("reloc");
  ASSERT_EQ(run(reloc_main, {"reloc", "--quiet", "--config", fixture->config, "--checkpoint",
                             fixture->checkpoint, "-k", "3", "--fusion", "trimmed_mean", "--out",
                             out, "--no-plots"}),
            0);
  const std::string queries = read(join_path(out, "queries.csv"));
  EXPECT_EQ(std::count(queries.begin(), queries.end(), '\n'), 1 + 16);  // header + test frames
  const nlohmann::json json = nlohmann::json::parse(read(join_path(out, "reloc.json")));
  EXPECT_EQ(json["k"], 3);
  EXPECT_TRUE(json["summary"].contains("fused"));
  EXPECT_EQ(json["summary"]["top1"]["count"], 16);
}

TEST_F(EvalCommandTest, MissingImagesAreListedAndSkippedOnlyWhenAllowed) {
  // A copy of the scene with one test image removed.
  const std::string scene = fixture->dir.file("scene_missing");
  std::filesystem::copy(fixture->scene, scene, std::filesystem::copy_options::recursive);
  std::filesystem::remove(scene + "/seq-02/frame-000003.color.png");
  const std::string config = fixture->dir.file("missing.yaml");
  test::write_file(config, config_text(scene, 8));
  const test::CommandResult result =
      run_full(eval_main, {"eval", "--quiet", "--config", config, "--checkpoint",
                           fixture->checkpoint, "--out", fixture->dir.file("m1")});
  const std::string& err = result.err;
  EXPECT_EQ(result.code, 1);
  EXPECT_NE(err.find("query seq-02/frame-000003"), std::string::npos) << err;
  EXPECT_NE(err.find("eval.skip_missing_images"), std::string::npos) << err;
  const std::string out = fixture->dir.file("m2");
  EXPECT_EQ(
      run(eval_main, {"eval", "--quiet", "--config", config, "--checkpoint", fixture->checkpoint,
                      "--set", "eval.skip_missing_images=true", "--out", out, "--no-plots"}),
      0);
  EXPECT_NE(read(join_path(out, "missing_images.txt")).find("query seq-02/frame-000003"),
            std::string::npos);
}

TEST_F(EvalCommandTest, GeneralizeWithGivenCheckpointsMakesSceneBySceneTables) {
  const std::string out = fixture->dir.file("generalize");
  const std::string config = fixture->dir.file("generalize.yaml");
  // rpr train's resolved config.yaml holds every train key, train.pairs: "" among them.
  std::string text = config_text(fixture->scene, 8);
  text.replace(text.find("train:\n"), 7, "train:\n  pairs: \"\"\n  epochs: 3\n");
  test::write_file(config,
                   text +
                       "synth: {width: 64, height: 48, sequences: 3, frames_per_sequence: "
                       "16, test_sequences: [2], furniture: 5, small_objects: 4, posters: 4}\n"
                       "generalize:\n  synth_seeds: [7]\n  train: false\n"
                       "  similarity_samples: 8\n  checkpoints:\n    scene: " +
                       fixture->checkpoint + "\n");
  ASSERT_EQ(run(generalize_main,
                {"generalize", "--quiet", "--config", config, "--out", out, "--no-plots"}),
            0);
  const nlohmann::json json = nlohmann::json::parse(read(join_path(out, "generalize.json")));
  EXPECT_EQ(json["scenes"], (std::vector<std::string>{"scene", "synth_s7"}));
  EXPECT_EQ(json["trained"], std::vector<std::string>{"scene"});
  EXPECT_EQ(json["cells"].size(), 2u);
  EXPECT_EQ(json["similarity"].size(), 4u);
  const std::string md = read(join_path(out, "report.md"));
  EXPECT_NE(md.find("| trained on \\ evaluated on | scene | synth_s7 |"), std::string::npos);
  // An unknown scene in generalize.checkpoints is named.
  test::write_file(config,
                   config_text(fixture->scene, 8) +
                       "generalize:\n  synthetic_scenes: 0\n  checkpoints:\n    nowhere: x.pt\n");
  const test::CommandResult result =
      run_full(generalize_main, {"generalize", "--quiet", "--config", config, "--out", out});
  EXPECT_EQ(result.code, 2);
  const std::string& err = result.err;
  EXPECT_NE(err.find("generalize.checkpoints.nowhere"), std::string::npos) << err;
  // A training pair file cannot serve every scene.
  text = config_text(fixture->scene, 8);
  text.replace(text.find("train:\n"), 7, "train:\n  pairs: mine.npy\n");
  test::write_file(config, text + "generalize:\n  synthetic_scenes: 0\n");
  const test::CommandResult pairs =
      run_full(generalize_main, {"generalize", "--quiet", "--config", config, "--out", out});
  EXPECT_EQ(pairs.code, 2);
  EXPECT_NE(pairs.err.find("train.pairs"), std::string::npos) << pairs.err;
}

// generalize.models: an extra row for a model trained elsewhere, of another architecture than
// the config's model section, evaluated on every scene against that scene's own naive model.
TEST_F(EvalCommandTest, GeneralizeTakesModelsTrainedElsewhereAsExtraRows) {
  ModelOptions wider;
  wider.siamese.backbone.width = 16;
  wider.siamese.backbone.stem = StemType::kLight;
  wider.siamese.descriptor_dim = 24;
  wider.siamese.pool_grid = {2, 2};
  wider.siamese.decoder_hidden = {32};
  torch::manual_seed(4);
  const std::string elsewhere = fixture->dir.file("elsewhere.pt");
  save_model(elsewhere, build_model(wider));
  const std::string config = fixture->dir.file("generalize_models.yaml");
  const std::string base = config_text(fixture->scene, 8) +
                           "generalize:\n  synthetic_scenes: 0\n  train: false\n"
                           "  similarity_samples: 8\n";
  test::write_file(config, base + "  checkpoints:\n    scene: " + fixture->checkpoint +
                               "\n  models:\n    elsewhere: " + elsewhere + "\n");
  const std::string out = fixture->dir.file("generalize_models");
  const test::CommandResult result = run_full(
      generalize_main, {"generalize", "--quiet", "--config", config, "--out", out, "--no-plots"});
  ASSERT_EQ(result.code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(read(join_path(out, "generalize.json")));
  EXPECT_EQ(json["trained"], (std::vector<std::string>{"scene", "elsewhere"}));
  ASSERT_EQ(json["cells"].size(), 2u);  // two rows x one scene
  const nlohmann::json& cell = json["cells"][1];
  EXPECT_EQ(cell["train_scene"], "elsewhere");
  EXPECT_EQ(cell["eval_scene"], "scene");
  // Measured against the scene's own naive model: the naive column's MASE is 1.
  ASSERT_GT(cell["rows"][0]["pairs"].get<int>(), 0);
  EXPECT_NEAR(cell["rows"][0]["naive"]["mase_t_l1"].get<double>(), 1.0, 1e-9);
  EXPECT_TRUE(cell["rows"][0]["model"]["mase_t_l1"].is_number());
  const std::string md = read(join_path(out, "report.md"));
  EXPECT_NE(md.find("| elsewhere |"), std::string::npos) << md;

  // Only the extra row: no model is trained for the first scene.
  test::write_file(config, base + "  models:\n    elsewhere: " + elsewhere + "\n");
  const test::CommandResult only = run_full(
      generalize_main, {"generalize", "--quiet", "--config", config, "--out", out, "--no-plots"});
  ASSERT_EQ(only.code, 0) << only.err;
  EXPECT_EQ(nlohmann::json::parse(read(join_path(out, "generalize.json")))["trained"],
            std::vector<std::string>{"elsewhere"});

  // A row named like a scene, and a row without a path.
  for (const auto& [bad, expected] :
       {std::pair<std::string, std::string>{"    scene: x.pt\n", "already a scene's or row's name"},
        {"    empty: \"\"\n", "generalize.models.empty: expected a checkpoint path"}}) {
    std::string text = base;
    text += "  models:\n";
    text += bad;
    test::write_file(config, text);
    const test::CommandResult failed =
        run_full(generalize_main, {"generalize", "--quiet", "--config", config, "--out", out});
    EXPECT_EQ(failed.code, 2) << bad;
    EXPECT_NE(failed.err.find(expected), std::string::npos) << failed.err;
  }
}

TEST(EvalConfig, KeysReachTheOptions) {
  Config config = Config::from_text(
      "threads: 1\neval:\n  thresholds: [0.2, 0.4]\n  mase_reference: evaluated\n"
      "  within_m: [0.1]\n  within_deg: [3]\n  decode_batch: 100\n  skip_missing_images: true\n"
      "  csv_max_pairs: 5\nreloc:\n  k: 4\n  fusion: trimmed_mean\n  trim: 0.5\n"
      "report:\n  plots: false\n");
  const EvalRunOptions e = read_eval_run_options(config);
  const RelocRunOptions r = read_reloc_run_options(config, DatasetFormat::kSevenScenes);
  EXPECT_NO_THROW(config.check_keys());
  EXPECT_EQ(e.eval.sweep.thresholds, (std::vector<double>{0.2, 0.4}));
  EXPECT_EQ(e.eval.sweep.mase_reference, MaseReference::kEvaluated);
  EXPECT_EQ(e.eval.sweep.metrics.thresholds, (std::vector<std::pair<double, double>>{{0.1, 3.0}}));
  EXPECT_EQ(e.eval.inference.decode_batch, 100);
  EXPECT_EQ(e.eval.inference.threads, 1);
  EXPECT_TRUE(e.eval.skip_missing_images);
  EXPECT_EQ(e.csv_max_pairs, 5u);
  EXPECT_FALSE(e.plots);
  EXPECT_EQ(r.reloc.retrieval.k, 4);
  EXPECT_EQ(r.reloc.fusion.method, FusionMethod::kTrimmedMean);
  EXPECT_EQ(r.reloc.fusion.trim, 0.5);
  EXPECT_TRUE(r.skip_missing_images);

  Config bad = Config::from_text("eval:\n  thresholds: [0.5, 0.2]\n");
  try {
    read_eval_run_options(bad);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("eval.thresholds must be strictly increasing"),
              std::string::npos)
        << e.what();
  }
  Config unequal = Config::from_text("eval:\n  within_m: [0.1, 0.2]\n  within_deg: [1]\n");
  EXPECT_THROW(read_eval_run_options(unequal), ConfigError);
  // One config for the whole pipeline: eval accepts reloc's and synth's keys unread.
  Config shared = Config::from_text(
      "synth: {width: 64}\neval: {thresholds: [0.3]}\nreloc: {k: 2}\nreport: {plots: false}\n");
  read_eval_run_options(shared);
  EXPECT_NO_THROW(shared.check_keys());
  Config k0 = Config::from_text("reloc:\n  k: 0\n");
  EXPECT_THROW(read_reloc_run_options(k0, DatasetFormat::kSevenScenes), ConfigError);
}

// config_text with a training run of two deterministic steps on small images and tiny
// synthetic rooms for generalize's extra scenes.
std::string training_config_text() {
  std::string text = config_text(fixture->scene, 8);
  text.replace(text.find("train:\n"), 7,
               "train:\n  epochs: 1\n  steps_per_epoch: 2\n  deterministic: true\n");
  text += "images:\n  train: {width: 32, height: 24, resize: 24, scale_min: 1.0}\n";
  text.replace(text.find("images:\n  eval: {width: 64, height: 48, resize_mode: none}\n"),
               std::string("images:\n  eval: {width: 64, height: 48, resize_mode: none}\n").size(),
               "");
  text +=
      "  eval: {width: 32, height: 24, resize: 24}\nloader: {batch_size: 2, workers: 1}\n"
      "validation: {max_pairs: 8}\n"
      "synth: {width: 64, height: 48, sequences: 3, frames_per_sequence: 12, "
      "test_sequences: [2], furniture: 4, small_objects: 3, posters: 3, texture_samples: 1, "
      "shadows: false}\n";
  return text;
}

TEST_F(EvalCommandTest, GeneralizeOneSceneRowTrainsAsRprTrainDoes) {
  // A one-scene row's model is the model rpr train makes of that scene with the same config:
  // the same naive model and the same weights after the same steps.
  const std::string config = fixture->dir.file("row.yaml");
  const std::string text = training_config_text();
  test::write_file(config, text + "generalize:\n  synthetic_scenes: 0\n  similarity_samples: 4\n");
  const std::string out = fixture->dir.file("row");
  const test::CommandResult g = run_full(
      generalize_main, {"generalize", "--quiet", "--config", config, "--out", out, "--no-plots"});
  ASSERT_EQ(g.code, 0) << g.err;
  const std::string trained = fixture->dir.file("row_train");
  const test::CommandResult t =
      run_full(train_main, {"train", "--quiet", "--config", config, "--out", trained});
  ASSERT_EQ(t.code, 0) << t.err;
  for (const char* file : {"naive.pt", "checkpoints/last.pt"}) {
    test::expect_same_tensors(join_path(out, std::string("train_scene/") + file),
                              join_path(trained, file));
  }
}

// A row's model is reused only from a finished run of the same configuration: one trained with
// other settings is trained again (it was once reused silently, whatever its config hash).
TEST_F(EvalCommandTest, GeneralizeRetrainsARowModelOfAnotherConfiguration) {
  const std::string config = fixture->dir.file("reuse.yaml");
  test::write_file(config, training_config_text() +
                               "generalize:\n  synthetic_scenes: 0\n  similarity_samples: 4\n");
  const std::string out = fixture->dir.file("reuse");
  const auto generalize = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"generalize", "--quiet", "--config",  config,
                                     "--out",      out,       "--no-plots"};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CommandResult r = run_full(generalize_main, args);
    EXPECT_EQ(r.code, 0) << r.err;
  };
  const std::string run_config = join_path(out, "train_scene/config.yaml");
  const std::string last = join_path(out, "train_scene/checkpoints/last.pt");
  generalize({});
  ASSERT_TRUE(is_file(last));
  EXPECT_EQ(read(run_config).find("0.000375"), std::string::npos);
  generalize({"--set", "train.lr=0.000375"});
  EXPECT_NE(read(run_config).find("0.000375"), std::string::npos) << read(run_config);
  // The same configuration again: the finished run is reused, not trained a third time.
  const auto written = std::filesystem::last_write_time(last);
  generalize({"--set", "train.lr=0.000375"});
  EXPECT_EQ(std::filesystem::last_write_time(last), written);
}

TEST_F(EvalCommandTest, GeneralizeLeaveOneOutNeverTrainsOnTheSceneItEvaluates) {
  const std::string out = fixture->dir.file("loo");
  const std::string config = fixture->dir.file("loo.yaml");
  const std::string text = training_config_text();
  const std::string scene_dir = fixture->dir.file("loo_scenes");
  test::write_file(config, text +
                               "generalize:\n  mode: leave_one_out\n  synth_seeds: [7, 8]\n"
                               "  similarity_samples: 4\n  scene_dir: " +
                               scene_dir + "\n");
  const test::CommandResult r = run_full(
      generalize_main, {"generalize", "--quiet", "--config", config, "--out", out, "--no-plots"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json json = nlohmann::json::parse(read(join_path(out, "generalize.json")));
  const std::vector<std::string> scenes = {"scene", "synth_s7", "synth_s8"};
  EXPECT_EQ(json["scenes"], scenes);
  EXPECT_EQ(json["trained"],
            (std::vector<std::string>{"all_but_scene", "all_but_synth_s7", "all_but_synth_s8"}));
  EXPECT_EQ(json["cells"].size(), 9u);  // every row on every scene
  // Each row's run holds the naive models of the scenes it trained on, and never the left-out one.
  for (const std::string& left_out : scenes) {
    const std::string run = join_path(out, "train_all_but_" + left_out);
    for (const std::string& scene : scenes) {
      EXPECT_EQ(is_file(join_path(run, "naive_" + scene + ".pt")), scene != left_out)
          << run << " " << scene;
    }
  }
  // train_on_all_but: one row, trained on the scenes not held out.
  const std::string out2 = fixture->dir.file("all_but");
  std::string held = text +
                     "generalize:\n  mode: train_on_all_but\n  held_out: [synth_s8]\n"
                     "  synth_seeds: [7, 8]\n  similarity_samples: 4\n  scene_dir: " +
                     scene_dir + "\n";
  test::write_file(config, held);
  const test::CommandResult r2 = run_full(
      generalize_main, {"generalize", "--quiet", "--config", config, "--out", out2, "--no-plots"});
  ASSERT_EQ(r2.code, 0) << r2.err;
  const nlohmann::json json2 = nlohmann::json::parse(read(join_path(out2, "generalize.json")));
  EXPECT_EQ(json2["trained"], std::vector<std::string>{"all_but_synth_s8"});
  EXPECT_TRUE(is_file(join_path(out2, "train_all_but_synth_s8/naive_scene.pt")));
  EXPECT_TRUE(is_file(join_path(out2, "train_all_but_synth_s8/naive_synth_s7.pt")));
  EXPECT_FALSE(is_file(join_path(out2, "train_all_but_synth_s8/naive_synth_s8.pt")));
  // Bad input: an unknown held-out scene, nothing left to train on, a mode that does not exist.
  for (const auto& [bad, message] : std::vector<std::pair<std::string, std::string>>{
           {"  mode: train_on_all_but\n  held_out: [nowhere]\n", "unknown scene 'nowhere'"},
           {"  mode: train_on_all_but\n  held_out: [scene, synth_s7, synth_s8]\n",
            "leaves no scene to train on"},
           {"  mode: all\n", "generalize.mode must be one_scene"}}) {
    std::string yaml = text;
    yaml += "generalize:\n";
    yaml += bad;
    yaml += "  synth_seeds: [7, 8]\n  scene_dir: ";
    yaml += scene_dir;
    yaml += "\n";
    test::write_file(config, yaml);
    const test::CommandResult e =
        run_full(generalize_main, {"generalize", "--quiet", "--config", config, "--out", out2});
    EXPECT_EQ(e.code, 2) << bad;
    EXPECT_NE(e.err.find(message), std::string::npos) << e.err;
  }
}

// ---- rpr score ------------------------------------------------------------------------------

// Rows of a CSV file, split on commas.
std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream fs(line);
    std::string field;
    while (std::getline(fs, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.emplace_back();
    rows.push_back(fields);
  }
  return rows;
}

// Writes a relative pose file from an eval predictions.csv: column prefix "" (the truth) or
// "model_"; `invert` writes query_from_anchor instead.
std::string relative_file_from(const std::string& predictions_csv, const std::string& prefix,
                               bool invert, const std::string& path) {
  const auto rows = csv_rows(predictions_csv);
  const auto column = [&](const std::string& name) {
    return std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin();
  };
  std::ostringstream out;
  out << "# anchor query qw qx qy qz tx ty tz\n";
  for (size_t r = 1; r < rows.size(); ++r) {
    const auto value = [&](const char* c) { return std::stod(rows[r][column(prefix + c)]); };
    Rigid3 pose = Rigid3::from_wxyz(value("qw"), value("qx"), value("qy"), value("qz"),
                                    Eigen::Vector3d(value("tx"), value("ty"), value("tz")));
    if (invert) pose = pose.inverse();
    const Eigen::Vector4d q = pose.quaternion_wxyz();
    char line[512];
    std::snprintf(line, sizeof(line), "%s %s %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                  rows[r][column("anchor_name")].c_str(), rows[r][column("query_name")].c_str(),
                  q[0], q[1], q[2], q[3], pose.translation.x(), pose.translation.y(),
                  pose.translation.z());
    out << line;
  }
  test::write_file(path, out.str());
  return path;
}

std::string eval_once() {
  std::string out = fixture->dir.file("score_eval");
  if (!is_file(join_path(out, "metrics.csv"))) {
    EXPECT_EQ(run(eval_main, {"eval", "--quiet", "--no-plots", "--config", fixture->config,
                              "--checkpoint", fixture->checkpoint, "--out", out}),
              0);
  }
  return out;
}

TEST_F(EvalCommandTest, ScoreOfEvalsOwnPredictionsGivesEvalsMetrics) {
  const std::string eval = eval_once();
  const std::string file = relative_file_from(join_path(eval, "predictions.csv"), "model_", false,
                                              fixture->dir.file("eval_relative.txt"));
  const std::string out = fixture->dir.file("score_relative");
  const test::CommandResult r =
      run_full(score_main, {"score", "--quiet", "--no-plots", "--config", fixture->config,
                            "--predictions", file, "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  // eval: (model, naive) per threshold; score: (model, model_predicted, naive), and with every
  // pair predicted both model rows are eval's model row.
  const auto expected = csv_rows(join_path(eval, "metrics.csv"));
  const auto got = csv_rows(join_path(out, "metrics.csv"));
  ASSERT_EQ((got.size() - 1) * 2, (expected.size() - 1) * 3);
  // eval's columns first, then the field's metrics (protocol/field_metrics.h).
  ASSERT_GE(got[0].size(), expected[0].size());
  ASSERT_EQ(std::vector<std::string>(got[0].begin(), got[0].begin() + expected[0].size()),
            expected[0]);
  EXPECT_EQ(got[0].back(), "pose_auc_20deg");
  for (size_t row = 1; row < got.size(); ++row) {
    const size_t threshold = (row - 1) / 3, entry = (row - 1) % 3;
    const auto& want = expected[1 + 2 * threshold + (entry == 2 ? 1 : 0)];
    EXPECT_EQ(got[row][1], entry == 0 ? "model" : entry == 1 ? "model_predicted" : "naive");
    for (size_t c = 0; c < want.size(); ++c) {
      if (c == 1) continue;
      if (want[c].empty() || c < 1) {
        EXPECT_EQ(got[row][c], want[c]) << expected[0][c] << " row " << row;
        continue;
      }
      const double e = std::stod(want[c]), g = std::stod(got[row][c]);
      EXPECT_NEAR(g, e, 1e-9 * std::max(1.0, std::abs(e))) << expected[0][c] << " row " << row;
    }
  }
  const nlohmann::json score = nlohmann::json::parse(read(join_path(out, "score.json")));
  EXPECT_EQ(score["missing"], 0);
  EXPECT_EQ(score["invalid"], 0);
  EXPECT_TRUE(score["warnings"].empty());
  EXPECT_TRUE(is_file(join_path(out, "report.md")));
  EXPECT_TRUE(is_file(join_path(out, "predictions.npy")));
}

TEST_F(EvalCommandTest, ScoreOfTruthIsZeroAndTheInvertedConventionIsNoticed) {
  const std::string eval = eval_once();
  const std::string truth = relative_file_from(join_path(eval, "predictions.csv"), "", false,
                                               fixture->dir.file("truth_relative.txt"));
  const std::string out = fixture->dir.file("score_truth");
  ASSERT_EQ(run(score_main, {"score", "--quiet", "--no-plots", "--config", fixture->config,
                             "--predictions", truth, "--out", out}),
            0);
  const nlohmann::json json = nlohmann::json::parse(read(join_path(out, "metrics.json")));
  for (const auto& row : json["rows"]) {
    if (row["pairs"] == 0) continue;
    EXPECT_NEAR(row["model"]["median_t"].get<double>(), 0.0, 1e-6);
    EXPECT_NEAR(row["model"]["median_r"].get<double>(), 0.0, 1e-3);
    EXPECT_NEAR(row["model"]["mase_t_l1"].get<double>(), 0.0, 1e-6);
  }
  // The same poses written query_from_anchor: a warning without the flag, exact with it.
  const std::string inverted = relative_file_from(join_path(eval, "predictions.csv"), "", true,
                                                  fixture->dir.file("inverted_relative.txt"));
  const test::CommandResult warned =
      run_full(score_main, {"score", "--no-plots", "--config", fixture->config, "--predictions",
                            inverted, "--out", fixture->dir.file("score_inverted")});
  ASSERT_EQ(warned.code, 0) << warned.err;
  EXPECT_NE(warned.err.find("fit the other convention far better"), std::string::npos)
      << warned.err;
  const test::CommandResult flagged =
      run_full(score_main,
               {"score", "--no-plots", "--config", fixture->config, "--predictions", inverted,
                "--convention", "query_from_anchor", "--out", fixture->dir.file("score_flagged")});
  ASSERT_EQ(flagged.code, 0) << flagged.err;
  EXPECT_EQ(flagged.err.find("other convention"), std::string::npos) << flagged.err;
  const nlohmann::json f =
      nlohmann::json::parse(read(fixture->dir.file("score_flagged/metrics.json")));
  EXPECT_NEAR(f["rows"][0]["model"]["median_t"].get<double>(), 0.0, 1e-6);
}

TEST_F(EvalCommandTest, ScoreCountsMissingPairsAsFailuresInTheRowsModel) {
  const std::string eval = eval_once();
  const std::string full = relative_file_from(join_path(eval, "predictions.csv"), "model_", false,
                                              fixture->dir.file("full_relative.txt"));
  // Every second pair left out.
  std::istringstream in(read(full));
  std::string line, half_text;
  for (size_t i = 0; std::getline(in, line); ++i) {
    if (line[0] == '#' || i % 2 == 1) half_text += line + "\n";
  }
  const std::string half = fixture->dir.file("half_relative.txt");
  test::write_file(half, half_text);
  const std::string out = fixture->dir.file("score_half");
  const test::CommandResult r = run_full(
      score_main,
      {"score", "--no-plots", "--config", fixture->config, "--predictions", half, "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("count as failures in the rows 'model'"), std::string::npos) << r.err;
  const nlohmann::json got = nlohmann::json::parse(read(join_path(out, "metrics.json")));
  const nlohmann::json score = nlohmann::json::parse(read(join_path(out, "score.json")));
  const std::string full_out = fixture->dir.file("score_full");
  ASSERT_EQ(run(score_main, {"score", "--quiet", "--no-plots", "--config", fixture->config,
                             "--predictions", full, "--out", full_out}),
            0);
  const nlohmann::json all = nlohmann::json::parse(read(join_path(full_out, "metrics.json")));
  EXPECT_GT(score["missing"].get<int>(), 0);
  EXPECT_EQ(got["translation_unit"], "m");
  ASSERT_EQ(got["rows"].size(), all["rows"].size());
  for (size_t k = 0; k < got["rows"].size(); ++k) {
    const nlohmann::json& row = got["rows"][k];
    if (row["pairs"] == 0) continue;
    EXPECT_EQ(row["pairs"], all["rows"][k]["pairs"]);
    EXPECT_EQ(score["coverage"][k]["missing"], row["missing"]);
    ASSERT_GT(row["missing"].get<int>(), 0);
    // model: the missing pairs are failures (within no threshold, mean and MASE infinite: null).
    const double share = row["predicted"].get<double>() / row["pairs"].get<double>();
    EXPECT_NEAR(row["model"]["within_25cm_2deg"].get<double>(),
                row["model_predicted"]["within_25cm_2deg"].get<double>() * share, 1e-12);
    EXPECT_TRUE(row["model"]["mean_t"].is_null());
    EXPECT_TRUE(row["model"]["mase_t_l1"].is_null());
    EXPECT_TRUE(row["model_predicted"]["mase_t_l1"].is_number());
    // naive: on every pair, as in the full file.
    EXPECT_NEAR(row["naive"]["median_t"].get<double>(),
                all["rows"][k]["naive"]["median_t"].get<double>(), 1e-12);
  }
}

TEST_F(EvalCommandTest, ScoreDirectionModeScoresAnglesAndRefusesAbsoluteFiles) {
  const std::string eval = eval_once();
  // The true poses with every translation scaled by 3: the direction error is 0 deg.
  const std::string truth = relative_file_from(join_path(eval, "predictions.csv"), "", false,
                                               fixture->dir.file("truth_for_direction.txt"));
  std::istringstream in(read(truth));
  std::string line, scaled;
  while (std::getline(in, line)) {
    if (line[0] == '#') continue;
    std::istringstream fields(line);
    std::string a, q;
    double v[7];
    fields >> a >> q >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5] >> v[6];
    char text[512];
    std::snprintf(text, sizeof(text), "%s %s %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                  a.c_str(), q.c_str(), v[0], v[1], v[2], v[3], 3 * v[4], 3 * v[5], 3 * v[6]);
    scaled += text;
  }
  const std::string path = fixture->dir.file("scaled_relative.txt");
  test::write_file(path, scaled);
  const std::string out = fixture->dir.file("score_direction");
  const test::CommandResult r =
      run_full(score_main, {"score", "--quiet", "--no-plots", "--translation", "direction",
                            "--config", fixture->config, "--predictions", path, "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json json = nlohmann::json::parse(read(join_path(out, "metrics.json")));
  EXPECT_EQ(json["translation"], "direction");
  EXPECT_EQ(json["translation_unit"], "deg");
  EXPECT_EQ(json["protocol"]["translation"], "direction");
  for (const auto& row : json["rows"]) {
    if (row["pairs"] == 0) continue;
    EXPECT_NEAR(row["model"]["median_t_deg"].get<double>(), 0.0, 1e-4);
    EXPECT_NEAR(row["model"]["mase_t_l1"].get<double>(), 0.0, 1e-4);
    EXPECT_TRUE(row["model"]["mape_t_l1"].is_null());
    EXPECT_FALSE(row["model"].contains("median_t"));
  }
  const auto csv = csv_rows(join_path(out, "metrics.csv"));
  EXPECT_NE(std::find(csv[0].begin(), csv[0].end(), "median_t_deg"), csv[0].end());
  EXPECT_EQ(std::find(csv[0].begin(), csv[0].end(), "median_t"), csv[0].end());
  const nlohmann::json score = nlohmann::json::parse(read(join_path(out, "score.json")));
  EXPECT_EQ(score["translation"], "direction");
  // Metric mode on the same file: 2x the true translation off.
  const test::CommandResult metric =
      run_full(score_main, {"score", "--quiet", "--no-plots", "--config", fixture->config,
                            "--predictions", path, "--out", fixture->dir.file("score_scaled")});
  ASSERT_EQ(metric.code, 0) << metric.err;
  const nlohmann::json m =
      nlohmann::json::parse(read(fixture->dir.file("score_scaled/metrics.json")));
  EXPECT_GT(m["rows"][0]["model"]["median_t"].get<double>(), 0.01);
  // Absolute files: refused, nothing written.
  const std::string query = csv_rows(join_path(eval, "predictions.csv"))[1][3];  // query_name
  const std::string absolute = fixture->dir.file("absolute_for_direction.txt");
  test::write_file(absolute, query + " 1 0 0 0 0 0 0\n");
  const std::string refused = fixture->dir.file("score_direction_absolute");
  const test::CommandResult bad =
      run_full(score_main, {"score", "--quiet", "--translation", "direction", "--config",
                            fixture->config, "--predictions", absolute, "--out", refused});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("--translation direction scores relative files only"), std::string::npos)
      << bad.err;
  EXPECT_FALSE(std::filesystem::exists(refused));
}

TEST_F(EvalCommandTest, ScoreOfRelocPosesGivesRelocsErrors) {
  const std::string reloc = fixture->dir.file("score_reloc");
  ASSERT_EQ(run(reloc_main, {"reloc", "--quiet", "--no-plots", "--config", fixture->config,
                             "--checkpoint", fixture->checkpoint, "--out", reloc}),
            0);
  const nlohmann::json expected = nlohmann::json::parse(read(join_path(reloc, "reloc.json")));
  for (const auto& [poses, key] : {std::pair<std::string, std::string>{"poses.txt", "top1"},
                                   {"poses_retrieval.txt", "retrieval"}}) {
    const std::string out = fixture->dir.file("score_of_" + key);
    const test::CommandResult r =
        run_full(score_main, {"score", "--quiet", "--no-plots", "--config", fixture->config,
                              "--predictions", join_path(reloc, poses), "--out", out});
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json got = nlohmann::json::parse(read(join_path(out, "metrics.json")));
    const nlohmann::json& all = got["rows"][0];  // threshold 0: every query
    EXPECT_EQ(all["threshold"], 0.0);
    const nlohmann::json& s = expected["summary"][key];
    EXPECT_EQ(all["queries"], s["count"]);
    for (const char* m : {"median_t", "mean_t", "median_r", "mean_r"}) {
      EXPECT_NEAR(all["model"][m].get<double>(), s[m].get<double>(), 1e-9) << key << " " << m;
    }
  }
}

TEST_F(EvalCommandTest, ScoreRefusesBadPredictionFilesWritingNothing) {
  const std::string eval = eval_once();
  const std::string good = relative_file_from(join_path(eval, "predictions.csv"), "model_", false,
                                              fixture->dir.file("good_relative.txt"));
  const std::string first_line = [&] {
    std::istringstream in(read(good));
    std::string header, line;
    std::getline(in, header);
    std::getline(in, line);
    return line;
  }();
  const std::string anchor = first_line.substr(0, first_line.find(' '));
  struct Case {
    std::string text, expected;
  };
  const std::vector<Case> cases = {
      {first_line + "\n" + first_line + "\n", "already predicted at"},
      {anchor + " " + anchor + " 1 0 0 0 0 0 0\n", "is a train frame; expected a test frame"},
      {"seq-99/frame-000000 " + anchor + " 1 0 0 0 0 0 0\n", "matches no frame"},
      {"\n# nothing\n", "no pose lines"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string path = fixture->dir.file("bad_" + std::to_string(i) + ".txt");
    test::write_file(path, cases[i].text);
    const std::string out = fixture->dir.file("bad_out_" + std::to_string(i));
    const test::CommandResult r = run_full(
        score_main,
        {"score", "--quiet", "--config", fixture->config, "--predictions", path, "--out", out});
    EXPECT_EQ(r.code, 1) << cases[i].text;
    EXPECT_NE(r.err.find(cases[i].expected), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << "half-written output for case " << i;
  }
  // --skip-invalid: the duplicate becomes a listed warning, the rest is scored.
  const std::string dup = fixture->dir.file("bad_0.txt");
  const test::CommandResult skipped =
      run_full(score_main, {"score", "--no-plots", "--skip-invalid", "--config", fixture->config,
                            "--predictions", dup, "--out", fixture->dir.file("skipped")});
  ASSERT_EQ(skipped.code, 0) << skipped.err;
  EXPECT_NE(skipped.err.find("1 invalid lines skipped"), std::string::npos) << skipped.err;
  const nlohmann::json score = nlohmann::json::parse(read(fixture->dir.file("skipped/score.json")));
  EXPECT_EQ(score["invalid"], 1);
  EXPECT_EQ(score["matched"], 1);
}

}  // namespace
}  // namespace rpr
