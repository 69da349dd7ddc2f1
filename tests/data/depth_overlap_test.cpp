#include "data/depth_overlap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "data/pair_compare.h"
#include "data/pair_mining.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;

// 64 x 48 pixels, f = 32: the image spans x/z in [-1, 1) and y/z in [-0.75, 0.75).
Camera small_camera() {
  Camera c;
  c.fx = c.fy = 32;
  c.cx = 32;
  c.cy = 24;
  c.width = 64;
  c.height = 48;
  return c;
}

Rigid3 at_position(double x, double y, double z) {
  return Rigid3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(x, y, z));
}

// Depth (mm) of the wall z_world = wall seen by a camera, by intersecting each pixel-centre ray
// with the plane; 0 where the ray misses it.
std::vector<uint16_t> wall_depth(const Camera& c, const Rigid3& world_from_cam, double wall) {
  std::vector<uint16_t> depth(size_t(c.width) * c.height, 0);
  const Eigen::Matrix3d r = world_from_cam.rotation_matrix();
  for (int v = 0; v < c.height; ++v) {
    for (int u = 0; u < c.width; ++u) {
      const Eigen::Vector3d ray((u + 0.5 - c.cx) / c.fx, (v + 0.5 - c.cy) / c.fy, 1.0);
      const double along = (r * ray).z();
      if (std::abs(along) < 1e-12) continue;
      const double t = (wall - world_from_cam.translation.z()) / along;  // = camera z
      if (t > 0) depth[size_t(v) * c.width + u] = static_cast<uint16_t>(std::lround(t * 1000));
    }
  }
  return depth;
}

DepthFrame wall_frame(const Rigid3& pose, double wall, int downsample = 1,
                      const Camera& camera = small_camera()) {
  const std::vector<uint16_t> depth = wall_depth(camera, pose, wall);
  return make_depth_frame(depth.data(), camera.width, camera.height, camera, pose, downsample);
}

DepthOverlapOptions exact_options() {
  DepthOverlapOptions o;
  o.downsample = 1;
  o.stride = 1;
  return o;
}

TEST(DepthOverlap, FrameWithItselfIsOne) {
  for (int downsample : {1, 4}) {
    DepthOverlapOptions o;
    o.downsample = downsample;
    o.stride = downsample == 1 ? 1 : 2;
    const Rigid3 pose = test::random_pose();
    std::vector<uint16_t> depth = wall_depth(small_camera(), Rigid3(), 2.0);
    for (size_t i = 0; i < depth.size(); i += 7) depth[i] = 0;       // invalid
    for (size_t i = 3; i < depth.size(); i += 11) depth[i] = 65535;  // no surface
    const DepthFrame frame =
        make_depth_frame(depth.data(), 64, 48, small_camera(), pose, downsample);
    EXPECT_DOUBLE_EQ(DepthOverlap(o).directed(frame, frame), 1.0) << "downsample " << downsample;
  }
}

TEST(DepthOverlap, SidewaysShiftHandChecked) {
  // Wall at z = 2; b is 1 m to the right. a's pixel column u lands at u - 32 * 1 / 2 = u - 16
  // in b, so the 48 columns u >= 16 of 64 are seen: 0.75 (all rows).
  const DepthFrame a = wall_frame(at_position(0, 0, 0), 2.0);
  const DepthFrame b = wall_frame(at_position(1, 0, 0), 2.0);
  EXPECT_DOUBLE_EQ(DepthOverlap(exact_options()).directed(a, b), 0.75);
  EXPECT_DOUBLE_EQ(DepthOverlap(exact_options()).directed(b, a), 0.75);
  // The pair score (anchor, query) is the fraction of the query that the anchor sees.
  EXPECT_DOUBLE_EQ(DepthOverlap(exact_options()).score(b, a), 0.75);
  // Cached at 1/4 with stride 2: samples at columns 2, 10, ..., 58; those >= 16 are 6 of 8.
  DepthOverlapOptions coarse;
  const DepthFrame a4 = wall_frame(at_position(0, 0, 0), 2.0, 4);
  const DepthFrame b4 = wall_frame(at_position(1, 0, 0), 2.0, 4);
  EXPECT_DOUBLE_EQ(DepthOverlap(coarse).directed(a4, b4), 0.75);
}

