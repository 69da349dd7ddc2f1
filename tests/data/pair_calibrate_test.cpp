// Calibration of overlap settings against a diameter table (data/pair_calibrate.h): the table
// reader's errors, the ranking numbers by hand, and the recovery of a far plane from a table
// that rpr's own mining produced with it, on real poses.
#include "data/pair_calibrate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "data/pair_stats.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;
using ::testing::HasSubstr;

std::string table_error(const std::string& text) {
  TempDir dir;
  test::write_file(dir.file("t.csv"), text);
  try {
    read_diameter_table(dir.file("t.csv"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PairCalibrateTable, ReadsThePaperLayout) {
  TempDir dir;
  test::write_file(dir.file("t.csv"),
                   "dataset,scene,tau_0.20,tau_0.90\r\n7scenes,chess,1.95,0.57\r\n"
                   "cambridge,KingsCollege,6.82,\r\n");
  const DiameterTable table = read_diameter_table(dir.file("t.csv"));
  EXPECT_EQ(table.thresholds, (std::vector<double>{0.2, 0.9}));
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[0].scene, "chess");
  EXPECT_EQ(table.rows[0].diameters, (std::vector<double>{1.95, 0.57}));
  EXPECT_EQ(table.rows[1].dataset, "cambridge");
  EXPECT_EQ(table.rows[1].line, 3);
  EXPECT_TRUE(std::isnan(table.rows[1].diameters[1]));  // empty cell: no target
  EXPECT_EQ(table.datasets(), (std::vector<std::string>{"7scenes", "cambridge"}));
  EXPECT_EQ(table.find("KingsCollege"), &table.rows[1]);
  EXPECT_EQ(table.find("kingscollege"), nullptr);
}

TEST(PairCalibrateTable, BadTablesAreClearErrors) {
  EXPECT_THAT(table_error(""), HasSubstr("empty diameter table"));
  EXPECT_THAT(table_error("scene,dataset,tau_0.2\n"), HasSubstr("expected the header"));
  EXPECT_THAT(table_error("dataset,scene,tau_0.2,mean\n"), HasSubstr("column 4 'mean'"));
  EXPECT_THAT(table_error("dataset,scene,tau_1.5\n"), HasSubstr("(0, 1]"));
  EXPECT_THAT(table_error("dataset,scene,tau_0.4,tau_0.2\n"), HasSubstr("must increase"));
  EXPECT_THAT(table_error("dataset,scene,tau_0.2\n"), HasSubstr("no scene rows"));
  EXPECT_THAT(table_error("dataset,scene,tau_0.2\n7scenes,chess\n"),
              HasSubstr(":2: expected 3 fields"));
  EXPECT_THAT(table_error("dataset,scene,tau_0.2\nscannet,room0,1\n"),
              HasSubstr("dataset 'scannet' is not one of 7scenes, cambridge"));
  EXPECT_THAT(table_error("dataset,scene,tau_0.2\n7scenes,chess,1\n7scenes,chess,2\n"),
              HasSubstr("scene 'chess' is given twice (also line 2)"));
  EXPECT_THAT(table_error("dataset,scene,tau_0.2\n7scenes,chess,-1\n"),
              HasSubstr("tau_0.2 '-1' is not a positive diameter"));
  EXPECT_THAT(table_error("dataset,scene,tau_0.2\n7scenes,chess,1.2m\n"),
              HasSubstr("'1.2m' is not a positive diameter"));
}

TEST(PairCalibrate, SceneNotInTheDataNamesSceneLineAndPath) {
  TempDir dir;
  test::write_file(dir.file("t.csv"), "dataset,scene,tau_0.2\n7scenes,heads,1\n7scenes,attic,1\n");
  const DiameterTable table = read_diameter_table(dir.file("t.csv"));
  CalibrationOptions options;
  options.root = test::real_poses_dir();
  try {
    load_calibration_scenes(table, options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("t.csv:3: scene 'attic' (7scenes) is not in the pose data"));
    EXPECT_THAT(e.what(), HasSubstr("7scenes/attic/pgt_dslam/attic_train.txt not found"));
  }
  options.max_frames = -1;
  EXPECT_THROW(load_calibration_scenes(table, options), ConfigError);
}

TEST(PairCalibrate, WorstFactorAndMeanLogByHand) {
  DiameterTable table;
  table.thresholds = {0.2, 0.6};
  table.rows = {{"7scenes", "a", 2, {2.0, 1.0}}, {"7scenes", "b", 3, {4.0, NAN}}};
  const std::vector<const DiameterTarget*> targets = {&table.rows[0], &table.rows[1]};
  SettingResult result;
  result.scenes = {{{2.2, 0.8}, {10, 5}}, {{4.0, 3.0}, {9, 4}}};
  score_setting(table, targets, &result);
  EXPECT_DOUBLE_EQ(result.ratios[0][0], 1.1);
  EXPECT_DOUBLE_EQ(result.ratios[0][1], 0.8);
  EXPECT_TRUE(std::isnan(result.ratios[1][1]));  // no target: skipped
  EXPECT_DOUBLE_EQ(result.worst_factor, 1.25);   // 1 / 0.8
  EXPECT_EQ(result.worst_cell, "a tau 0.60");
  EXPECT_NEAR(result.mean_abs_log, (std::log(1.1) + std::log(1.25) + 0.0) / 3.0, 1e-15);
  // A threshold where rpr has no pair: infinite, ranked last.
  SettingResult empty = result;
  empty.scenes[1].diameter[0] = NAN;
  score_setting(table, targets, &empty);
  EXPECT_TRUE(std::isinf(empty.worst_factor));
  EXPECT_EQ(ratio_factor(0.5), 2.0);
  EXPECT_EQ(ratio_factor(2.0), 2.0);
  EXPECT_TRUE(std::isinf(ratio_factor(0.0)));

  std::vector<SettingResult> results(4);
  results[0].worst_factor = 1.5, results[0].mean_abs_log = 0.1, results[0].setting = 0;
  results[1].worst_factor = 1.2, results[1].mean_abs_log = 0.3, results[1].setting = 1;
  results[2].worst_factor = 1.2, results[2].mean_abs_log = 0.2, results[2].setting = 2;
  results[3] = empty, results[3].setting = 3;
  rank_settings(&results);
  EXPECT_EQ(results[0].setting, 2u);  // equal worst factor: the lower mean |log r| first
  EXPECT_EQ(results[1].setting, 1u);
  EXPECT_EQ(results[2].setting, 0u);
  EXPECT_EQ(results[3].setting, 3u);
}

// The diameters of a subspace table computed independently of scene_diameters: every ordered
// pair scored by the pointwise reference, |t| from the camera centres.
std::vector<double> reference_diameters(const std::vector<Frame>& frames, size_t stride,
                                        const OverlapOptions& overlap,
                                        const std::vector<double>& thresholds) {
  std::vector<std::vector<double>> norms(thresholds.size());
  for (size_t a = 0; a < frames.size(); a += stride) {
    for (size_t q = 0; q < frames.size(); ++q) {
      if (a == q) continue;
      const double score = overlap_pointwise(frames[a].camera, frames[a].world_from_cam,
                                             frames[q].camera, frames[q].world_from_cam, overlap);
      const double t =
          (frames[a].world_from_cam.translation - frames[q].world_from_cam.translation).norm();
      for (size_t k = 0; k < thresholds.size(); ++k) {
        if (static_cast<float>(score) >= thresholds[k]) norms[k].push_back(t);
      }
    }
  }
  std::vector<double> diameters;
  for (const auto& n : norms) {
    double mean = 0, squares = 0;
    for (double x : n) mean += x / n.size();
    for (double x : n) squares += (x - mean) * (x - mean);
    diameters.push_back(mean + 2 * std::sqrt(squares / n.size()));
  }
  return diameters;
}

TEST(PairCalibrate, SceneDiametersEqualPointwiseReference) {
  DatasetOptions dataset = calibration_dataset(test::real_poses_dir(), "7scenes", "heads");
  const SplitFrames split = read_split(dataset, "train");
  std::vector<Frame> frames;
  for (size_t i = 0; i < split.frames.size(); i += 25) frames.push_back(split.frames[i]);
  OverlapOptions overlap = OverlapOptions::indoor();
  overlap.frustum.depth_spacing = DepthSpacing::kVolume;
  const std::vector<double> thresholds = {0.2, 0.5, 0.8};
  for (const size_t stride : {1, 3}) {  // all anchors, and every third frame as an anchor
    const SceneDiameters mined = scene_diameters(frames, stride, overlap, thresholds, 2);
    const std::vector<double> expected = reference_diameters(frames, stride, overlap, thresholds);
    for (size_t k = 0; k < thresholds.size(); ++k) {
      EXPECT_NEAR(mined.diameter[k], expected[k], 1e-5 * expected[k]) << thresholds[k];
      EXPECT_GT(mined.pairs[k], 10u);
    }
  }
}

// A table written by rpr's own mining with known far planes (indoor 2.5 m on heads, outdoor 20 m
// on ShopFacade): the search over far finds them, exactly, in each family.
TEST(PairCalibrate, RecoversAKnownFarPlanePerFamily) {
  CalibrationOptions options;
  options.root = test::real_poses_dir();
  options.max_frames = 500;
  options.threads = 2;
  TempDir dir;
  const std::vector<double> thresholds = {0.2, 0.4, 0.6, 0.8, 0.9};
  std::string text = "dataset,scene,tau_0.20,tau_0.40,tau_0.60,tau_0.80,tau_0.90\n";
  const std::vector<std::pair<std::string, std::string>> scenes = {{"7scenes", "heads"},
                                                                   {"cambridge", "ShopFacade"}};
  {
    test::write_file(dir.file("probe.csv"),
                     "dataset,scene,tau_0.2\n7scenes,heads,1\ncambridge,ShopFacade,1\n");
    const auto probe = load_calibration_scenes(read_diameter_table(dir.file("probe.csv")), options);
    for (size_t s = 0; s < probe.size(); ++s) {
      OverlapOptions truth = s == 0 ? OverlapOptions::indoor() : OverlapOptions::outdoor();
      truth.frustum.far = s == 0 ? 2.5 : 20.0;
      const SceneDiameters d =
          scene_diameters(probe[s].frames, probe[s].stride, truth, thresholds, 2);
      text += scenes[s].first + "," + scenes[s].second;
      for (double value : d.diameter) {
        char buffer[40];
        std::snprintf(buffer, sizeof(buffer), ",%.17g", value);
        text += buffer;
      }
      text += "\n";
    }
  }
  test::write_file(dir.file("target.csv"), text);
  const DiameterTable table = read_diameter_table(dir.file("target.csv"));
  const std::vector<CalibrationScene> loaded = load_calibration_scenes(table, options);
  ASSERT_EQ(loaded.size(), 2u);
  EXPECT_EQ(loaded[0].frames.size(), 1000u);
  EXPECT_EQ(loaded[0].stride, 2u);
  EXPECT_EQ(loaded[0].anchors(), 500u);
  EXPECT_EQ(loaded[1].stride, 1u);  // 231 frames: all kept

  auto far_settings = [](OverlapOptions base, const std::vector<double>& fars) {
    std::vector<CalibrationSetting> settings;
    for (double far : fars) {
      CalibrationSetting s;
      s.values = {{"overlap.far", std::to_string(far)}};
      s.overlap = base;
      s.overlap.frustum.far = far;
      settings.push_back(s);
    }
    return settings;
  };
  const auto families =
      calibrate(table, loaded,
                {{"7scenes", far_settings(OverlapOptions::indoor(), {1.5, 2.0, 2.5, 3.0, 4.0})},
                 {"cambridge", far_settings(OverlapOptions::outdoor(), {10.0, 20.0, 40.0})}},
                options);
  ASSERT_EQ(families.size(), 2u);
  EXPECT_EQ(families[0].dataset, "7scenes");
  EXPECT_EQ(families[0].scenes, (std::vector<size_t>{0}));
  EXPECT_EQ(families[0].settings[families[0].results[0].setting].overlap.frustum.far, 2.5);
  EXPECT_NEAR(families[0].results[0].worst_factor, 1.0, 1e-12);
  EXPECT_GT(families[0].results[1].worst_factor, 1.02);  // the neighbours are measurably off
  EXPECT_EQ(families[1].settings[families[1].results[0].setting].overlap.frustum.far, 20.0);
  EXPECT_NEAR(families[1].results[0].worst_factor, 1.0, 1e-12);
  EXPECT_GT(families[1].results[1].worst_factor, 1.02);
  // heads was subsampled (every 2nd frame an anchor): the best setting was re-mined on all 1000
  // frames, and the subsample moved its diameters by a few percent at most.
  ASSERT_EQ(families[0].best_on_all_frames.size(), 1u);
  EXPECT_GT(families[0].subsample_max_change, 0.0);
  EXPECT_LT(families[0].subsample_max_change, 0.05);
  EXPECT_TRUE(families[1].best_on_all_frames.empty());  // nothing subsampled there
  EXPECT_THROW(
      calibrate(table, loaded, {{"7scenes", far_settings(OverlapOptions::indoor(), {2})}}, options),
      std::invalid_argument);
}

}  // namespace
}  // namespace rpr
