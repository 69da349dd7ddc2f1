// rpr score's torch-free part on the real chess poses: pose files, name matching, and the
// absolute sweep checked against known perturbations.
#include "eval/score.h"

#include <gtest/gtest.h>
#include <zip.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "eval/pose_file.h"
#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

DatasetOptions chess() {
  DatasetOptions o;
  o.format = DatasetFormat::kPoseList;
  o.root = test::real_poses_dir() + "/7scenes/chess/pgt_dslam";
  o.name = "chess";
  o.train_file = "chess_train.txt";
  o.test_file = "chess_test.txt";
  return o;
}

struct Chess {
  SplitFrames train = read_split(chess(), "train");
  SplitFrames test = read_split(chess(), "test");
};
const Chess& data() {
  static const Chess* chess_data = new Chess;
  return *chess_data;
}

// An absolute file of every test frame's world_from_cam turned into cam_from_world by `f`.
std::string absolute_text(const std::vector<Frame>& frames, size_t every,
                          const std::function<Rigid3(const Rigid3&, size_t)>& f,
                          const std::string& prefix = "") {
  std::string text = "# name qw qx qy qz tx ty tz\n";
  char line[512];
  for (size_t i = 0; i < frames.size(); i += every) {
    const Rigid3 cam_from_world = f(frames[i].world_from_cam, i).inverse();
    const Eigen::Vector4d q = cam_from_world.quaternion_wxyz();
    const Eigen::Vector3d& t = cam_from_world.translation;
    std::snprintf(line, sizeof(line), "%s%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                  prefix.c_str(), frames[i].name.c_str(), q[0], q[1], q[2], q[3], t[0], t[1], t[2]);
    text += line;
  }
  return text;
}

AbsoluteScore score_text(const std::string& text, bool skip_invalid = false) {
  const PoseFile file = parse_pose_text(text, "preds.txt", std::nullopt, skip_invalid);
  EXPECT_EQ(file.format, PoseFileFormat::kAbsolute);
  const ResolvedPredictions r =
      resolve_predictions(file, data().train.frames, data().test.frames, chess().root,
                          RelativeConvention::kAnchorFromQuery, skip_invalid);
  return score_absolute(r.absolute, data().train.frames, data().test.frames, OverlapOptions(), {});
}

TEST(Score, KnownPerturbationsGiveExactlyThoseErrorsAtEveryThreshold) {
  // Every camera centre moved 10 cm (in a direction that varies per frame) and every rotation
  // turned 2 degrees about an axis that varies too; names given with a "chess/" prefix and the
  // colour suffix (suffix matching).
  const auto perturb = [](const Rigid3& world_from_cam, size_t i) {
    const Eigen::Vector3d direction =
        Eigen::Vector3d(std::cos(0.7 * i), std::sin(0.7 * i), std::cos(1.3 * i)).normalized();
    const Eigen::Vector3d axis =
        Eigen::Vector3d(std::sin(0.3 * i), 1.0, std::cos(0.9 * i)).normalized();
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(2.0 * M_PI / 180.0, axis));
    return Rigid3(world_from_cam.rotation * turn, world_from_cam.translation + 0.1 * direction);
  };
  const AbsoluteScore s = score_text(absolute_text(data().test.frames, 1, perturb, "chess/"));
  ASSERT_EQ(s.rows.size(), 10u);  // all queries, then 0.1 .. 0.9
  EXPECT_EQ(s.rows[0].queries, data().test.frames.size());
  for (const AbsoluteRow& row : s.rows) {
    if (row.queries == 0) continue;
    EXPECT_EQ(row.predicted, row.queries);
    EXPECT_NEAR(row.model.median_t, 0.1, 1e-9) << row.threshold;
    EXPECT_NEAR(row.model.mean_t, 0.1, 1e-9) << row.threshold;
    EXPECT_NEAR(row.model.median_r, 2.0, 1e-9) << row.threshold;
    EXPECT_NEAR(row.model.mean_r, 2.0, 1e-9) << row.threshold;
    // within (2 cm, 2 deg) fails on translation, (25 cm, 2 deg) holds up to rounding of 2 deg.
    EXPECT_DOUBLE_EQ(row.model.within[1], 0.0);
    EXPECT_DOUBLE_EQ(row.model.within[5], 1.0);  // (25 cm, 5 deg)
    EXPECT_DOUBLE_EQ(row.naive.mase_t, 1.0);
    // MASE t = n * 0.1 / sum of the naive errors, recomputed here.
    EXPECT_NEAR(row.model.mase_t, 0.1 / row.naive.mean_t, 1e-9);
  }
  // Thresholds keep fewer queries as they rise.
  for (size_t r = 1; r < s.rows.size(); ++r) EXPECT_LE(s.rows[r].queries, s.rows[r - 1].queries);
  EXPECT_GT(s.rows[1].queries, 0u);
}

