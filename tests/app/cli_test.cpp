// Runs the rpr pairs command end to end through its entry point on real poses.
#include <gtest/gtest.h>

#include <fstream>

#include "app/cli.h"
#include "app/commands.h"
#include "data/pair_file.h"
#include "run_command.h"
#include "test_util.h"

namespace rpr {
namespace {

using Result = test::CommandResult;

std::string heads_config(const test::TempDir& dir) {
  std::string path = dir.file("heads.yaml");
  test::write_file(path, "dataset:\n  format: 7scenes\n  root: " + test::real_poses_dir() +
                             "/7scenes/heads/native\n  name: heads\n");
  return path;
}

TEST(PairsCommand, MinesStatsFiltersAndExports) {
  test::TempDir dir;
  const std::string config = heads_config(dir);
  const Result mined = test::run_pairs(
      {"--config", config, "--out", dir.file("run"), "-q", "--query-split", "test"});
  ASSERT_EQ(mined.code, 0) << mined.err;
  const std::string npy = dir.file("run/pairs_train_test.npy");
  EXPECT_NE(mined.out.find(npy), std::string::npos) << mined.out;
  const PairSet set = read_pair_set(npy);
  EXPECT_EQ(set.info.anchor_names.size(), 1000u);
  EXPECT_EQ(set.info.query_names.size(), 1000u);
  EXPECT_EQ(set.info.scene, "heads");
  EXPECT_GT(set.pairs.size(), 1000u);
  std::ifstream resolved(dir.file("run/config.yaml"));
  EXPECT_TRUE(resolved.good());

  const Result stats = test::run_pairs({"stats", npy, "--out", dir.file("stats")});
  ASSERT_EQ(stats.code, 0) << stats.err;
  EXPECT_NE(stats.out.find("| heads |"), std::string::npos) << stats.out;
  std::ifstream csv(dir.file("stats/subspace_diameter.csv"));
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.substr(0, 29), "scene,quantity,tau_0.10,tau_0");

  const Result filtered =
      test::run_pairs({"filter", npy, "--min", "0.5", "--out", dir.file("f.npy")});
  ASSERT_EQ(filtered.code, 0) << filtered.err;
  for (const PairRecord& p : read_pair_set(dir.file("f.npy")).pairs) ASSERT_GE(p.score, 0.5f);
  const Result refused =
      test::run_pairs({"csv", npy, "--out", dir.file("p.csv"), "--max-rows", "10"});
  EXPECT_EQ(refused.code, kExitInputError);
  EXPECT_NE(refused.err.find("exceed --max-rows"), std::string::npos) << refused.err;
}

TEST(PairsCommand, ThresholdLeavingNoPairsSaysWhichRangeHasPairs) {
  test::TempDir dir;
  const Result r = test::run_pairs({"--config", heads_config(dir), "--out", dir.file("run"), "-q",
                                    "--set", "pairs.min_score=1.0", "--set", "overlap.far=0.5",
                                    "--set", "overlap.max_rotation_deg=5"});
  EXPECT_EQ(r.code, kExitInputError);
  EXPECT_NE(r.err.find("no pairs with score in [1, 1]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("have scores in ["), std::string::npos) << r.err;
  // Nothing half-written.
  std::ifstream npy(dir.file("run/pairs_train_train.npy"));
  EXPECT_FALSE(npy.good());
}

TEST(PairsCommand, BadConfigExitsTwoWithKey) {
  test::TempDir dir;
  const Result r = test::run_pairs(
      {"--config", heads_config(dir), "--out", dir.file("run"), "--set", "overlap.grid_depth=0"});
  EXPECT_EQ(r.code, kExitConfigError);
  EXPECT_NE(r.err.find("overlap.grid_depth must be >= 2"), std::string::npos) << r.err;
  const Result missing = test::run_pairs({"--config", dir.file("nope.yaml")});
  EXPECT_EQ(missing.code, kExitConfigError);
  EXPECT_NE(missing.err.find("nope.yaml"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace rpr
