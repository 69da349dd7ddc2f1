#include "data/dataset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "test_util.h"
#include "util/error.h"
#include "util/text.h"

namespace rpr {
namespace {

using test::TempDir;
using test::write_file;

std::string poses(const std::string& relative) { return test::real_poses_dir() + "/" + relative; }

DatasetOptions pose_list(const std::string& scene) {
  DatasetOptions o;
  o.format = DatasetFormat::kPoseList;
  o.root = poses("7scenes/" + scene + "/pgt_dslam");
  o.train_file = scene + "_train.txt";
  o.test_file = scene + "_test.txt";
  return o;
}

DatasetOptions cambridge(const std::string& scene) {
  DatasetOptions o;
  o.format = DatasetFormat::kCambridge;
  o.root = poses("cambridge/" + scene);
  return o;
}

// Camera centres from an MS-Transformer CSV, parsed independently of the readers: for 7-Scenes
// t1..t3 is the camera position (camera-to-world translation), for Cambridge the PoseNet XYZ.
std::map<std::string, Eigen::Vector3d> csv_centres(const std::string& path, bool strip_scene) {
  std::map<std::string, Eigen::Vector3d> centres;
  const std::vector<std::string> lines = read_lines(path);
  for (size_t i = 1; i < lines.size(); ++i) {
    const auto f = split_char(lines[i], ',');
    if (f.size() != 11) continue;
    std::string name(f[3]);
    if (strip_scene) name = name.substr(name.find('/') + 1);
    centres[name] = Eigen::Vector3d(std::stod(std::string(f[4])), std::stod(std::string(f[5])),
                                    std::stod(std::string(f[6])));
  }
  return centres;
}

TEST(SevenScenesPoseList, FrameCountsMatchSources) {
  const std::map<std::string, std::pair<size_t, size_t>> counts = {
      {"chess", {4000, 2000}},  {"fire", {2000, 2000}},    {"heads", {1000, 1000}},
      {"office", {6000, 4000}}, {"pumpkin", {4000, 2000}}, {"redkitchen", {7000, 5000}},
      {"stairs", {2000, 1000}}};
  for (const auto& [scene, expected] : counts) {
    EXPECT_EQ(read_split(pose_list(scene), "train").frames.size(), expected.first) << scene;
    EXPECT_EQ(read_split(pose_list(scene), "test").frames.size(), expected.second) << scene;
  }
}

TEST(SevenScenesPoseList, ConventionIsWorldToCameraWithFocal) {
  const SplitFrames train = read_split(pose_list("heads"), "train");
  const Frame& frame = train.frames.front();
  EXPECT_EQ(frame.name, "seq-02/frame-000226.color.png");
  EXPECT_EQ(frame.sequence, "seq-02");
  EXPECT_DOUBLE_EQ(frame.camera.fx, 525.0);
  EXPECT_DOUBLE_EQ(frame.camera.cx, 320.0);
  EXPECT_TRUE(frame.image_path.empty());  // poses only
  // Line: q = (0.927677 0.206408 -0.256156 -0.176620), t = (-0.224292 0.489929 -0.033058);
  // centre = -R^T t.
  const Eigen::Quaterniond q(0.927677, 0.206408, -0.256156, -0.176620);
  const Eigen::Vector3d centre = -(q.normalized().toRotationMatrix().transpose() *
                                   Eigen::Vector3d(-0.224292, 0.489929, -0.033058));
  EXPECT_LT((frame.world_from_cam.translation - centre).norm(), 1e-9);
}

TEST(SevenScenesNative, HeadsReadsAndAgreesWithCsvAndPoseList) {
  DatasetOptions native;
  native.format = DatasetFormat::kSevenScenes;
  native.root = poses("7scenes/heads/native");
  const SplitFrames train = read_split(native, "train");
  const SplitFrames test = read_split(native, "test");
  ASSERT_EQ(train.frames.size(), 1000u);
  ASSERT_EQ(test.frames.size(), 1000u);
  EXPECT_EQ(train.frames.front().name, "seq-02/frame-000000");
  EXPECT_EQ(test.frames.front().sequence, "seq-01");
  EXPECT_EQ(train.frames.front().camera, Camera::seven_scenes_color());
  // The native files were rebuilt from the CSV: identical camera centres.
  const auto csv = csv_centres(poses("7scenes/heads/abs_7scenes_pose.csv_heads_train.csv"), true);
  for (const Frame& f : train.frames) {
    const auto it = csv.find(f.name + ".color.png");
    ASSERT_NE(it, csv.end()) << f.name;
    EXPECT_LT((f.world_from_cam.translation - it->second).norm(), 1e-6) << f.name;
  }
  // The pose list (RGB camera, DSAC* depth->RGB calibration) differs by the ~2.6 cm sensor offset.
  std::map<std::string, Eigen::Vector3d> listed;
  for (const Frame& f : read_split(pose_list("heads"), "train").frames) {
    listed[f.name] = f.world_from_cam.translation;
  }
  for (const Frame& f : train.frames) {
    const double distance =
        (listed.at(f.name + ".color.png") - f.world_from_cam.translation).norm();
    EXPECT_LT(distance, 0.04) << f.name;
    EXPECT_GT(distance, 0.01) << f.name;
  }
}

TEST(Cambridge, FrameCountsQuirksAndCentres) {
  const std::map<std::string, std::pair<size_t, size_t>> counts = {
      {"GreatCourt", {1531, 760}}, {"KingsCollege", {1220, 343}},  {"OldHospital", {895, 182}},
      {"ShopFacade", {231, 103}},  {"StMarysChurch", {1487, 530}}, {"Street", {3015, 2923}}};
  for (const auto& [scene, expected] : counts) {
    EXPECT_EQ(read_split(cambridge(scene), "train").frames.size(), expected.first) << scene;
    EXPECT_EQ(read_split(cambridge(scene), "test").frames.size(), expected.second) << scene;
  }
  // GreatCourt seq5/frame00297 (translation ~3e9) is dropped with a warning naming the line.
  const SplitFrames great_court = read_split(cambridge("GreatCourt"), "train");
  bool dropped = false;
  for (const std::string& w : great_court.warnings) {
    dropped |= w.find("dataset_train.txt:300") != std::string::npos &&
               w.find("seq5/frame00297.png") != std::string::npos;
  }
  EXPECT_TRUE(dropped);
  // StMarysChurch train has 5 non-unit quaternions: normalised, one warning each.
  const SplitFrames st_marys = read_split(cambridge("StMarysChurch"), "train");
  int normalised = 0;
  for (const std::string& w : st_marys.warnings)
    normalised += w.find("normalised") != std::string::npos;
  EXPECT_EQ(normalised, 5);
  for (const Frame& f : st_marys.frames) EXPECT_NEAR(f.world_from_cam.rotation.norm(), 1.0, 1e-12);
  // Centres equal the CSV's XYZ; the image "down" axis points to world -Z (gravity) in
  // KingsCollege.
  const auto csv = csv_centres(
      poses("cambridge/KingsCollege/abs_cambridge_pose_sorted.csv_KingsCollege_test.csv"), true);
  const SplitFrames kings = read_split(cambridge("KingsCollege"), "test");
  std::vector<double> down_z;
  for (const Frame& f : kings.frames) {
    EXPECT_LT((f.world_from_cam.translation - csv.at(f.name)).norm(), 1e-5) << f.name;
    down_z.push_back((f.world_from_cam.rotation_matrix() * Eigen::Vector3d::UnitY()).z());
  }
  std::sort(down_z.begin(), down_z.end());
  EXPECT_LT(down_z[down_z.size() / 2], -0.9);
  EXPECT_EQ(kings.frames.front().camera, Camera::cambridge_default());
}

// ---- bad input ----

std::string error_of(const DatasetOptions& options, const std::string& split = "train") {
  try {
    read_split(options, split);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

class SevenScenesBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    options_.format = DatasetFormat::kSevenScenes;
    options_.root = dir_.path();
    write_file(dir_.file("TrainSplit.txt"), "sequence1\n");
    write_file(dir_.file("TestSplit.txt"), "sequence2\n");
    write_pose("seq-01/frame-000000.pose.txt", identity_);
    write_pose("seq-01/frame-000001.pose.txt", identity_);
  }
  void write_pose(const std::string& name, const std::string& text) {
    write_file(dir_.file(name), text);
  }

  TempDir dir_;
  DatasetOptions options_;
  const std::string identity_ = "1 0 0 0.5\n0 1\t0 0\n0 0 1 0\n0 0 0 1\n";
};

TEST_F(SevenScenesBadInput, ValidSceneReads) {
  const SplitFrames train = read_split(options_, "train");
  ASSERT_EQ(train.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(train.frames[0].world_from_cam.translation.x(), 0.5);
}

TEST_F(SevenScenesBadInput, MissingRoot) {
  options_.root = dir_.file("nope");
  const std::string e = error_of(options_);
  EXPECT_NE(e.find("dataset.root"), std::string::npos) << e;
  EXPECT_NE(e.find("nope"), std::string::npos) << e;
}

TEST_F(SevenScenesBadInput, MissingSplitFile) {
  std::remove(dir_.file("TrainSplit.txt").c_str());
  const std::string e = error_of(options_);
  EXPECT_NE(e.find("TrainSplit.txt"), std::string::npos) << e;
}

TEST_F(SevenScenesBadInput, SplitNamingMissingSequence) {
  const std::string e = error_of(options_, "test");
  EXPECT_NE(e.find("TestSplit.txt:1"), std::string::npos) << e;
  EXPECT_NE(e.find("seq-02"), std::string::npos) << e;
}

TEST_F(SevenScenesBadInput, PoseWithFifteenValues) {
  write_pose("seq-01/frame-000001.pose.txt", "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0\n");
  const std::string e = error_of(options_);
  EXPECT_NE(e.find("frame-000001.pose.txt"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 16 numbers"), std::string::npos) << e;
  EXPECT_NE(e.find("found 15"), std::string::npos) << e;
}

TEST_F(SevenScenesBadInput, PoseWithNonNumber) {
  write_pose("seq-01/frame-000001.pose.txt", "1 0 0 0\n0 1 x 0\n0 0 1 0\n0 0 0 1\n");
  const std::string e = error_of(options_);
  EXPECT_NE(e.find("frame-000001.pose.txt:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'x' is not a number"), std::string::npos) << e;
}

TEST_F(SevenScenesBadInput, PoseWithNanOrInf) {
  write_pose("seq-01/frame-000001.pose.txt", "1 0 0 nan\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  EXPECT_NE(error_of(options_).find("not finite"), std::string::npos);
  write_pose("seq-01/frame-000001.pose.txt", "1 0 0 0\n0 1 0 0\n0 0 1 -inf\n0 0 0 1\n");
  EXPECT_NE(error_of(options_).find("frame-000001.pose.txt:3"), std::string::npos);
}

TEST_F(SevenScenesBadInput, MatrixNotNearRotation) {
  write_pose("seq-01/frame-000001.pose.txt", "1 0.3 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n");
  const std::string e = error_of(options_);
  EXPECT_NE(e.find("not close to a rotation"), std::string::npos) << e;
  EXPECT_NE(e.find("frame-000001.pose.txt"), std::string::npos) << e;
}

TEST_F(SevenScenesBadInput, EmptySplit) {
  write_file(dir_.file("TrainSplit.txt"), "\n\n");
  const std::string e = error_of(options_);
  EXPECT_NE(e.find("no frames"), std::string::npos) << e;
  EXPECT_NE(e.find("TrainSplit.txt"), std::string::npos) << e;
}

TEST_F(SevenScenesBadInput, IntrinsicsFileIsUsedAndChecked) {
  write_file(dir_.file("intrinsics.txt"), "# fx fy cx cy width height\n100 101 32 24 64 48\n");
  EXPECT_EQ(read_split(options_, "train").frames[0].camera, (Camera{100, 101, 32, 24, 64, 48}));
  write_file(dir_.file("intrinsics.txt"), "100 101 32 24 64\n");
  EXPECT_NE(error_of(options_).find("intrinsics.txt:1"), std::string::npos);
}

TEST(CambridgeBadInput, QuirksAndErrors) {
  TempDir dir;
  DatasetOptions options;
  options.format = DatasetFormat::kCambridge;
  options.root = dir.path();
  const std::string header =
      "Visual Landmark Dataset V1\nImageFile, Camera Position [X Y Z W P Q R]\n\n";
  write_file(dir.file("dataset_train.txt"),
             header + "seq1/frame00001.png 1 2 3 2 0 0 0\n" +
                 "seq1/frame00002.png 3e9 1 1 1 0 0 0\nseq1/frame00003.png 1 2 3 1 0 0 0\n");
  const SplitFrames split = read_split(options, "train");
  ASSERT_EQ(split.frames.size(), 2u);
  std::string all;
  for (const std::string& w : split.warnings) all += w + "\n";
  EXPECT_NE(all.find("dataset_train.txt:4: quaternion of seq1/frame00001.png has norm 2"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("dataset_train.txt:5: dropped seq1/frame00002.png"), std::string::npos) << all;
  EXPECT_NE(all.find("poses only"), std::string::npos) << all;
  // Some images present, some missing: a warning listing the missing ones. The image must be
  // a real one of the camera's size (the reader checks it against the camera).
  options.camera = Camera{40, 40, 16, 12, 32, 24};
  std::filesystem::create_directories(dir.file("seq1"));
  ASSERT_TRUE(
      cv::imwrite(dir.file("seq1/frame00001.png"), cv::Mat(24, 32, CV_8UC3, cv::Scalar(0))));
  const SplitFrames partial = read_split(options, "train");
  EXPECT_FALSE(partial.frames[0].image_path.empty());
  EXPECT_TRUE(partial.frames[1].image_path.empty());
  all.clear();
  for (const std::string& w : partial.warnings) all += w + "\n";
  EXPECT_NE(all.find("1 image files named in the list are missing"), std::string::npos) << all;
  EXPECT_NE(all.find("seq1/frame00003.png"), std::string::npos) << all;

  write_file(dir.file("dataset_train.txt"), header + "seq1/frame00001.png 1 2 3 1 0 0\n");
  EXPECT_NE(error_of(options).find("dataset_train.txt:4: expected 8 columns"), std::string::npos);
  write_file(dir.file("dataset_train.txt"), header + "seq1/frame00001.png 1 2 nan 1 0 0 0\n");
  EXPECT_NE(error_of(options).find("not finite"), std::string::npos);
  write_file(dir.file("dataset_train.txt"), header);
  EXPECT_NE(error_of(options).find("no frames"), std::string::npos);
  EXPECT_NE(error_of(options, "test").find("dataset_test.txt"), std::string::npos);
}

TEST(PoseListBadInput, WrongColumnCount) {
  TempDir dir;
  DatasetOptions options;
  options.format = DatasetFormat::kPoseList;
  options.root = dir.path();
  options.train_file = "train.txt";
  options.test_file = "test.txt";
  write_file(dir.file("train.txt"), "# comment\na.png 1 0 0 0 0 0 0 500\nb.png 1 0 0 0 0 0\n");
  const std::string e = error_of(options);
  EXPECT_NE(e.find("train.txt:3"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 8 or 9 columns"), std::string::npos) << e;
  EXPECT_NE(e.find("found 7"), std::string::npos) << e;
  write_file(dir.file("train.txt"), "a.png 1 0 0 0 0 0 0 500\nb.png 1 0 0 0 1 2 3\n");
  const SplitFrames split = read_split(options, "train");
  ASSERT_EQ(split.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(split.frames[0].camera.fx, 500.0);
  EXPECT_DOUBLE_EQ(split.frames[1].camera.fx, 525.0);
  EXPECT_LT((split.frames[1].world_from_cam.translation - Eigen::Vector3d(-1, -2, -3)).norm(),
            1e-12);
  DatasetOptions missing = options;
  missing.test_file.clear();
  EXPECT_THROW(missing.check(), ConfigError);
}

}  // namespace
}  // namespace rpr
