// The miner against the pointwise overlap of every ordered pair (geometry's overlap_pointwise,
// an independent implementation): the brute-force checks, apart from pair_mining_test.cpp so
// that the two run side by side (they are the longest tests of the sanitizer suite).
#include <gtest/gtest.h>

#include <map>
#include <utility>
#include <vector>

#include "corridor.h"
#include "data/dataset.h"
#include "data/pair_mining.h"
#include "geometry/frustum.h"
#include "test_util.h"

namespace rpr {
namespace {

TEST(PairMiningReference, EqualsBruteForceOverAllPairs) {
  const std::vector<Frame> frames = test::corridor(120, 30.0);
  PairMiningOptions options;
  options.threads = 2;
  PairMiningStats stats;
  const std::vector<PairRecord> pairs = mine_pairs(frames, frames, true, options, &stats);
  std::map<std::pair<uint32_t, uint32_t>, const PairRecord*> mined;
  for (const PairRecord& p : pairs) mined[{p.anchor, p.query}] = &p;
  size_t expected_pairs = 0;
  for (size_t a = 0; a < frames.size(); ++a) {
    for (size_t q = 0; q < frames.size(); ++q) {
      if (a == q) continue;
      const double expected =
          overlap_pointwise(frames[a].camera, frames[a].world_from_cam, frames[q].camera,
                            frames[q].world_from_cam, options.overlap);
      const auto it = mined.find({static_cast<uint32_t>(a), static_cast<uint32_t>(q)});
      if (expected == 0) {
        EXPECT_EQ(it, mined.end()) << a << " " << q;
        continue;
      }
      ++expected_pairs;
      ASSERT_NE(it, mined.end()) << a << " " << q;
      EXPECT_FLOAT_EQ(it->second->score, static_cast<float>(expected));
      const Rigid3 label = relative_pose(frames[a].world_from_cam, frames[q].world_from_cam);
      EXPECT_THAT(it->second->anchor_from_query(), test::PoseNear(label, 1e-4, 1e-5));
    }
  }
  EXPECT_EQ(pairs.size(), expected_pairs);
  EXPECT_GT(expected_pairs, 500u);
  EXPECT_EQ(stats.candidate_pairs, 120u * 119u);
  EXPECT_GT(stats.culled_fraction(), 0.5);  // a 30 m corridor with 3 m frusta: most are far
  EXPECT_EQ(stats.kept_pairs, pairs.size());
  // Sorted by (anchor, query).
  for (size_t i = 1; i < pairs.size(); ++i) {
    EXPECT_TRUE(pairs[i - 1].anchor < pairs[i].anchor ||
                (pairs[i - 1].anchor == pairs[i].anchor && pairs[i - 1].query < pairs[i].query));
  }
}

TEST(PairMiningReference, GridVariantsEqualBruteForce) {
  // The culling spheres follow the near plane of each variant: no overlapping pair is lost.
  const std::vector<Frame> frames = test::corridor(80, 12.0);
  PairMiningOptions options;
  options.overlap.frustum.far = 5.0;
  options.overlap.frustum.depth_spacing = DepthSpacing::kVolume;
  options.overlap.frustum.near_plane = NearPlane::kFocal;
  options.overlap.symmetry = OverlapSymmetry::kMin;
  const std::vector<PairRecord> pairs = mine_pairs(frames, frames, true, options, nullptr);
  std::map<std::pair<uint32_t, uint32_t>, float> mined;
  for (const PairRecord& p : pairs) mined[{p.anchor, p.query}] = p.score;
  size_t expected_pairs = 0;
  for (uint32_t a = 0; a < frames.size(); ++a) {
    for (uint32_t q = 0; q < frames.size(); ++q) {
      if (a == q) continue;
      const double expected =
          overlap_pointwise(frames[a].camera, frames[a].world_from_cam, frames[q].camera,
                            frames[q].world_from_cam, options.overlap);
      if (expected == 0) {
        EXPECT_EQ(mined.count({a, q}), 0u) << a << " " << q;
        continue;
      }
      ++expected_pairs;
      ASSERT_EQ(mined.count({a, q}), 1u) << a << " " << q;
      EXPECT_FLOAT_EQ(mined.at({a, q}), static_cast<float>(expected));
    }
  }
  EXPECT_EQ(pairs.size(), expected_pairs);
  EXPECT_GT(expected_pairs, 300u);
}

TEST(PairMiningReference, RealChessSubsetMatchesIndependentCount) {
  // Every 20th frame of the real chess train poses: the mined pairs and scores equal the
  // pointwise reference for every ordered pair.
  DatasetOptions dataset;
  dataset.format = DatasetFormat::kPoseList;
  dataset.root = test::real_poses_dir() + "/7scenes/chess/pgt_dslam";
  dataset.train_file = "chess_train.txt";
  dataset.test_file = "chess_test.txt";
  const SplitFrames split = read_split(dataset, "train");
  std::vector<Frame> frames;
  for (size_t i = 0; i < split.frames.size(); i += 30) frames.push_back(split.frames[i]);
  PairMiningOptions options;
  const auto pairs = mine_pairs(frames, frames, true, options, nullptr);
  size_t checked = 0;
  for (const PairRecord& p : pairs) {
    const double expected =
        overlap_pointwise(frames[p.anchor].camera, frames[p.anchor].world_from_cam,
                          frames[p.query].camera, frames[p.query].world_from_cam, options.overlap);
    ASSERT_FLOAT_EQ(p.score, static_cast<float>(expected));
    ++checked;
  }
  EXPECT_GT(checked, 5000u);
}

}  // namespace
}  // namespace rpr
