// rpr pairs with overlap.method depth, rpr pairs compare and stats --plot, end to end on a
// tiny 7-Scenes-layout scene written by the test (a camera backing away from a wall), and the
// image / loader option readers.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "app/cli.h"
#include "app/commands.h"
#include "config/config.h"
#include "config/options_io.h"
#include "data/pair_file.h"
#include "run_command.h"
#include "test_util.h"
#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"

namespace rpr {
namespace {

using Result = test::CommandResult;

// seq-01 with 6 frames at z = -0.25 k facing a wall at z = 2.5; 64x48 camera, f = 32.
std::string write_scene(const test::TempDir& dir) {
  std::string root = dir.file("scene");
  test::write_file(root + "/TrainSplit.txt", "sequence1\n");
  test::write_file(root + "/TestSplit.txt", "sequence1\n");
  test::write_file(root + "/intrinsics.txt", "32 32 32 24 64 48\n");
  for (int k = 0; k < 6; ++k) {
    char stem[64];
    std::snprintf(stem, sizeof(stem), "%s/seq-01/frame-%06d", root.c_str(), k);
    const double z = -0.25 * k;
    test::write_file(std::string(stem) + ".pose.txt",
                     "1 0 0 0\n0 1 0 0\n0 0 1 " + std::to_string(z) + "\n0 0 0 1\n");
    cv::Mat depth(48, 64, CV_16UC1, cv::Scalar(static_cast<int>(std::lround((2.5 - z) * 1000))));
    EXPECT_TRUE(cv::imwrite(std::string(stem) + ".depth.png", depth));
  }
  return root;
}

std::vector<std::string> scene_flags(const std::string& root) {
  return {"--set", "dataset.format=7scenes", "--set", "dataset.root=" + root, "-q"};
}

std::vector<std::string> join(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(PairsDepth, MinesComparesAndPlots) {
  test::TempDir dir;
  const std::string root = write_scene(dir);
  const Result frustum = test::run_pairs(join(scene_flags(root), {"--out", dir.file("frustum")}));
  ASSERT_EQ(frustum.code, 0) << frustum.err;
  const Result depth = test::run_pairs(
      join(scene_flags(root), {"--out", dir.file("depth"), "--set", "overlap.method=depth", "--set",
                               "overlap.depth.stride=1"}));
  ASSERT_EQ(depth.code, 0) << depth.err;
  const PairSet set = read_pair_set(dir.file("depth/pairs_train_train.npy"));
  EXPECT_EQ(set.info.method, "depth");
  EXPECT_EQ(set.info.depth.stride, 1);
  EXPECT_EQ(set.pairs.size(), 30u);
  // Anchor 0 and query 5 (1.25 m behind): the anchor sees (2.5 / 3.75)^2 of the query's wall.
  for (const PairRecord& p : set.pairs) {
    if (p.anchor == 0 && p.query == 5) {
      EXPECT_NEAR(p.score, 4.0 / 9.0, 0.05);
    }
    if (p.anchor == 5 && p.query == 0) {
      EXPECT_FLOAT_EQ(p.score, 1.0f);
    }
  }
  std::ifstream resolved(dir.file("depth/config.yaml"));
  std::stringstream text;
  text << resolved.rdbuf();
  EXPECT_NE(text.str().find("method: depth"), std::string::npos) << text.str();

  std::vector<std::string> compare_args = {"compare",
                                           dir.file("frustum/pairs_train_train.npy"),
                                           dir.file("depth/pairs_train_train.npy"),
                                           "--out",
                                           dir.file("compare"),
                                           "--csv"};
  if (!gnuplot_available()) compare_args.push_back("--no-plot");
  const Result compare = test::run_pairs(compare_args);
  ASSERT_EQ(compare.code, 0) << compare.err;
  EXPECT_NE(compare.out.find("A = frustum, B = depth"), std::string::npos) << compare.out;
  EXPECT_NE(compare.out.find("Spearman rho"), std::string::npos);
  EXPECT_TRUE(is_file(dir.file("compare/comparison.json")));
  EXPECT_TRUE(is_file(dir.file("compare/comparison.csv")));
  if (gnuplot_available()) {
    EXPECT_TRUE(is_file(dir.file("compare/score_scatter.png")));
  }

  const Result no_out =
      test::run_pairs({"stats", dir.file("depth/pairs_train_train.npy"), "--plot"});
  EXPECT_EQ(no_out.code, kExitConfigError);
  EXPECT_NE(no_out.err.find("--plot needs --out"), std::string::npos) << no_out.err;
  if (gnuplot_available()) {
    const Result plot = test::run_pairs({"stats", dir.file("frustum/pairs_train_train.npy"),
                                         dir.file("depth/pairs_train_train.npy"), "--out",
                                         dir.file("stats"), "--plot"});
    ASSERT_EQ(plot.code, 0) << plot.err;
    EXPECT_NE(plot.out.find("[depth]"), std::string::npos) << plot.out;
    EXPECT_TRUE(is_file(dir.file("stats/overlap_histogram.png")));
  }
}

TEST(PairsDepth, BadMethodAndMissingDepthAreClearErrors) {
  test::TempDir dir;
  const std::string root = write_scene(dir);
  const Result method =
      test::run_pairs(join(scene_flags(root), {"--set", "overlap.method=volume"}));
  EXPECT_EQ(method.code, kExitConfigError);
  EXPECT_NE(method.err.find("overlap.method must be frustum or depth (got 'volume')"),
            std::string::npos)
      << method.err;
  const Result stride = test::run_pairs(join(
      scene_flags(root), {"--set", "overlap.method=depth", "--set", "overlap.depth.stride=0"}));
  EXPECT_EQ(stride.code, kExitConfigError);
  EXPECT_NE(stride.err.find("overlap.depth.stride must be >= 1"), std::string::npos) << stride.err;
  std::filesystem::remove(root + "/seq-01/frame-000003.depth.png");
  const Result missing = test::run_pairs(
      join(scene_flags(root), {"--set", "overlap.method=depth", "--out", dir.file("run")}));
  EXPECT_EQ(missing.code, kExitInputError);
  EXPECT_NE(missing.err.find("seq-01/frame-000003 has no depth map"), std::string::npos)
      << missing.err;
}

TEST(ImageOptions, ReadTrainEvalAndLoaderSections) {
  Config config = Config::from_text(
      "seed: 7\n"
      "images:\n  train:\n    width: 128\n    height: 96\n    resize_mode: exact\n"
      "    hue: 0.1\n    mean: [0.5, 0.5, 0.5]\n"
      "  eval:\n    crop: center\n"
      "loader:\n  batch_size: 16\n  workers: 3\n  cache: true\n  swap_probability: 0.5\n");
  const ImageTransformOptions train =
      read_image_transform_options(config, "images.train", ImageTransformOptions::train());
  const ImageTransformOptions eval =
      read_image_transform_options(config, "images.eval", ImageTransformOptions::eval());
  LoaderOptions loader;
  PairDatasetOptions dataset;
  read_loader_options(config, &loader, &dataset);
  EXPECT_NO_THROW(config.check_keys());
  EXPECT_EQ(train.width, 128);
  EXPECT_EQ(train.resize_mode, ResizeMode::kExact);
  EXPECT_EQ(train.crop, CropMode::kRandom);  // from the train defaults
  EXPECT_DOUBLE_EQ(train.hue, 0.1);
  EXPECT_FLOAT_EQ(train.mean[1], 0.5f);
  EXPECT_FLOAT_EQ(train.std[1], 0.224f);
  EXPECT_FALSE(eval.is_random());
  EXPECT_EQ(loader.batch_size, 16);
  EXPECT_EQ(loader.workers, 3);
  EXPECT_EQ(loader.seed, 7u);
  EXPECT_EQ(dataset.seed, 7u);
  EXPECT_TRUE(dataset.cache);
  EXPECT_DOUBLE_EQ(dataset.swap_probability, 0.5);

  auto error = [](const std::string& yaml) {
    Config c = Config::from_text(yaml);
    try {
      read_image_transform_options(c, "images.train", ImageTransformOptions::train());
      LoaderOptions l;
      PairDatasetOptions d;
      read_loader_options(c, &l, &d);
      c.check_keys();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("images:\n  train:\n    hue: 0.9\n").find("images.train.hue must be in [0, 0.5]"),
            std::string::npos);
  EXPECT_NE(error("images:\n  train:\n    crop: corner\n").find("images.train.crop"),
            std::string::npos);
  EXPECT_NE(error("images:\n  train:\n    std: [1, 2]\n").find("3 values"), std::string::npos);
  EXPECT_NE(error("loader:\n  workers: 0\n").find("loader.workers must be >= 1"),
            std::string::npos);
  EXPECT_NE(error("images:\n  train:\n    brightnes: 0.2\n").find("brightnes"), std::string::npos);
}

}  // namespace
}  // namespace rpr
