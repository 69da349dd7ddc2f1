// The synthetic scene generator: options, determinism, the on-disk layouts read back by the
// dataset readers, and geometric exactness checked against independent computations on the
// files (back-projection with the written intrinsics, depth and poses).
#include "synth/synth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "data/dataset.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

namespace fs = std::filesystem;

// A tiny scene: 2 sequences x 20 frames at 64x48 (like configs/synth_small.yaml).
SynthOptions tiny() {
  SynthOptions o;
  o.width = 64;
  o.height = 48;
  o.sequences = 2;
  o.frames_per_sequence = 20;
  o.test_sequences = {2};
  o.furniture = 5;
  o.small_objects = 4;
  o.posters = 4;
  o.threads = 2;
  return o;
}

SynthOutputOptions output_to(const std::string& dir, bool force = false) {
  SynthOutputOptions output;
  output.out_dir = dir;
  output.force = force;
  return output;
}

// Relative path -> FNV-1a hash of the bytes, for every file under root.
std::map<std::string, uint64_t> hash_tree(const std::string& root) {
  std::map<std::string, uint64_t> hashes;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    uint64_t h = 1469598103934665603ull;
    char c;
    while (in.get(c)) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    hashes[fs::relative(entry.path(), root).string()] = h;
  }
  return hashes;
}

