// rpr eval, reloc and generalize end to end on a tiny synthetic scene with an untrained tiny
// model, and their configuration keys.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/config.h"
#include "app/eval_common.h"
#include "app/options_io.h"
#include "model/model.h"
#include "run_command.h"
#include "test_util.h"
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
  if (std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0) {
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

TEST(EvalConfig, KeysReachTheOptions) {
  Config config = Config::from_text(
      "threads: 1\neval:\n  thresholds: [0.2, 0.4]\n  mase_reference: evaluated\n"
      "  within_m: [0.1]\n  within_deg: [3]\n  decode_batch: 100\n  skip_missing_images: true\n"
      "  csv_max_pairs: 5\nreloc:\n  k: 4\n  fusion: trimmed_mean\n  trim: 0.5\n"
      "report:\n  plots: false\n");
  const EvalRunOptions e = read_eval_run_options(config);
  const RelocRunOptions r = read_reloc_run_options(config, DatasetFormat::kSevenScenes);
  EXPECT_NO_THROW(config.check_unused());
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
  // One config for the whole pipeline: eval and reloc accept each other's and synth's keys.
  Config shared = Config::from_text(
      "synth: {width: 64}\neval: {thresholds: [0.3]}\nreloc: {k: 2}\nreport: {plots: false}\n");
  read_eval_run_options(shared);
  read_pipeline_sections(shared, DatasetFormat::kSevenScenes);
  EXPECT_NO_THROW(shared.check_unused());
  Config k0 = Config::from_text("reloc:\n  k: 0\n");
  EXPECT_THROW(read_reloc_run_options(k0, DatasetFormat::kSevenScenes), ConfigError);
}

}  // namespace
}  // namespace rpr