TEST(Score, TruthIsZeroAndTheClosestMapFrameIsTheMostOverlappingOne) {
  const AbsoluteScore s =
      score_text(absolute_text(data().test.frames, 1, [](const Rigid3& p, size_t) { return p; }));
  EXPECT_NEAR(s.rows[0].model.median_t, 0.0, 1e-12);
  EXPECT_NEAR(s.rows[0].model.mean_r, 0.0, 1e-6);
  EXPECT_FALSE(other_convention_fits_better(s.median_t, s.median_r, s.inverted_median_t,
                                            s.inverted_median_r));
  // Independent check of a few queries' overlap: brute force over the whole map.
  const FrustumOverlap scorer{OverlapOptions()};
  for (size_t q = 0; q < data().test.frames.size(); q += 397) {
    const Frame& query = data().test.frames[q];
    const PreparedCamera b = scorer.prepare(query.camera, query.world_from_cam);
    double best = 0;
    for (const Frame& m : data().train.frames) {
      best = std::max(best, scorer.score(scorer.prepare(m.camera, m.world_from_cam), b));
    }
    EXPECT_DOUBLE_EQ(s.queries[q].overlap, best) << query.name;
  }
}

TEST(Score, CameraToWorldPosesAreNoticedAndMissingQueriesAreFailures) {
  // Written camera-to-world by mistake: the warning test fires.
  std::string text;
  char line[512];
  for (const Frame& f : data().test.frames) {
    const Eigen::Vector4d q = f.world_from_cam.quaternion_wxyz();
    const Eigen::Vector3d& t = f.world_from_cam.translation;
    std::snprintf(line, sizeof(line), "%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                  f.name.c_str(), q[0], q[1], q[2], q[3], t[0], t[1], t[2]);
    text += line;
  }
  const AbsoluteScore wrong = score_text(text);
  EXPECT_TRUE(other_convention_fits_better(wrong.median_t, wrong.median_r, wrong.inverted_median_t,
                                           wrong.inverted_median_r));
  // Every second query predicted exactly: "model" counts the others as failures.
  const AbsoluteScore half =
      score_text(absolute_text(data().test.frames, 2, [](const Rigid3& p, size_t) { return p; }));
  const AbsoluteRow& all = half.rows[0];
  EXPECT_EQ(all.predicted, (data().test.frames.size() + 1) / 2);
  EXPECT_NEAR(all.model.within[0], static_cast<double>(all.predicted) / all.queries, 1e-12);
  EXPECT_DOUBLE_EQ(all.model_predicted.within[0], 1.0);
  EXPECT_TRUE(std::isinf(all.model.mean_t));
  EXPECT_NEAR(all.model_predicted.mean_t, 0.0, 1e-12);
}

TEST(Score, MapFreeZipIsReadAsItIs) {
  test::TempDir dir;
  const std::string text =
      absolute_text(data().test.frames, 3, [](const Rigid3& p, size_t) { return p; });
  const std::string path = dir.file("submission.zip");
  int error = 0;
  zip_t* archive = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  ASSERT_NE(archive, nullptr);
  for (const std::string& member : {std::string("pose_chess.txt"), std::string("pose_other.txt")}) {
    zip_source_t* source = zip_source_buffer(archive, text.data(), text.size(), 0);
    ASSERT_GE(zip_file_add(archive, member.c_str(), source, ZIP_FL_OVERWRITE), 0);
  }
  ASSERT_EQ(zip_close(archive), 0);
  const PoseFile file = read_pose_file(path, std::nullopt, "chess", false);
  EXPECT_EQ(file.source, path + ":pose_chess.txt");
  EXPECT_EQ(file.entries.size(), (data().test.frames.size() + 2) / 3);
  EXPECT_THROW(read_pose_file(path, std::nullopt, "heads", false), InputError);
  // A zip without pose files.
  const std::string empty = dir.file("empty.zip");
  archive = zip_open(empty.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  zip_source_t* source = zip_source_buffer(archive, "x", 1, 0);
  zip_file_add(archive, "readme.txt", source, ZIP_FL_OVERWRITE);
  zip_close(archive);
  try {
    read_pose_file(empty, std::nullopt, "chess", false);
    FAIL() << "a zip without pose_*.txt was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no pose_<scene>.txt"), std::string::npos) << e.what();
  }
}