TEST(DepthOverlap, MovingAwayHandChecked) {
  // b is 1 m behind a, both facing the wall at z = 2. Everything a sees (|x| <= 2 at the wall)
  // is inside b's wider view; of b's view (|x| <= 3, |y| <= 2.25), a sees |x| < 2, |y| < 1.5:
  // columns 11..52 (42 of 64) and rows 8..39 (32 of 48) = 1344 / 3072 = 0.4375.
  const DepthFrame a = wall_frame(at_position(0, 0, 0), 2.0);
  const DepthFrame b = wall_frame(at_position(0, 0, -1), 2.0);
  EXPECT_DOUBLE_EQ(DepthOverlap(exact_options()).directed(a, b), 1.0);
  EXPECT_DOUBLE_EQ(DepthOverlap(exact_options()).directed(b, a), 0.4375);
  EXPECT_DOUBLE_EQ(DepthOverlap(exact_options(), OverlapSymmetry::kNone).score(a, b), 0.4375);
  EXPECT_DOUBLE_EQ(DepthOverlap(exact_options(), OverlapSymmetry::kMean).score(a, b), 0.71875);
  EXPECT_DOUBLE_EQ(DepthOverlap(exact_options(), OverlapSymmetry::kMin).score(a, b), 0.4375);
}

TEST(DepthOverlap, OrderingAgreesWithFrustumOverlapForACameraMovingAway) {
  OverlapOptions frustum_options = OverlapOptions::indoor();
  frustum_options.frustum.far = 4.0;
  const FrustumOverlap frustum(frustum_options);
  const DepthOverlap depth(exact_options());
  const Rigid3 anchor_pose = at_position(0, 0, 0);
  const DepthFrame anchor = wall_frame(anchor_pose, 2.5);
  const PreparedCamera anchor_cam = frustum.prepare(small_camera(), anchor_pose);
  double last_depth = 2.0, last_frustum = 2.0;
  for (int k = 0; k < 5; ++k) {
    const Rigid3 query_pose = at_position(0, 0, -0.3 * k);
    const double d = depth.score(anchor, wall_frame(query_pose, 2.5));
    const double f = frustum.score(anchor_cam, frustum.prepare(small_camera(), query_pose));
    EXPECT_LT(d, last_depth) << "step " << k;
    EXPECT_LT(f, last_frustum) << "step " << k;
    // The area ratio of the two views of the wall: (2.5 / (2.5 + 0.3 k))^2.
    EXPECT_NEAR(d, std::pow(2.5 / (2.5 + 0.3 * k), 2), 0.04) << "step " << k;
    last_depth = d;
    last_frustum = f;
  }
}

TEST(DepthOverlap, OcclusionAndFreeSpaceAreNotSeen) {
  // Same pose, but b sees something else in its left half: an occluder at 1 m (a's wall
  // points are hidden behind it) or a surface at 3 m (a's points would float in b's free space).
  const Rigid3 pose = at_position(0, 0, 0);
  const DepthFrame a = wall_frame(pose, 2.0);
  for (uint16_t left : {uint16_t(1000), uint16_t(3000)}) {
    std::vector<uint16_t> depth = wall_depth(small_camera(), pose, 2.0);
    for (int v = 0; v < 48; ++v) {
      for (int u = 0; u < 32; ++u) depth[v * 64 + u] = left;
    }
    const DepthFrame b = make_depth_frame(depth.data(), 64, 48, small_camera(), pose, 1);
    EXPECT_DOUBLE_EQ(DepthOverlap(exact_options()).directed(a, b), 0.5) << left << " mm";
  }
}

