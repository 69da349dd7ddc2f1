#include "data/pair_mining.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>

#include "corridor.h"
#include "data/pair_file.h"
#include "data/pair_stats.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

using test::TempDir;

TEST(PairMining, ThreadCountDoesNotChangeResult) {
  const std::vector<Frame> frames = test::corridor(200, 20.0);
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
  const std::vector<Frame> train = test::corridor(60, 10.0);
  const std::vector<Frame> test = test::corridor(40, 10.0);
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

}  // namespace
}  // namespace rpr