// The message of the InputError that parsing or resolving `text` throws ("" when none).
std::string error_of(const std::string& text) {
  try {
    const PoseFile file = parse_pose_text(text, "p.txt", std::nullopt, false);
    resolve_predictions(file, data().train.frames, data().test.frames, chess().root,
                        RelativeConvention::kAnchorFromQuery, false);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Score, BadLinesNameFileAndLine) {
  const std::string q = data().test.frames[0].name;
  const std::string m = data().train.frames[0].name;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {q + " 1 0 0 0 0 0\n", "p.txt:1: cannot tell the format from 7 fields"},
      {q + " 1 0 0 x 0 0 0\n", "p.txt:1: qz 'x' is not a number"},
      {"\n" + q + " 1 0 0 0 nan 0 0\n", "p.txt:2: tx is nan (expected a finite number)"},
      {q + " 0 0 0 0 1 2 3\n", "p.txt:1: the quaternion (qw qx qy qz) is zero"},
      {"seq-77/frame-000001 1 0 0 0 0 0 0\n", "p.txt:1: query 'seq-77/frame-000001' matches no"},
      {"frame-000001.color.png 1 0 0 0 0 0 0\n", "matches "},  // in several sequences
      {q + " 1 0 0 0 0 0 0\n" + q + " 1 0 0 0 0 0 0\n",
       "p.txt:2: query '" + q + "' already predicted at p.txt:1"},
      {m + " 1 0 0 0 0 0 0\n", "p.txt:1: query '" + m + "' is a train frame"},
      {m + " " + m + " 1 0 0 0 0 0 0\n", "p.txt:1: query '" + m + "' is a train frame"},
      {"# only a comment\n\n", "p.txt: no pose lines"},
      {std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), "p.txt: a binary file"},
      {"\"unterminated 1 0 0 0 0 0 0\n", "p.txt:1: unterminated quoted name"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string e = error_of(text);
    EXPECT_NE(e.find(expected), std::string::npos) << "got: " << e << "\nexpected: " << expected;
  }
  // frame-000001.color.png is in every sequence: the message lists candidates.
  EXPECT_NE(error_of("frame-000001.color.png 1 0 0 0 0 0 0\n").find("give a longer path"),
            std::string::npos);
  // --skip-invalid keeps the good lines and lists the bad ones.
  const PoseFile skipped = parse_pose_text(q + " 1 0 0 0 0 0 0\n" + q + " 1 0 0 nan 0 0 0\n",
                                           "p.txt", std::nullopt, true);
  EXPECT_EQ(skipped.entries.size(), 1u);
  ASSERT_EQ(skipped.invalid.size(), 1u);
  EXPECT_NE(skipped.invalid[0].find("p.txt:2"), std::string::npos);
}

TEST(Score, FrameNamesMatchBySuffixInEitherDirection) {
  const FrameNameIndex index(data().test.frames, chess().root);
  const std::string name = data().test.frames[5].name;  // "seq-03/frame-....color.png"
  EXPECT_EQ(index.find(name, "x"), 5u);
  EXPECT_EQ(index.find("chess/" + name, "x"), 5u);
  EXPECT_EQ(index.find("/data/7scenes/chess/" + name, "x"), 5u);
  EXPECT_FALSE(index.find("seq-99/" + name.substr(name.find('/') + 1), "x").has_value());
}

}  // namespace
}  // namespace rpr