TEST(DepthOverlap, AbsoluteAndRelativeTolerance) {
  // b's left half reads 2.08 m where a's wall is at 2 m: outside 5 cm, inside 5 % of 2.08 m.
  const Rigid3 pose = at_position(0, 0, 0);
  const DepthFrame a = wall_frame(pose, 2.0);
  std::vector<uint16_t> depth = wall_depth(small_camera(), pose, 2.0);
  for (int v = 0; v < 48; ++v) {
    for (int u = 0; u < 32; ++u) depth[v * 64 + u] = 2080;
  }
  const DepthFrame b = make_depth_frame(depth.data(), 64, 48, small_camera(), pose, 1);
  DepthOverlapOptions absolute = exact_options();
  absolute.abs_tolerance = 0.05;
  absolute.rel_tolerance = 0.0;
  EXPECT_DOUBLE_EQ(DepthOverlap(absolute).directed(a, b), 0.5);
  DepthOverlapOptions relative = exact_options();
  relative.abs_tolerance = 0.0;
  relative.rel_tolerance = 0.05;
  EXPECT_DOUBLE_EQ(DepthOverlap(relative).directed(a, b), 1.0);
}

TEST(DepthOverlap, NothingValidOrBehindScoresZero) {
  const Rigid3 pose = at_position(0, 0, 0);
  const DepthFrame a = wall_frame(pose, 2.0);
  const std::vector<uint16_t> empty(64 * 48, 65535);
  const DepthFrame none = make_depth_frame(empty.data(), 64, 48, small_camera(), pose, 1);
  EXPECT_EQ(DepthOverlap(exact_options()).directed(a, none), 0.0);
  EXPECT_EQ(DepthOverlap(exact_options()).directed(none, a), 0.0);
  // Turned around: a's wall is behind b.
  const Rigid3 turned(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY())),
                      Eigen::Vector3d::Zero());
  const DepthFrame back = wall_frame(turned, -2.0);
  EXPECT_EQ(DepthOverlap(exact_options()).directed(a, back), 0.0);
}

TEST(DepthOverlapOptions, CheckNamesTheField) {
  DepthOverlapOptions o;
  o.stride = 0;
  try {
    o.check();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("stride"));
  }
  o = DepthOverlapOptions();
  o.abs_tolerance = o.rel_tolerance = 0;
  EXPECT_THROW(o.check(), ConfigError);
  o = DepthOverlapOptions();
  o.downsample = 0;
  EXPECT_THROW(o.check(), ConfigError);
}

// Frames with depth maps written as 16-bit PNGs, optionally at a lower resolution than the
// colour camera (the loader scales the intrinsics).
Frame depth_file_frame(const TempDir& dir, const std::string& name, const Rigid3& pose, double wall,
                       int depth_scale = 1) {
  Frame f;
  f.name = name;
  f.world_from_cam = pose;
  f.camera = small_camera();
  Camera depth_camera = small_camera();
  depth_camera.fx /= depth_scale;
  depth_camera.fy /= depth_scale;
  depth_camera.cx /= depth_scale;
  depth_camera.cy /= depth_scale;
  depth_camera.width /= depth_scale;
  depth_camera.height /= depth_scale;
  std::vector<uint16_t> depth = wall_depth(depth_camera, pose, wall);
  cv::Mat image(depth_camera.height, depth_camera.width, CV_16UC1, depth.data());
  f.depth_path = dir.file(name + ".depth.png");
  EXPECT_TRUE(cv::imwrite(f.depth_path, image));
  return f;
}

TEST(DepthFrames, LoadedFromPngWithScaledIntrinsics) {
  TempDir dir;
  for (int scale : {1, 2}) {
    const Frame a =
        depth_file_frame(dir, "a" + std::to_string(scale), at_position(0, 0, 0), 2.0, scale);
    const Frame b =
        depth_file_frame(dir, "b" + std::to_string(scale), at_position(1, 0, 0), 2.0, scale);
    const std::vector<DepthFrame> frames = load_depth_frames({a, b}, exact_options(), 2);
    EXPECT_EQ(frames[0].camera.width, 64 / scale);
    EXPECT_DOUBLE_EQ(frames[0].camera.fx, 32.0 / scale);
    EXPECT_DOUBLE_EQ(DepthOverlap(exact_options()).directed(frames[0], frames[0]), 1.0);
    EXPECT_DOUBLE_EQ(DepthOverlap(exact_options()).directed(frames[0], frames[1]), 0.75);
  }
  DepthOverlapOptions focal = exact_options();
  focal.focal = 40;
  const DepthFrame f = load_depth_frame(depth_file_frame(dir, "c", Rigid3(), 2.0), focal);
  EXPECT_DOUBLE_EQ(f.camera.fx, 40.0);
  EXPECT_DOUBLE_EQ(f.camera.cx, 32.0);
}

