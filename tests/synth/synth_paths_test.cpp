// Rooms around given camera paths (synth/synth_paths.h) on the real chess poses: the written
// poses are the source's, no camera is inside an object, and the pairs of the rendered scene
// are the pairs of the source.
#include "synth/synth_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "data/dataset.h"
#include "data/pair_mining.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

std::string chess_list(const std::string& split) {
  return test::source_dir() + "/data/real_poses/7scenes/chess/pgt_dslam/chess_" + split + ".txt";
}

// 40x30: the 7-Scenes camera (640x480, f 525) divided by 16, an exact power of two, so every
// back-projected ray of the frustum grid is bit for bit the source camera's.
SynthOptions tiny_options() {
  SynthOptions options;
  options.width = 40;
  options.height = 30;
  options.shadows = false;
  options.texture_samples = 1;
  options.threads = 2;
  return options;
}

// "seq-01/frame-000040.color.png" -> "seq-01/frame-000040" (the 7-Scenes reader's names).
std::string stem(const std::string& name) { return name.substr(0, name.find('.')); }

std::map<std::string, Rigid3> poses_by_name(const SplitFrames& split) {
  std::map<std::string, Rigid3> poses;
  for (const Frame& frame : split.frames) poses[stem(frame.name)] = frame.world_from_cam;
  return poses;
}

