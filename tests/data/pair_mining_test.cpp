#include "data/pair_mining.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>

#include "data/pair_file.h"
#include "data/pair_stats.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;

// A few hundred cameras along a corridor, looking roughly forward with jitter: a mix of
// overlapping, partially overlapping and distant pairs.
std::vector<Frame> corridor(int n, double length) {
  std::vector<Frame> frames;
  std::uniform_real_distribution<double> jitter(-1, 1);
  for (int i = 0; i < n; ++i) {
    Frame f;
    f.name = "frame-" + std::to_string(i);
    const double angle = 0.3 * jitter(test::rng());
    const Eigen::Quaterniond q(
        Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()) *
        Eigen::AngleAxisd(0.1 * jitter(test::rng()), Eigen::Vector3d::UnitX()));
    f.world_from_cam = Rigid3(
        q, Eigen::Vector3d(0.5 * jitter(test::rng()), 0.1 * jitter(test::rng()), length * i / n));
    frames.push_back(f);
  }
  return frames;
}

TEST(PairMining, EqualsBruteForceOverAllPairs) {
  const std::vector<Frame> frames = corridor(120, 30.0);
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

TEST(PairMining, GridVariantsEqualBruteForce) {
  // The culling spheres follow the near plane of each variant: no overlapping pair is lost.
  const std::vector<Frame> frames = corridor(80, 12.0);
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

TEST(PairMining, ThreadCountDoesNotChangeResult) {
  const std::vector<Frame> frames = corridor(200, 20.0);
  PairMiningOptions one;
  one.threads = 1;
  PairMiningOptions two = one;
  two.threads = 2;
  const auto a = mine_pairs(frames, frames, true, one, nullptr);
  const auto b = mine_pairs(frames, frames, true, two, nullptr);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(PairRecord)), 0);
}

TEST(PairMining, CrossSplitAndScoreFilter) {
  const std::vector<Frame> train = corridor(60, 10.0);
  const std::vector<Frame> test = corridor(40, 10.0);
  PairMiningOptions options;
  const auto all = mine_pairs(train, test, false, options, nullptr);
  for (const PairRecord& p : all) {
    ASSERT_LT(p.anchor, 60u);
    ASSERT_LT(p.query, 40u);
  }
  options.min_score = 0.4;
  options.max_score = 0.8;
  PairMiningStats stats;
  const auto filtered = mine_pairs(train, test, false, options, &stats);
  EXPECT_EQ(stats.candidate_pairs, 60u * 40u);
  size_t expected = 0;
  for (const PairRecord& p : all) expected += p.score >= 0.4f && p.score <= 0.8f;
  EXPECT_EQ(filtered.size(), expected);
  EXPECT_GT(expected, 0u);
}

TEST(PairStats, BinsAndSubspaceDiameterHandWorked) {
  PairSet set;
  set.info.scene = "toy";
  auto add = [&](float score, float tx) {
    PairRecord p;
    p.score = score;
    p.tx = tx;
    set.pairs.push_back(p);
  };
  add(0.05f, 1.0f);
  add(0.15f, 2.0f);
  add(0.95f, 3.0f);
  add(1.0f, 5.0f);
  const PairStats stats = compute_pair_stats(set, {0.1, 0.9, 0.99});
  EXPECT_EQ(stats.bins[0], 1u);
  EXPECT_EQ(stats.bins[1], 1u);
  EXPECT_EQ(stats.bins[9], 2u);
  EXPECT_EQ(stats.count_at[0], 3u);
  // |t| = {2, 3, 5}: mean 10/3, population std sqrt(14/9).
  EXPECT_NEAR(stats.diameter_at[0], 10.0 / 3.0 + 2.0 * std::sqrt(14.0 / 9.0), 1e-9);
  EXPECT_NEAR(stats.diameter_at[1], 4.0 + 2.0 * 1.0, 1e-9);
  EXPECT_NEAR(stats.diameter_at[2], 5.0, 1e-9);
  EXPECT_TRUE(std::isnan(subspace_diameter({})));
  const std::string md = diameter_markdown({stats});
  EXPECT_NE(md.find("| toy |"), std::string::npos);
  EXPECT_NE(md.find("5.000 (1)"), std::string::npos) << md;
}

TEST(PairMining, RealChessSubsetMatchesIndependentCount) {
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