TEST(DepthFrames, MissingOrTruncatedDepthNamesFrameAndFile) {
  TempDir dir;
  Frame f = depth_file_frame(dir, "seq-01-frame-000007", Rigid3(), 2.0);
  std::filesystem::resize_file(f.depth_path, std::filesystem::file_size(f.depth_path) / 2);
  try {
    load_depth_frame(f, DepthOverlapOptions());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("seq-01-frame-000007"));
    EXPECT_THAT(e.what(), testing::HasSubstr(f.depth_path));
  }
  f.depth_path.clear();
  try {
    load_depth_frame(f, DepthOverlapOptions());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("has no depth map"));
  }
}

TEST(DepthMining, ScoresCulledPairsAndAgreesWithFrustumOrdering) {
  TempDir dir;
  std::vector<Frame> frames;
  for (int k = 0; k < 5; ++k) {
    frames.push_back(
        depth_file_frame(dir, "near" + std::to_string(k), at_position(0, 0, -0.3 * k), 2.5));
  }
  frames.push_back(depth_file_frame(dir, "far_away", at_position(100, 0, 0), 2.5));
  PairMiningOptions options;
  options.overlap.frustum.far = 4.0;
  options.method = OverlapMethod::kDepth;
  options.depth = exact_options();
  options.threads = 2;
  PairMiningStats stats;
  const std::vector<PairRecord> depth_pairs = mine_pairs(frames, frames, true, options, &stats);
  EXPECT_EQ(stats.scored_pairs, 20u);  // the far-away frame is culled by the sphere test
  const DepthOverlap reference(exact_options());
  const std::vector<DepthFrame> loaded = load_depth_frames(frames, exact_options(), 1);
  ASSERT_EQ(depth_pairs.size(), 20u);
  for (const PairRecord& p : depth_pairs) {
    EXPECT_LT(p.anchor, 5u);
    EXPECT_LT(p.query, 5u);
    EXPECT_FLOAT_EQ(p.score,
                    static_cast<float>(reference.score(loaded[p.anchor], loaded[p.query])));
  }
  // The sidecar records the method and its parameters.
  DatasetOptions dataset;
  dataset.root = dir.path();
  SplitFrames split;
  split.split = "train";
  split.frames = frames;
  PairSet depth_set = make_pair_set(dataset, split, split, options, depth_pairs, stats);
  write_pair_set(dir.file("depth.npy"), depth_set);
  const PairSet back = read_pair_set(dir.file("depth.npy"));
  EXPECT_EQ(back.info.method, "depth");
  EXPECT_TRUE(back.info.depth == options.depth);

  options.method = OverlapMethod::kFrustum;
  PairSet frustum_set = make_pair_set(dataset, split, split, options,
                                      mine_pairs(frames, frames, true, options, &stats), stats);
  const PairComparison c = compare_pair_sets(frustum_set, depth_set, "frustum", "depth");
  EXPECT_EQ(c.both, 20u);
  EXPECT_GT(c.spearman_both, 0.9);  // ties: depth scores 1 wherever the anchor is behind
  EXPECT_GT(c.pearson_both, 0.9);

  // A frame without depth is an error naming it.
  frames[1].depth_path.clear();
  options.method = OverlapMethod::kDepth;
  try {
    mine_pairs(frames, frames, true, options, &stats);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("near1"));
  }
  EXPECT_THROW(parse_overlap_method("volume"), ConfigError);
}

}  // namespace
}  // namespace rpr