void expect_config_error(const SynthOptions& options, const std::string& expected) {
  try {
    options.check();
    ADD_FAILURE() << "no ConfigError; expected one with '" << expected << "'";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
}

TEST(SynthOptions, ChecksNameTheField) {
  EXPECT_NO_THROW(SynthOptions().check());
  SynthOptions o;
  o.width = 0;
  expect_config_error(o, "width must be > 0");
  o = SynthOptions();
  o.height = -3;
  expect_config_error(o, "height must be > 0");
  o = SynthOptions();
  o.far = 0.05;
  expect_config_error(o, "far must be > near (got far 0.05, near 0.1)");
  o = SynthOptions();
  o.sequences = 0;
  expect_config_error(o, "sequences must be >= 2 (a train and a test sequence)");
  o.sequences = 1;
  expect_config_error(o, "sequences must be >= 2");
  o = SynthOptions();
  o.frames_per_sequence = 0;
  expect_config_error(o, "frames_per_sequence must be > 0");
  o = SynthOptions();
  o.sequences = 10;
  o.test_sequences = {11};
  expect_config_error(o, "test_sequences: sequence 11 is not in 1..10");
  o = SynthOptions();
  o.test_sequences = {2, 2};
  expect_config_error(o, "test_sequences: sequence 2 is listed twice");
  o = SynthOptions();
  o.sequences = 2;
  o.test_sequences = {1, 2};
  expect_config_error(o, "at least one train sequence");
  o = SynthOptions();
  o.texture_samples = 2;
  expect_config_error(o, "texture_samples must be 1 or 4");
  o = SynthOptions();
  o.max_camera_height = 2.5;
  expect_config_error(o, "max_camera_height must be <= room_min_height - 0.3");
  EXPECT_EQ(parse_synth_format("cambridge"), SynthFormat::kCambridge);
  EXPECT_THROW(parse_synth_format("colmap"), ConfigError);
}

TEST(SynthOptions, DerivedIntrinsicsFollowTheSevenScenesCamera) {
  SynthOptions o;
  o.width = 640;
  o.height = 480;
  EXPECT_EQ(o.camera(), Camera::seven_scenes_color());
  o.width = 320;
  o.height = 240;
  const Camera c = o.camera();
  EXPECT_DOUBLE_EQ(c.fx, 262.5);
  EXPECT_DOUBLE_EQ(c.fy, 262.5);
  EXPECT_DOUBLE_EQ(c.cx, 160.0);
  EXPECT_DOUBLE_EQ(c.cy, 120.0);
  o.sequences = 10;
  EXPECT_EQ(o.split_sequences("test"), (std::vector<int>{3, 6, 9}));
  EXPECT_EQ(o.split_sequences("train"), (std::vector<int>{1, 2, 4, 5, 7, 8, 10}));
  o.sequences = 2;  // automatic test split with fewer than three sequences: the last one
  EXPECT_EQ(o.split_sequences("test"), (std::vector<int>{2}));
  o.sequences = 12;
  o.test_sequences = {1, 12};
  EXPECT_EQ(o.split_sequences("test"), (std::vector<int>{1, 12}));
  EXPECT_EQ(o.split_sequences("train").size(), 10u);
}

TEST(Synth, SameSeedGivesIdenticalFilesForAnyThreadCount) {
  test::TempDir dir;
  SynthOptions o = tiny();
  o.threads = 1;
  write_synth_scene(o, output_to(dir.file("a")));
  o.threads = 2;
  write_synth_scene(o, output_to(dir.file("b")));
  o.seed = 2;
  write_synth_scene(o, output_to(dir.file("c")));
  const auto a = hash_tree(dir.file("a"));
  const auto b = hash_tree(dir.file("b"));
  const auto c = hash_tree(dir.file("c"));
  // frames x (colour, depth, pose) + 2 splits, intrinsics, synth.yaml, 2 previews
  EXPECT_EQ(a.size(), 2u * 20u * 3u + 6u);
  EXPECT_EQ(a, b);
  int differing = 0;
  for (const auto& [path, hash] : a) {
    if (c.count(path) && c.at(path) != hash) ++differing;
  }
  EXPECT_GT(differing, 100);  // every image and pose differs for another seed
}

TEST(Synth, DifferentSeedsGiveDifferentRooms) {
  SynthOptions o = tiny();
  o.shadows = false;
  const SynthScene a = make_synth_scene(o);
  o.seed = 7;
  const SynthScene b = make_synth_scene(o);
  EXPECT_GT((a.room.size - b.room.size).norm(), 0.01);
  EXPECT_GT((a.materials[a.room.materials[4]].a - b.materials[b.room.materials[4]].a).norm(), 1e-3);
  EXPECT_FALSE(a.boxes.empty());
  EXPECT_GT((a.boxes[0].centre - b.boxes[0].centre).norm(), 0.01);
}

TEST(Synth, SevenScenesLayoutReadsBackWithTheRightFramesSplitsIntrinsicsAndPoses) {
  test::TempDir dir;
  const SynthOptions o = tiny();
  const SynthSummary summary = write_synth_scene(o, output_to(dir.file("scene")));
  EXPECT_EQ(summary.train_frames, 20);
  EXPECT_EQ(summary.test_frames, 20);
  EXPECT_EQ(summary.frames_written, 40);
  EXPECT_TRUE(fs::exists(summary.contact_sheet));
  EXPECT_TRUE(fs::exists(summary.trajectory_plot));
  EXPECT_FALSE(fs::exists(dir.file("scene.incomplete")));

  DatasetOptions dataset;
  dataset.format = DatasetFormat::kSevenScenes;
  dataset.root = dir.file("scene");
  const SplitFrames train = read_split(dataset, "train");
  const SplitFrames test = read_split(dataset, "test");
  ASSERT_EQ(train.frames.size(), 20u);
  ASSERT_EQ(test.frames.size(), 20u);
  EXPECT_EQ(train.frames.front().name, "seq-01/frame-000000");
  EXPECT_EQ(test.frames.back().name, "seq-02/frame-000019");
  EXPECT_EQ(train.frames.front().camera, (Camera{52.5, 52.5, 32, 24, 64, 48}));
  EXPECT_TRUE(train.warnings.empty());

  const std::vector<SynthSequence> sequences = make_synth_trajectories(make_synth_scene(o));
  for (size_t f = 0; f < 20; ++f) {
    EXPECT_THAT(train.frames[f].world_from_cam,
                test::PoseNear(sequences[0].frames[f].world_from_cam, 1e-5, 1e-7));
    EXPECT_THAT(test.frames[f].world_from_cam,
                test::PoseNear(sequences[1].frames[f].world_from_cam, 1e-5, 1e-7));
    const cv::Mat colour = cv::imread(train.frames[f].image_path, cv::IMREAD_UNCHANGED);
    const cv::Mat depth = cv::imread(train.frames[f].depth_path, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(colour.type(), CV_8UC3);
    ASSERT_EQ(depth.type(), CV_16UC1);
    EXPECT_EQ(colour.size(), cv::Size(64, 48));
    EXPECT_EQ(depth.size(), cv::Size(64, 48));
  }
}

TEST(Synth, CambridgeLayoutReadsBackWithWorldToCameraQuaternions) {
  test::TempDir dir;
  SynthOptions o = tiny();
  o.format = SynthFormat::kCambridge;
  o.shadows = false;
  write_synth_scene(o, output_to(dir.file("scene")));
  EXPECT_TRUE(fs::exists(dir.file("scene/seq1/frame00001.png")));
  EXPECT_FALSE(fs::exists(dir.file("scene/TrainSplit.txt")));

  DatasetOptions dataset;
  dataset.format = DatasetFormat::kCambridge;
  dataset.root = dir.file("scene");
  dataset.camera = read_intrinsics_file(dir.file("scene/intrinsics.txt"));
  const SplitFrames train = read_split(dataset, "train");
  const SplitFrames test = read_split(dataset, "test");
  ASSERT_EQ(train.frames.size(), 20u);
  ASSERT_EQ(test.frames.size(), 20u);
  EXPECT_TRUE(train.warnings.empty()) << train.warnings.front();
  EXPECT_EQ(train.frames[4].name, "seq1/frame00005.png");
  EXPECT_FALSE(train.frames[4].image_path.empty());
  const std::vector<SynthSequence> sequences = make_synth_trajectories(make_synth_scene(o));
  for (size_t f = 0; f < 20; ++f) {
    EXPECT_THAT(test.frames[f].world_from_cam,
                test::PoseNear(sequences[1].frames[f].world_from_cam, 1e-5, 1e-7));
  }
}

// World points of the valid depth pixels of a frame read from disk: pixel centres back-projected
// with the intrinsics file and moved to world with the pose file.
std::vector<Eigen::Vector3d> world_points(const Frame& frame) {
  const cv::Mat depth = cv::imread(frame.depth_path, cv::IMREAD_UNCHANGED);
  std::vector<Eigen::Vector3d> points;
  for (int r = 0; r < depth.rows; ++r) {
    for (int c = 0; c < depth.cols; ++c) {
      const uint16_t mm = depth.at<uint16_t>(r, c);
      if (mm == 65535 || mm == 0) continue;
      points.push_back(frame.world_from_cam *
                       frame.camera.backproject(c + 0.5, r + 0.5, mm / 1000.0));
    }
  }
  return points;
}

TEST(Synth, DepthAndPosePutEveryPixelOfAnEmptyRoomOnItsWalls) {
  test::TempDir dir;
  SynthOptions o = tiny();
  o.furniture = 0;
  o.small_objects = 0;
  o.windows = 0;
  o.shadows = false;
  write_synth_scene(o, output_to(dir.file("scene")));
  const Eigen::Vector3d size = make_synth_scene(o).room.size.cast<double>();
  DatasetOptions dataset;
  dataset.root = dir.file("scene");
  constexpr double kTolerance = 0.002;  // m: 1 mm depth steps, float ray casting
  size_t points = 0;
  size_t floor = 0;
  for (const std::string split : {"train", "test"}) {
    for (const Frame& frame : read_split(dataset, split).frames) {
      for (const Eigen::Vector3d& p : world_points(frame)) {
        double boundary = 1e9;
        for (int a = 0; a < 3; ++a)
          boundary = std::min({boundary, std::abs(p[a]), std::abs(p[a] - size[a])});
        ASSERT_LT(boundary, kTolerance) << frame.name << ": point " << p.transpose()
                                        << " is not on the room's walls, floor or ceiling";
        if (std::abs(p.z()) < kTolerance) ++floor;
        ++points;
      }
    }
  }
  EXPECT_EQ(points, 40u * 64u * 48u);  // a closed room: every pixel has a depth
  // The floor is seen, at z = 0. How much of it depends on the random paths' pitch, which a
  // compiler's floating-point contraction can move (gcc's build sees ~8% floor pixels, clang's
  // sanitizer build ~0.4%), so the bound only asks that it is seen.
  EXPECT_GT(floor, points / 1000);
}

TEST(Synth, DepthAndPoseKeepEveryPointOfAFurnishedRoomInsideIt) {
  test::TempDir dir;
  SynthOptions o = tiny();
  o.windows = 0;
  o.shadows = false;
  write_synth_scene(o, output_to(dir.file("scene")));
  const Eigen::Vector3d size = make_synth_scene(o).room.size.cast<double>();
  DatasetOptions dataset;
  dataset.root = dir.file("scene");
  size_t inside = 0;
  size_t total = 0;
  for (const Frame& frame : read_split(dataset, "train").frames) {
    for (const Eigen::Vector3d& p : world_points(frame)) {
      const bool in_room = (p.array() > -0.002).all() && (p.array() < size.array() + 0.002).all();
      ASSERT_TRUE(in_room) << frame.name << ": " << p.transpose();
      bool on_boundary = false;
      for (int a = 0; a < 3; ++a)
        on_boundary |= std::abs(p[a]) < 0.002 || std::abs(p[a] - size[a]) < 0.002;
      inside += on_boundary ? 0 : 1;
      ++total;
    }
  }
  EXPECT_GT(inside, total / 50);  // the furniture is seen
}

struct WarpStats {
  size_t in_view = 0;     // warped into b's image
  size_t consistent = 0;  // ... and b's depth agrees (visible, not occluded)
  size_t matched = 0;     // ... and the colours agree
};

// Warps every valid pixel of a into b by a's depth and the poses, compares with b's depth and
// its colour (bilinear at the projected point).
void warp(const Frame& a, const Frame& b, const Rigid3& world_from_b, WarpStats* stats) {
  const cv::Mat colour_a = cv::imread(a.image_path, cv::IMREAD_COLOR);
  const cv::Mat colour_b = cv::imread(b.image_path, cv::IMREAD_COLOR);
  const cv::Mat depth_a = cv::imread(a.depth_path, cv::IMREAD_UNCHANGED);
  const cv::Mat depth_b = cv::imread(b.depth_path, cv::IMREAD_UNCHANGED);
  const Rigid3 b_from_a = world_from_b.inverse() * a.world_from_cam;
  for (int r = 0; r < depth_a.rows; ++r) {
    for (int c = 0; c < depth_a.cols; ++c) {
      const uint16_t mm = depth_a.at<uint16_t>(r, c);
      if (mm == 65535) continue;
      const Eigen::Vector3d in_b = b_from_a * a.camera.backproject(c + 0.5, r + 0.5, mm / 1000.0);
      if (in_b.z() < 0.05) continue;
      const Eigen::Vector2d uv = b.camera.project(in_b);
      const double x = uv.x() - 0.5;  // pixel centres at integer + 0.5
      const double y = uv.y() - 0.5;
      const int x0 = static_cast<int>(std::floor(x));
      const int y0 = static_cast<int>(std::floor(y));
      if (x0 < 0 || y0 < 0 || x0 + 1 >= depth_b.cols || y0 + 1 >= depth_b.rows) continue;
      ++stats->in_view;
      const uint16_t mm_b =
          depth_b.at<uint16_t>(static_cast<int>(uv.y()), static_cast<int>(uv.x()));
      if (mm_b == 65535 || std::abs(mm_b / 1000.0 - in_b.z()) > 0.02 + 0.03 * in_b.z()) continue;
      ++stats->consistent;
      const double tx = x - x0;
      const double ty = y - y0;
      const cv::Vec3d pb = cv::Vec3d(colour_b.at<cv::Vec3b>(y0, x0)) * (1 - tx) * (1 - ty) +
                           cv::Vec3d(colour_b.at<cv::Vec3b>(y0, x0 + 1)) * tx * (1 - ty) +
                           cv::Vec3d(colour_b.at<cv::Vec3b>(y0 + 1, x0)) * (1 - tx) * ty +
                           cv::Vec3d(colour_b.at<cv::Vec3b>(y0 + 1, x0 + 1)) * tx * ty;
      const cv::Vec3b& pa = colour_a.at<cv::Vec3b>(r, c);
      double diff = 0;
      for (int k = 0; k < 3; ++k) diff = std::max(diff, std::abs(pa[k] - pb[k]));
      if (diff <= 30) ++stats->matched;
    }
  }
}

TEST(Synth, PixelsWarpedByDepthAndPoseMatchInColour) {
  test::TempDir dir;
  SynthOptions o = tiny();
  o.width = 128;
  o.height = 96;
  o.frames_per_sequence = 30;
  o.noise = 0;  // view-dependent effects off; the shading is Lambertian
  o.vignetting = 0;
  o.exposure_jitter = 0;
  write_synth_scene(o, output_to(dir.file("scene")));
  DatasetOptions dataset;
  dataset.root = dir.file("scene");
  const SplitFrames train = read_split(dataset, "train");
  WarpStats stats, wrong;
  for (size_t i = 0; i + 3 < train.frames.size(); i += 5) {
    const Frame& a = train.frames[i];
    const Frame& b = train.frames[i + 3];
    warp(a, b, b.world_from_cam, &stats);
    // Control: b's pose off by 3 degrees about its y axis.
    const Rigid3 turned(
        b.world_from_cam.rotation *
            Eigen::Quaterniond(Eigen::AngleAxisd(3.0 * M_PI / 180, Eigen::Vector3d::UnitY())),
        b.world_from_cam.translation);
    warp(a, b, turned, &wrong);
  }
  ASSERT_GT(stats.in_view, 10000u);
  const double consistent = static_cast<double>(stats.consistent) / stats.in_view;
  const double matched = static_cast<double>(stats.matched) / stats.consistent;
  EXPECT_GT(consistent, 0.85);  // depth agrees where visible
  EXPECT_GT(matched, 0.9) << stats.matched << " of " << stats.consistent
                          << " warped pixels match in colour";
  EXPECT_LT(static_cast<double>(wrong.matched) / wrong.consistent, matched - 0.1);
}

TEST(Synth, SkyThroughAWindowHasNoDepthAndTheDepthRangeIsApplied) {
  SynthOptions o = tiny();
  o.furniture = 0;
  o.small_objects = 0;
  o.posters = 0;
  o.windows = 1;
  o.shadows = false;
  const SynthScene scene = make_synth_scene(o);
  const SynthDecal* window = nullptr;
  for (const SynthDecal& d : scene.decals) {
    if (scene.materials[d.material].kind == SynthMaterial::Kind::kSky) window = &d;
  }
  ASSERT_NE(window, nullptr);
  const Eigen::Vector2d mid = (window->min + window->max).cast<double>() / 2;
  const Eigen::Vector3d size = scene.room.size.cast<double>();
  Eigen::Vector3d point, normal;
  switch (window->face) {
    case 0:
      point = {0, mid.x(), mid.y()};
      normal = {1, 0, 0};
      break;
    case 1:
      point = {size.x(), mid.x(), mid.y()};
      normal = {-1, 0, 0};
      break;
    case 2:
      point = {mid.x(), 0, mid.y()};
      normal = {0, 1, 0};
      break;
    default:
      point = {mid.x(), size.y(), mid.y()};
      normal = {0, -1, 0};
      break;
  }
  // A camera 1.6 m in front of the window looking at it (OpenCV axes: x right, y down, z forward).
  const Eigen::Vector3d forward = -normal;
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ());
  Eigen::Matrix3d rotation;
  rotation << right, forward.cross(right), forward;
  const Rigid3 world_from_cam(Eigen::Quaterniond(rotation), point + 1.6 * normal);
  const SynthRender render = render_synth_frame(scene, world_from_cam);
  EXPECT_EQ(render.depth[24 * 64 + 32], kSynthNoDepth);  // the image centre sees the sky
  int bright = 0;
  for (int k = 0; k < 3; ++k) bright += render.rgb[3 * (24 * 64 + 32) + k];
  EXPECT_GT(bright, 60);
  // The window's wall is perpendicular to the optical axis 1.6 m away and is the farthest
  // surface in view, so every other pixel is at z-depth 1.6 m (the wall) or nearer.
  int on_wall = 0;
  for (uint16_t mm : render.depth) {
    EXPECT_TRUE(mm == kSynthNoDepth || mm <= 1600);
    on_wall += mm == 1600;
  }
  EXPECT_GT(on_wall, 0);

  o.near = 1.0;
  o.far = 1.59;
  const SynthRender clipped = render_synth_frame(make_synth_scene(o), world_from_cam);
  for (uint16_t mm : clipped.depth) EXPECT_TRUE(mm == kSynthNoDepth || (mm >= 1000 && mm <= 1590));
}

TEST(Synth, TrajectoriesAreSmoothFreeUprightAndVaried) {
  SynthOptions o;  // the default scene's paths (no rendering)
  o.shadows = false;
  const SynthScene scene = make_synth_scene(o);
  const std::vector<SynthSequence> sequences = make_synth_trajectories(scene);
  ASSERT_EQ(sequences.size(), 40u);
  bool pure_rotation = false;
  bool close_up = false;
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  int quadrants = 0;
  for (const SynthSequence& sequence : sequences) {
    EXPECT_EQ(sequence.frames.size(), 75u);
    EXPECT_EQ(sequence.test, sequence.number % 3 == 0);
    int still = 0;
    double turned = 0;
    for (size_t f = 0; f < sequence.frames.size(); ++f) {
      const Rigid3& pose = sequence.frames[f].world_from_cam;
      ASSERT_TRUE(scene.is_free(pose.translation, 0.15))
          << "seq " << sequence.number << " frame " << f;
      EXPECT_LT(pose.rotation_matrix().col(1).z(), 0.0);  // the camera's y (down) points down
      lo = lo.cwiseMin(pose.translation.head<2>());
      hi = hi.cwiseMax(pose.translation.head<2>());
      const Eigen::Vector3d view = pose.rotation_matrix().col(2);
      quadrants |= 1 << ((view.x() > 0 ? 1 : 0) + (view.y() > 0 ? 2 : 0));
      for (const SynthPointOfInterest& poi : scene.points_of_interest) {
        if (poi.normal.squaredNorm() > 0 && (poi.position - pose.translation).norm() < 1.0)
          close_up = true;
      }
      if (f == 0) continue;
      const Rigid3& previous = sequence.frames[f - 1].world_from_cam;
      const double step = (pose.translation - previous.translation).norm();
      const double angle = angular_distance_deg(pose, previous);
      EXPECT_LT(step, 0.15);
      EXPECT_LT(angle, 12.0);
      if (step < 1e-9) {
        ++still;
        turned += angle;
        if (still >= 10 && turned > 20.0) pure_rotation = true;
      } else {
        still = 0;
        turned = 0;
      }
    }
  }
  EXPECT_TRUE(pure_rotation) << "no sequence turns on the spot";
  EXPECT_TRUE(close_up) << "no frame is within 1 m of a poster, door or window";
  EXPECT_EQ(quadrants, 15) << "views do not cover all directions";
  EXPECT_GT(hi.x() - lo.x(), 0.5 * scene.room.size.x());
  EXPECT_GT(hi.y() - lo.y(), 0.5 * scene.room.size.y());
}

TEST(Synth, RefusesANonEmptyOutputDirectoryUnlessForcedOntoAnEarlierScene) {
  test::TempDir dir;
  SynthOptions o = tiny();
  o.shadows = false;
  o.frames_per_sequence = 4;
  const std::string out = dir.file("out");
  test::write_file(out + "/keep.txt", "mine");
  try {
    write_synth_scene(o, output_to(out));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not empty; use --force"), std::string::npos) << e.what();
  }
  try {
    write_synth_scene(o, output_to(out, true));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not written by rpr synth"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(fs::exists(out + "/keep.txt"));
  EXPECT_FALSE(fs::exists(out + ".incomplete"));

  const std::string scene = dir.file("scene");
  fs::create_directories(scene);  // an empty directory is fine
  write_synth_scene(o, output_to(scene));
  test::write_file(scene + "/stray.txt", "old");
  EXPECT_THROW(write_synth_scene(o, output_to(scene)), InputError);
  o.frames_per_sequence = 3;
  write_synth_scene(o, output_to(scene, true));  // replaces the earlier scene
  EXPECT_FALSE(fs::exists(scene + "/stray.txt"));
  EXPECT_FALSE(fs::exists(scene + "/seq-01/frame-000003.pose.txt"));
  EXPECT_TRUE(fs::exists(scene + "/seq-01/frame-000002.pose.txt"));

  // A staging directory left by an interrupted run is cleared; a foreign one is not touched.
  test::write_file(dir.file("fresh.incomplete/.rpr_synth_incomplete"), "");
  EXPECT_NO_THROW(write_synth_scene(o, output_to(dir.file("fresh"))));
  test::write_file(dir.file("other.incomplete/data.txt"), "");
  EXPECT_THROW(write_synth_scene(o, output_to(dir.file("other"))), InputError);
  EXPECT_TRUE(fs::exists(dir.file("other.incomplete/data.txt")));
}

TEST(Synth, PreviewOnlyWritesThePreviews) {
  test::TempDir dir;
  SynthOptions o = tiny();
  o.shadows = false;
  SynthOutputOptions output = output_to(dir.file("preview"));
  output.preview_only = true;
  const SynthSummary summary = write_synth_scene(o, output);
  EXPECT_EQ(summary.frames_written, 0);
  const cv::Mat sheet = cv::imread(summary.contact_sheet, cv::IMREAD_COLOR);
  const cv::Mat plot = cv::imread(summary.trajectory_plot, cv::IMREAD_COLOR);
  EXPECT_GT(sheet.cols, 4 * 64);    // a grid of 4 columns of enlarged thumbnails
  EXPECT_GT(plot.cols, plot.rows);  // two panels side by side
  EXPECT_FALSE(fs::exists(dir.file("preview/seq-01")));
  EXPECT_TRUE(fs::exists(dir.file("preview/synth.yaml")));
}

}  // namespace
}  // namespace rpr
