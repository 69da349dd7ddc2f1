// rpr pairs calibrate end to end on real poses: a diameter table that rpr pairs and rpr pairs
// stats produced with a known far plane is recovered by the search, with its outputs; and each
// bad input is one clear error. rpr pairs stats --target prints the ratio table.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "app/cli.h"
#include "app/commands.h"
#include "config/config.h"
#include "config/options_io.h"
#include "run_command.h"
#include "test_util.h"
#include "util/files.h"
#include "util/text.h"

namespace rpr {
namespace {

using ::testing::HasSubstr;
using Result = test::CommandResult;

// `rpr pairs` on heads (all 1000 train frames, far 2.5 m) and `rpr pairs stats` at the paper's
// thresholds; the diameter row rewritten in the target layout.
std::string mine_target_table(const test::TempDir& dir) {
  const std::string root = test::real_poses_dir() + "/7scenes/heads/pgt_dslam";
  const Result mined =
      test::run_pairs({"-q", "--out", dir.file("heads"), "--set", "dataset.format=pose_list",
                       "--set", "dataset.root=" + root, "--set", "dataset.name=heads", "--set",
                       "dataset.train_file=heads_train.txt", "--set",
                       "dataset.test_file=heads_test.txt", "--set", "overlap.far=2.5"});
  EXPECT_EQ(mined.code, 0) << mined.err;
  const Result stats = test::run_pairs({"stats", dir.file("heads/pairs_train_train.npy"), "--out",
                                        dir.file("stats"), "--thresholds", "0.2,0.4,0.6,0.8,0.9"});
  EXPECT_EQ(stats.code, 0) << stats.err;
  const std::vector<std::string> lines = read_lines(dir.file("stats/subspace_diameter.csv"));
  EXPECT_EQ(lines[0], "scene,quantity,tau_0.20,tau_0.40,tau_0.60,tau_0.80,tau_0.90");
  EXPECT_EQ(lines[1].rfind("heads,diameter_m,", 0), 0u) << lines[1];
  std::string table = dir.file("target.csv");
  test::write_file(table, "dataset,scene,tau_0.20,tau_0.40,tau_0.60,tau_0.80,tau_0.90\n7scenes," +
                              lines[1].substr(0, 5) + lines[1].substr(16) + "\n");
  return table;
}

TEST(PairsCalibrate, RecoversTheFarPlaneOfItsOwnTable) {
  test::TempDir dir;
  const std::string table = mine_target_table(dir);
  const std::string out = dir.file("calibration");
  const Result r = test::run_pairs(
      {"calibrate", "-q", "--target", table, "--search", "far=1.5,2.5,3.5", "--search",
       "overlap.symmetric=none,mean", "--set", "pairs.calibrate.root=" + test::real_poses_dir(),
       "--set", "pairs.calibrate.max_frames=0", "--out", out, "--no-plot"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("7scenes: best of 6 settings: worst factor 1.000"));
  const std::string overlay = read_file(out + "/best_7scenes.yaml");
  EXPECT_THAT(overlay, HasSubstr("  far: 2.5\n"));
  EXPECT_THAT(overlay, HasSubstr("  symmetric: none\n"));
  EXPECT_THAT(overlay, HasSubstr("# Fitted scenes (train x train pairs): heads."));
  const std::string ranking = read_file(out + "/ranking.csv");
  EXPECT_THAT(ranking, HasSubstr("7scenes,1,\"far=2.5 symmetric=none\",1"));
  // calibration.csv: 6 settings x 1 scene x 5 thresholds, and the header.
  EXPECT_EQ(read_lines(out + "/calibration.csv").size(), 31u);
  EXPECT_TRUE(is_file(out + "/report.md"));
  EXPECT_TRUE(is_file(out + "/report.html"));
  EXPECT_THAT(read_file(out + "/report.md"), HasSubstr("| heads |"));

  // The overlay is a config: mining with it reproduces the table's diameters.
  const Result again =
      test::run_pairs({"-q", "--config", out + "/best_7scenes.yaml", "--out", dir.file("again"),
                       "--set", "dataset.format=pose_list", "--set",
                       "dataset.root=" + test::real_poses_dir() + "/7scenes/heads/pgt_dslam",
                       "--set", "dataset.name=heads", "--set", "dataset.train_file=heads_train.txt",
                       "--set", "dataset.test_file=heads_test.txt"});
  ASSERT_EQ(again.code, 0) << again.err;
  const Result ratio = test::run_pairs({"stats", dir.file("again/pairs_train_train.npy"),
                                        "--target", table, "--out", dir.file("again_stats")});
  ASSERT_EQ(ratio.code, 0) << ratio.err;
  EXPECT_THAT(ratio.out, HasSubstr("Worst factor max(r, 1/r) over the scenes in the table: 1.000"));
  EXPECT_TRUE(is_file(dir.file("again_stats/target_ratio.csv")));
}

TEST(PairsCalibrate, BadInputsAreOneClearErrorEach) {
  test::TempDir dir;
  const std::string root = "pairs.calibrate.root=" + test::real_poses_dir();
  test::write_file(dir.file("t.csv"), "dataset,scene,tau_0.2\n7scenes,heads,1\n");
  test::write_file(dir.file("missing.csv"), "dataset,scene,tau_0.2\n7scenes,kitchen,1\n");
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"calibrate",     "-q",       "--set", root, "--out",
                                     dir.file("out"), "--no-plot"};
    args.insert(args.end(), extra.begin(), extra.end());
    return test::run_pairs(args);
  };
  Result r = run({"--target", dir.file("missing.csv"), "--search", "far=2,3"});
  EXPECT_NE(r.code, 0);
  EXPECT_THAT(r.err, HasSubstr("missing.csv:2: scene 'kitchen' (7scenes) is not in the pose data"));
  r = run({"--target", dir.file("t.csv"), "--search", "pairs.min_score=0.1,0.2"});
  EXPECT_EQ(r.code, kExitConfigError);
  EXPECT_THAT(r.err, HasSubstr("'pairs.min_score' is not an overlap key of the frustum scorer"));
  r = run({"--target", dir.file("t.csv"), "--search", "method=frustum,depth"});
  EXPECT_EQ(r.code, kExitConfigError);
  EXPECT_THAT(r.err, HasSubstr("'method' is not an overlap key of the frustum scorer"));
  r = run({"--target", dir.file("t.csv")});
  EXPECT_EQ(r.code, kExitConfigError);
  EXPECT_THAT(r.err, HasSubstr("give at least one --search"));
  r = run({"--target", dir.file("t.csv"), "--search", "far="});
  EXPECT_EQ(r.code, kExitConfigError);
  EXPECT_THAT(r.err, HasSubstr("no values to search"));
  r = run({"--target", dir.file("t.csv"), "--search", "far=2,,3"});
  EXPECT_THAT(r.err, HasSubstr("an empty value in the list"));
  r = run({"--target", dir.file("t.csv"), "--search", "far=2", "--search", "far=3"});
  EXPECT_THAT(r.err, HasSubstr("overlap.far is searched twice"));
  r = run({"--target", dir.file("t.csv"), "--search", "cambridge:far=20"});
  EXPECT_THAT(r.err, HasSubstr("has no cambridge scene"));
  r = run({"--target", dir.file("t.csv"), "--search", "far=0.05"});
  EXPECT_EQ(r.code, kExitConfigError);
  EXPECT_THAT(r.err, HasSubstr("overlap.far must be > near"));
  r = run({"--target", dir.file("t.csv"), "--search", "depth_spacing=log"});
  EXPECT_THAT(r.err, HasSubstr("overlap.depth_spacing must be depth or volume"));
  EXPECT_FALSE(is_file(dir.file("out/calibration.csv")));  // nothing written by a refusal
}

// The shipped overlays are configs of the overlap keys only, with the settings their comments
// state (docs/paper_diameters.md).
TEST(PairsCalibrate, ShippedPaperOverlaysParse) {
  for (const char* name : {"paper_7scenes", "paper_cambridge"}) {
    const std::string path = test::source_dir() + "/configs/overlap/" + name + ".yaml";
    SCOPED_TRACE(path);
    Config config = Config::load(path);
    const bool outdoor = std::string(name) == "paper_cambridge";
    const OverlapOptions o = read_overlap_options(
        config, outdoor ? DatasetFormat::kCambridge : DatasetFormat::kPoseList);
    EXPECT_NO_THROW(config.check_keys());
    EXPECT_EQ(o.frustum.far, outdoor ? 10.0 : 8.0);
    EXPECT_EQ(o.frustum.near, outdoor ? 2.0 : 3.0);
    EXPECT_EQ(o.frustum.depth_spacing, DepthSpacing::kDepth);
    EXPECT_EQ(o.frustum.near_plane, NearPlane::kDistance);
    EXPECT_THAT(read_file(path), HasSubstr("# Fitted scenes (train x train pairs): "));
  }
}

}  // namespace
}  // namespace rpr