// A camera centre inside (or within `margin` of) an object, tested with the object's own
// shape (a second implementation, not SynthScene::is_free).
bool inside_an_object(const SynthScene& scene, const Eigen::Vector3d& p, double margin) {
  for (const SynthBox& box : scene.boxes) {
    const Eigen::Matrix3d box_from_world =
        Eigen::AngleAxisd(-box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d local = box_from_world * (p - box.centre.cast<double>());
    if ((local.cwiseAbs() - box.half.cast<double>()).maxCoeff() < margin) return true;
  }
  for (const SynthCylinder& c : scene.cylinders) {
    const double radial = (p.head<2>() - c.centre.cast<double>()).norm();
    if (radial < c.radius + margin && p.z() > c.z_min - margin && p.z() < c.z_max + margin)
      return true;
  }
  for (const SynthSphere& s : scene.spheres) {
    if ((p - s.centre.cast<double>()).norm() < s.radius + margin) return true;
  }
  return false;
}

using PairKey = std::tuple<std::string, std::string>;
std::map<PairKey, PairRecord> pairs_by_name(const std::vector<Frame>& anchors,
                                            const std::vector<Frame>& queries, bool same_split) {
  PairMiningOptions options;
  options.threads = 2;
  PairMiningStats stats;
  std::map<PairKey, PairRecord> pairs;
  for (const PairRecord& r : mine_pairs(anchors, queries, same_split, options, &stats))
    pairs[{stem(anchors[r.anchor].name), stem(queries[r.query].name)}] = r;
  return pairs;
}

void expect_same_pairs(const std::map<PairKey, PairRecord>& source,
                       const std::map<PairKey, PairRecord>& rendered) {
  ASSERT_EQ(source.size(), rendered.size());
  for (const auto& [key, a] : source) {
    const auto it = rendered.find(key);
    ASSERT_NE(it, rendered.end()) << std::get<0>(key) << " " << std::get<1>(key);
    const PairRecord& b = it->second;
    EXPECT_EQ(a.score, b.score) << std::get<0>(key) << " " << std::get<1>(key);
    float la[7], lb[7];
    a.label_values(la);
    b.label_values(lb);
    for (int k = 0; k < 7; ++k) EXPECT_NEAR(la[k], lb[k], 1e-6);
  }
}

TEST(SynthPaths, ChessRoomKeepsThePosesNamesSplitsAndPairs) {
  SynthPathsOptions source;
  source.path = chess_list("train");  // the test list is found beside it
  source.step = 50;                   // frames 0, 50, ..., 950: 80 train, 40 test
  const SynthPaths paths = read_synth_paths(source, SynthFormat::kSevenScenes);
  EXPECT_EQ(paths.train_frames(), 80);
  EXPECT_EQ(paths.test_frames(), 40);
  ASSERT_EQ(paths.sequences.size(), 6u);
  EXPECT_EQ(paths.sequences[2].number, 3);
  EXPECT_TRUE(paths.sequences[2].test);  // chess tests on seq-03 and seq-05
  EXPECT_FALSE(paths.sequences[3].test);

  test::TempDir dir;
  SynthOutputOptions output;
  output.out_dir = dir.file("chess");
  const SynthSummary summary = write_synth_scene_along(tiny_options(), paths, output);
  EXPECT_EQ(summary.train_frames, 80);
  EXPECT_EQ(summary.test_frames, 40);

  DatasetOptions source_dataset;
  source_dataset.format = DatasetFormat::kPoseList;
  source_dataset.root = test::source_dir() + "/data/real_poses/7scenes/chess/pgt_dslam";
  source_dataset.train_file = "chess_train.txt";
  source_dataset.test_file = "chess_test.txt";
  DatasetOptions rendered_dataset;
  rendered_dataset.root = output.out_dir;
  for (const std::string split : {"train", "test"}) {
    SplitFrames all = read_split(source_dataset, split);
    std::vector<Frame> kept;
    for (const Frame& frame : all.frames) {
      if (std::stoi(frame.name.substr(13, 6)) % 50 == 0) kept.push_back(frame);
    }
    all.frames = kept;
    const SplitFrames rendered = read_split(rendered_dataset, split);
    ASSERT_EQ(rendered.frames.size(), kept.size());
    EXPECT_FALSE(rendered.frames[0].image_path.empty());  // images were rendered
    const auto expected = poses_by_name(all);
    for (const auto& [name, pose] : poses_by_name(rendered)) {
      const auto it = expected.find(name);
      ASSERT_NE(it, expected.end()) << name;
      EXPECT_LT((pose.matrix() - it->second.matrix()).cwiseAbs().maxCoeff(), 1e-9) << name;
    }
  }

  // Pairs within train and train x test: the same pairs, scores and labels.
  const SplitFrames source_train = read_split(source_dataset, "train");
  const SplitFrames source_test = read_split(source_dataset, "test");
  auto keep = [](const SplitFrames& split) {
    std::vector<Frame> frames;
    for (const Frame& frame : split.frames) {
      if (std::stoi(frame.name.substr(13, 6)) % 50 == 0) frames.push_back(frame);
    }
    return frames;
  };
  const std::vector<Frame> train = keep(source_train);
  const std::vector<Frame> test = keep(source_test);
  const std::vector<Frame> rendered_train = read_split(rendered_dataset, "train").frames;
  const std::vector<Frame> rendered_test = read_split(rendered_dataset, "test").frames;
  const auto within = pairs_by_name(train, train, true);
  EXPECT_GT(within.size(), 100u);
  expect_same_pairs(within, pairs_by_name(rendered_train, rendered_train, true));
  expect_same_pairs(pairs_by_name(train, test, false),
                    pairs_by_name(rendered_train, rendered_test, false));
}

TEST(SynthPaths, NoCameraInsideAnObjectAndTheRoomHoldsThePaths) {
  SynthPathsOptions source;
  source.path = chess_list("train");
  source.step = 10;  // 600 cameras
  const SynthPaths paths = read_synth_paths(source, SynthFormat::kSevenScenes);
  for (uint64_t seed : {1, 2, 3}) {
    SynthOptions options = tiny_options();
    options.seed = seed;
    options.furniture = 14;
    const SynthSceneAround around = make_synth_scene_around(options, paths.sequences);
    EXPECT_GE(around.scene.boxes.size(), 10u) << "seed " << seed;  // furnished, not emptied
    const Eigen::Vector3f& size = around.scene.room.size;
    double lowest = 1e9;
    double down_z = 0.0;
    int cameras = 0;
    for (const SynthSequence& sequence : paths.sequences) {
      for (const SynthFrame& frame : sequence.frames) {
        const Eigen::Vector3d p = around.room_from_source * frame.world_from_cam.translation;
        EXPECT_FALSE(inside_an_object(around.scene, p, 0.1)) << "seed " << seed;
        for (int a = 0; a < 2; ++a) {
          EXPECT_GE(p[a], kSynthPathMargin - 1e-4);
          EXPECT_LE(p[a], size[a] - kSynthPathMargin + 1e-4);
        }
        EXPECT_LE(p.z(), size.z() - kSynthPathHeadroom + 1e-4);
        lowest = std::min(lowest, p.z());
        down_z += (around.room_from_source.rotation_matrix() *
                   frame.world_from_cam.rotation_matrix().col(1))
                      .z();
        ++cameras;
      }
    }
    EXPECT_NEAR(lowest, options.min_camera_height, 1e-4);
    // The room's up is the cameras' mean up: their image y axes point down on average.
    EXPECT_LT(down_z / cameras, -0.8);
  }
}

TEST(SynthPaths, BadSources) {
  test::TempDir dir;
  SynthPathsOptions source;
  source.path = dir.file("missing");
  EXPECT_THROW(read_synth_paths(source, SynthFormat::kSevenScenes), InputError);
  source.path = chess_list("train");
  source.step = 0;
  EXPECT_THROW(read_synth_paths(source, SynthFormat::kSevenScenes), ConfigError);
  // 7-Scenes names do not fit the Cambridge layout: the error says which names it needs.
  source.step = 1;
  try {
    read_synth_paths(source, SynthFormat::kCambridge);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("seqN/frameXXXXX.png"), std::string::npos) << e.what();
  }
  // A pose list without a test list beside it.
  test::write_file(dir.file("poses.txt"), "seq-01/frame-000000 1 0 0 0 0 0 0\n");
  source.path = dir.file("poses.txt");
  try {
    read_synth_paths(source, SynthFormat::kSevenScenes);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--trajectory-test"), std::string::npos) << e.what();
  }
  // A sequence in both splits.
  test::write_file(dir.file("a_train.txt"), "seq-01/frame-000000 1 0 0 0 0 0 0\n");
  test::write_file(dir.file("a_test.txt"), "seq-01/frame-000001 1 0 0 0 0 0 1\n");
  source.path = dir.file("a_train.txt");
  try {
    read_synth_paths(source, SynthFormat::kSevenScenes);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("in both the train and the test split"), std::string::npos)
        << e.what();
  }
  // A step that leaves the test split empty.
  test::write_file(dir.file("b_train.txt"), "seq-01/frame-000000 1 0 0 0 0 0 0\n");
  test::write_file(dir.file("b_test.txt"), "seq-02/frame-000001 1 0 0 0 0 0 1\n");
  source.path = dir.file("b_train.txt");
  source.step = 2;
  EXPECT_THROW(read_synth_paths(source, SynthFormat::kSevenScenes), InputError);
}

}  // namespace
}  // namespace rpr
