// rpr score's torch-free part on the real chess poses: pose files, name matching, and the
// absolute sweep checked against known perturbations; the relative scoring (missing pairs as
// failures, the direction mode) on hand-made pairs.
#include "protocol/score.h"

#include <gtest/gtest.h>
#include <zip.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "data/pose_file.h"
#include "protocol/field_metrics.h"
#include "protocol/field_metrics_reference.h"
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
  // Independent check of the queries' overlap and closest frame: brute force over the whole
  // map, every frame scored in full, the lowest index among equal bests.
  const FrustumOverlap scorer{OverlapOptions()};
  for (size_t q = 0; q < data().test.frames.size(); q += 97) {
    const Frame& query = data().test.frames[q];
    const PreparedCamera b = scorer.prepare(query.camera, query.world_from_cam);
    double best = 0;
    size_t frame = 0;
    for (size_t m = 0; m < data().train.frames.size(); ++m) {
      const Frame& map = data().train.frames[m];
      const double score = scorer.score(scorer.prepare(map.camera, map.world_from_cam), b);
      if (score > best) {
        best = score;
        frame = m;
      }
    }
    EXPECT_DOUBLE_EQ(s.queries[q].overlap, best) << query.name;
    if (best > 0) {
      EXPECT_EQ(s.queries[q].closest_map, frame) << query.name;
    }
  }
}

TEST(Score, BestMapOverlapIsTheBruteForceBestInEverySymmetry) {
  // Every 50th test frame and its copy as two queries (so ties occur) against every 4th map
  // frame plus duplicates of some (equal scores at two indices: the lower one wins).
  std::vector<Frame> map, queries;
  for (size_t m = 0; m < data().train.frames.size(); m += 4) map.push_back(data().train.frames[m]);
  for (size_t m = 0; m < map.size(); m += 9) map.push_back(map[m]);
  for (size_t q = 0; q < data().test.frames.size(); q += 50) {
    queries.push_back(data().test.frames[q]);
    queries.push_back(data().test.frames[q]);
  }
  for (const OverlapSymmetry symmetry :
       {OverlapSymmetry::kNone, OverlapSymmetry::kMean, OverlapSymmetry::kMin}) {
    OverlapOptions options;
    options.symmetry = symmetry;
    const FrustumOverlap scorer(options);
    const std::vector<std::pair<double, size_t>> best = best_map_overlap(map, queries, options, 2);
    ASSERT_EQ(best.size(), queries.size());
    for (size_t q = 0; q < queries.size(); ++q) {
      const PreparedCamera b = scorer.prepare(queries[q].camera, queries[q].world_from_cam);
      double top = 0;
      size_t frame = map.size();
      for (size_t m = 0; m < map.size(); ++m) {
        const double score = scorer.score(scorer.prepare(map[m].camera, map[m].world_from_cam), b);
        if (score > top) {
          top = score;
          frame = m;
        }
      }
      EXPECT_EQ(best[q].first, top) << queries[q].name << " " << to_string(symmetry);
      if (top > 0) {
        EXPECT_EQ(best[q].second, frame) << queries[q].name << " " << to_string(symmetry);
      }
    }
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

// ---- relative scoring ---------------------------------------------------------------------

// A translation that varies per pair (never zero) and a rotation that varies too.
Rigid3 pair_truth(size_t i) {
  const Eigen::Vector3d t(0.3 + 0.1 * std::cos(0.7 * i), -0.2 + 0.15 * std::sin(1.1 * i),
                          0.4 + 0.05 * i);
  const Eigen::Vector3d axis = Eigen::Vector3d(std::sin(0.3 * i), 1.0, 0.2).normalized();
  return Rigid3(Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * i, axis)), t);
}

// `n` ground-truth pairs (anchor i, query i) with overlap scores spread over [0.1, 0.9].
PairSet truth_pairs(size_t n) {
  PairSet set;
  for (size_t i = 0; i < n; ++i) {
    PairRecord r;
    r.anchor = static_cast<uint32_t>(i);
    r.query = static_cast<uint32_t>(i);
    r.score = static_cast<float>(0.1 + 0.8 * static_cast<double>(i % 17) / 16.0);
    set_label(&r, pair_truth(i));
    set.pairs.push_back(r);
  }
  return set;
}

// Predictions f(truth, anchor index) for the pairs i with keep(i).
std::vector<RelativePrediction> predict(const PairSet& truth,
                                        const std::function<Rigid3(const Rigid3&, size_t)>& f,
                                        const std::function<bool(size_t)>& keep) {
  std::vector<RelativePrediction> out;
  for (size_t i = 0; i < truth.pairs.size(); ++i) {
    if (!keep(i)) continue;
    RelativePrediction p;
    p.anchor = truth.pairs[i].anchor;
    p.query = truth.pairs[i].query;
    p.anchor_from_query = f(truth.pairs[i].anchor_from_query(), p.anchor);
    out.push_back(p);
  }
  return out;
}

NaivePrediction test_naive() {
  NaivePrediction naive;
  naive.translation = Eigen::Vector3d(0.25, -0.1, 0.5);
  naive.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));
  return naive;
}

// Moves t 5 cm and turns R 2 degrees, both in directions that vary per pair.
Rigid3 perturbed(const Rigid3& truth, size_t i) {
  const Eigen::Vector3d d =
      Eigen::Vector3d(std::cos(0.9 * i), std::sin(0.9 * i), std::cos(1.7 * i)).normalized();
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, std::sin(0.4 * i), 0.3).normalized();
  return Rigid3(truth.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * M_PI / 180, axis)),
                truth.translation + 0.05 * (1 + i % 3) * d);
}

// t rotated by `degrees` about an axis orthogonal to it (rotation kept).
Rigid3 turned_translation(const Rigid3& truth, double degrees) {
  const Eigen::Vector3d& t = truth.translation;
  const Eigen::Vector3d axis = t.unitOrthogonal();
  return Rigid3(truth.rotation, Eigen::AngleAxisd(degrees * M_PI / 180, axis) * t);
}

// Every metric of two reports, compared.
void expect_same_metrics(const MetricReport& a, const MetricReport& b, const MetricOptions& m,
                         TranslationMode mode, const std::string& what) {
  EXPECT_EQ(a.count, b.count) << what;
  for (const MetricDefinition& d : relative_metric_definitions(m, mode)) {
    const double x = d.value(a), y = d.value(b);
    if (std::isnan(x) || std::isnan(y)) {
      EXPECT_EQ(std::isnan(x), std::isnan(y)) << what << " " << d.key;
    } else {
      EXPECT_NEAR(x, y, 1e-12 * std::max(1.0, std::abs(x))) << what << " " << d.key;
    }
  }
}

TEST(ScoreRelative, DirectionErrorIsTheAngleBetweenTranslations) {
  const Eigen::Vector3d t(0.3, -0.2, 0.5);
  for (const double s : {1e-3, 0.5, 1.0, 7.25, 1e4}) {
    EXPECT_NEAR(direction_error_deg(t, s * t, 1e-6), 0.0, 1e-9) << s;
  }
  for (const double deg : {1e-3, 1.0, 30.0, 90.0, 150.0, 179.0}) {
    const Eigen::Vector3d turned = Eigen::AngleAxisd(deg * M_PI / 180, t.unitOrthogonal()) * t;
    EXPECT_NEAR(direction_error_deg(t, 3.0 * turned, 1e-6), deg, 1e-9) << deg;
  }
  EXPECT_NEAR(direction_error_deg(t, -2.0 * t, 1e-6), 180.0, 1e-9);
  EXPECT_TRUE(std::isnan(direction_error_deg(t, Eigen::Vector3d::Zero(), 1e-6)));
  EXPECT_TRUE(std::isnan(direction_error_deg(Eigen::Vector3d(1e-8, 0, 0), t, 1e-6)));
  EXPECT_EQ(direction_within({{0.05, 5}, {0.1, 10}, {0.25, 2}, {0.5, 5}, {1, 10}}),
            (std::vector<std::pair<double, double>>{{2, 2}, {5, 5}, {10, 10}}));
}

TEST(ScoreRelative, DirectionModeScoresScaledTurnedAndNegatedTranslations) {
  const PairSet truth = truth_pairs(40);
  const NaivePrediction naive = test_naive();
  RelativeScoreOptions options;
  options.translation = TranslationMode::kDirection;
  const auto score = [&](const std::function<Rigid3(const Rigid3&, size_t)>& f) {
    return score_relative(
        join_relative(truth, predict(truth, f, [](size_t) { return true; }), naive), naive,
        options);
  };
  // Any positive scale: 0 deg, every pair within (2 deg, 2 deg).
  const RelativeScore scaled = score([](const Rigid3& p, size_t i) {
    return Rigid3(p.rotation, (0.01 + 3.0 * i) * p.translation);
  });
  // Turned 30 degrees: 30 deg everywhere, within no (d, d) for d <= 10.
  const RelativeScore turned =
      score([](const Rigid3& p, size_t) { return turned_translation(p, 30.0); });
  const RelativeScore negated = score(
      [](const Rigid3& p, size_t i) { return Rigid3(p.rotation, -(0.5 + i) * p.translation); });
  for (size_t k = 0; k < turned.rows.size(); ++k) {
    const RelativeRow& row = turned.rows[k];
    if (row.pairs == 0) continue;
    EXPECT_EQ(row.predicted, row.pairs);
    EXPECT_NEAR(scaled.rows[k].model.median_t, 0.0, 1e-6);
    EXPECT_NEAR(scaled.rows[k].model.mean_t, 0.0, 1e-6);
    EXPECT_DOUBLE_EQ(scaled.rows[k].model.within[0], 1.0);
    EXPECT_NEAR(row.model.median_t, 30.0, 1e-6);
    EXPECT_NEAR(row.model.mean_t, 30.0, 1e-6);
    EXPECT_NEAR(row.model.median_r, 0.0, 1e-3);
    for (double w : row.model.within) EXPECT_DOUBLE_EQ(w, 0.0);
    EXPECT_NEAR(negated.rows[k].model.median_t, 180.0, 1e-6);
    // MASE t against the naive direction, recomputed here with acos of the unit vectors.
    double naive_sum = 0;
    size_t n = 0;
    const Eigen::Vector3d naive_dir = naive.translation.normalized();
    for (const PairRecord& r : truth.pairs) {
      if (r.score < row.threshold) continue;
      const Eigen::Vector3d t = r.anchor_from_query().translation.normalized();
      naive_sum += std::acos(std::clamp(t.dot(naive_dir), -1.0, 1.0)) * 180.0 / M_PI;
      ++n;
    }
    EXPECT_NEAR(row.model.translation.mase_l1, 30.0 * n / naive_sum, 1e-6);
    EXPECT_NEAR(row.model.translation.mase_l2, 30.0 * n / naive_sum, 1e-6);
    EXPECT_NEAR(row.naive.mean_t, naive_sum / n, 1e-6);
    EXPECT_NEAR(row.naive.translation.mase_l1, 1.0, 1e-12);
    // MAPE / MAPSE t have no meaning for angles.
    EXPECT_TRUE(std::isnan(row.model.translation.mape_l1));
    EXPECT_TRUE(std::isnan(row.model.translation.mapse_l2));
    EXPECT_EQ(row.model.translation.excluded, 0u);
    EXPECT_EQ(row.zero_predictions, 0u);
  }
  // A zero true translation is left out of the t metrics and counted; a zero prediction scores
  // 180 deg and is counted.
  PairSet with_zero = truth;
  set_label(&with_zero.pairs[0], Rigid3(pair_truth(0).rotation, Eigen::Vector3d::Zero()));
  const auto exact_but_one = [](const Rigid3& p, size_t i) {
    return i == 1 ? Rigid3(p.rotation, Eigen::Vector3d::Zero()) : p;
  };
  const RelativeScore zeros = score_relative(
      join_relative(with_zero, predict(with_zero, exact_but_one, [](size_t) { return true; }),
                    naive),
      naive, options);
  const RelativeRow& first = zeros.rows[0];  // both pairs are at overlap >= 0.1
  EXPECT_EQ(first.model.translation.excluded, 1u);
  EXPECT_EQ(first.zero_predictions, 1u);
  EXPECT_NEAR(first.model.mean_t, 180.0 / (first.pairs - 1), 1e-6);
  EXPECT_NEAR(first.model.within[0], (first.pairs - 2.0) / (first.pairs - 1), 1e-12);
}

TEST(ScoreRelative, MissingPairsAreFailuresInModelAndLeftOutOfModelPredicted) {
  const PairSet truth = truth_pairs(60);
  const NaivePrediction naive = test_naive();
  for (const TranslationMode mode : {TranslationMode::kMetric, TranslationMode::kDirection}) {
    RelativeScoreOptions options;
    options.translation = mode;
    const std::string what = to_string(mode);
    const auto every = [](size_t) { return true; };
    const auto even = [](size_t i) { return i % 2 == 0; };
    const RelativeJoin full_join = join_relative(truth, predict(truth, perturbed, every), naive);
    const RelativeScore full = score_relative(full_join, naive, options);
    const RelativeJoin half_join = join_relative(truth, predict(truth, perturbed, even), naive);
    const RelativeScore half = score_relative(half_join, naive, options);
    // The kept pairs alone, as if the ground truth held only them.
    PairSet kept;
    for (size_t i = 0; i < truth.pairs.size(); i += 2) kept.pairs.push_back(truth.pairs[i]);
    const RelativeScore alone =
        score_relative(join_relative(kept, predict(kept, perturbed, every), naive), naive, options);
    ASSERT_EQ(half.rows.size(), options.sweep.thresholds.size());
    EXPECT_EQ(half_join.missing.size(), truth.pairs.size() / 2);
    for (size_t k = 0; k < half.rows.size(); ++k) {
      const RelativeRow& h = half.rows[k];
      const std::string at = what + " tau " + std::to_string(h.threshold);
      // Without missing pairs, model and model_predicted agree.
      expect_same_metrics(full.rows[k].model, full.rows[k].model_predicted, options.sweep.metrics,
                          mode, at + " full");
      // model_predicted of the half file = the full-file result on the kept pairs.
      expect_same_metrics(h.model_predicted, alone.rows[k].model, options.sweep.metrics, mode,
                          at + " kept");
      // The naive row scores every pair either way.
      expect_same_metrics(h.naive, full.rows[k].naive, options.sweep.metrics, mode, at + " naive");
      EXPECT_EQ(h.pairs, full.rows[k].pairs);
      if (h.pairs == 0) continue;
      const size_t missing = h.pairs - h.predicted;
      ASSERT_GT(missing, 0u) << at;
      // model: missing pairs are within no threshold, and the mean and MASE are infinite.
      for (size_t w = 0; w < h.model.within.size(); ++w) {
        EXPECT_NEAR(h.model.within[w], h.model_predicted.within[w] * h.predicted / h.pairs, 1e-12)
            << at;
      }
      EXPECT_TRUE(std::isinf(h.model.mean_t)) << at;
      EXPECT_TRUE(std::isinf(h.model.mean_r)) << at;
      EXPECT_TRUE(std::isinf(h.model.translation.mase_l1)) << at;
      EXPECT_TRUE(std::isinf(h.model.rotation.mase_l1)) << at;
      EXPECT_TRUE(std::isfinite(h.model_predicted.mean_t)) << at;
      // The median over every pair, with +inf for the missing ones, recomputed here.
      std::vector<double> e;
      for (const PairPrediction& p : half_join.predictions) {
        if (p.score < h.threshold) continue;
        e.push_back(mode == TranslationMode::kMetric
                        ? (p.truth.translation - p.model.translation).norm()
                        : direction_error_deg(p.truth.translation, p.model.translation, 1e-6));
      }
      e.resize(h.pairs, std::numeric_limits<double>::infinity());
      std::sort(e.begin(), e.end());
      const double expected_median =
          e.size() % 2 ? e[e.size() / 2] : 0.5 * (e[e.size() / 2 - 1] + e[e.size() / 2]);
      if (std::isinf(expected_median)) {
        EXPECT_TRUE(std::isinf(h.model.median_t)) << at;
      } else {
        EXPECT_NEAR(h.model.median_t, expected_median, 1e-12) << at;
      }
      EXPECT_GE(h.model.median_t, h.model_predicted.median_t) << at;
    }
    // The AUC of a metric that is infinite at a threshold is infinite.
    for (const RelativeAuc& a : half.auc) {
      if (a.key == "mean_r") {
        EXPECT_TRUE(std::isinf(a.model)) << what;
        EXPECT_TRUE(std::isfinite(a.model_predicted)) << what;
      }
    }
  }
}

TEST(ScoreRelative, ModelPredictedIsRprEvalsSweep) {
  const PairSet truth = truth_pairs(50);
  const NaivePrediction naive = test_naive();
  const RelativeJoin join =
      join_relative(truth, predict(truth, perturbed, [](size_t i) { return i % 3 != 0; }), naive);
  for (const MaseReference reference : {MaseReference::kTrain, MaseReference::kEvaluated}) {
    RelativeScoreOptions options;
    options.sweep.mase_reference = reference;
    const RelativeScore score = score_relative(join, naive, options);
    const SweepResult sweep = sweep_thresholds(join.predictions, naive, options.sweep);
    for (size_t k = 0; k < sweep.rows.size(); ++k) {
      EXPECT_EQ(score.rows[k].predicted, sweep.rows[k].pairs);
      if (sweep.rows[k].pairs == 0) continue;
      expect_same_metrics(score.rows[k].model_predicted, sweep.rows[k].model, options.sweep.metrics,
                          TranslationMode::kMetric, to_string(reference));
    }
    for (size_t m = 0; m < sweep.auc.size(); ++m) {
      EXPECT_EQ(score.auc[m].key, sweep.auc[m].key);
      if (std::isfinite(sweep.auc[m].model)) {
        EXPECT_NEAR(score.auc[m].model_predicted, sweep.auc[m].model, 1e-12) << sweep.auc[m].key;
      }
    }
  }
}

TEST(ScoreRelative, DirectionModeNamesItsUnitsAndRefusesAbsoluteFiles) {
  const MetricOptions metrics;
  std::set<std::string> keys;
  for (const MetricDefinition& d :
       relative_metric_definitions(metrics, TranslationMode::kDirection)) {
    keys.insert(d.key);
    if (d.key == "median_t_deg" || d.key == "mean_t_deg") {
      EXPECT_EQ(d.unit, "deg");
    }
    EXPECT_NE(d.unit, "m") << d.key;  // no translation metric in metres
  }
  for (const char* key : {"median_t_deg", "mean_t_deg", "within_2deg_2deg", "within_5deg_5deg",
                          "within_10deg_10deg", "mase_t_l1", "median_r"}) {
    EXPECT_TRUE(keys.count(key)) << key;
  }
  EXPECT_FALSE(keys.count("median_t"));
  EXPECT_EQ(translation_unit(TranslationMode::kDirection), "deg");
  EXPECT_EQ(parse_translation_mode("direction"), TranslationMode::kDirection);
  EXPECT_THROW(parse_translation_mode("scale"), ConfigError);
  try {
    check_translation_mode(TranslationMode::kDirection, PoseFileFormat::kAbsolute, "p.txt");
    FAIL() << "direction mode accepted an absolute file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.txt: --translation direction scores relative files"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(
      check_translation_mode(TranslationMode::kDirection, PoseFileFormat::kRelative, "p.txt"));
  EXPECT_NO_THROW(
      check_translation_mode(TranslationMode::kMetric, PoseFileFormat::kAbsolute, "p.txt"));
}

}  // namespace
}  // namespace rpr

namespace rpr {
namespace {

TEST(ScoreIndices, FrameIndicesBeyond32BitsAreErrorsNotWrapped) {
  EXPECT_EQ(frame_index_u32(4294967295u, "x"), 4294967295u);
  // Narrowed unchecked, 2^32 + 5 became frame 5.
  try {
    frame_index_u32(size_t{4294967296} + 5, "preds.txt:3: anchor");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("preds.txt:3: anchor: frame index 4294967301"),
              std::string::npos)
        << e.what();
  }
}

TEST(ScoreAuc, MetricNamesAreAConstListAndUnknownNamesAreErrors) {
  AbsoluteMetrics m;
  m.median_t = 1;
  m.mase_r = 4;
  m.mapfree.precision_25cm_5deg = 0.25;
  EXPECT_EQ(absolute_metric_value(m, "median_t"), 1.0);
  EXPECT_EQ(absolute_metric_value(m, "precision_25cm_5deg"), 0.25);
  // An unknown name used to fall back to mase_r (4 here) silently.
  try {
    absolute_metric_value(m, "median_x");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown absolute metric 'median_x'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("mase_r"), std::string::npos) << e.what();
  }
  const std::vector<std::string>& keys = absolute_auc_metrics();
  EXPECT_EQ(keys.front(), "median_t");
  EXPECT_NE(std::find(keys.begin(), keys.end(), "auc_vcre_90px"), keys.end());
  for (const std::string& key : keys) EXPECT_NO_THROW(absolute_metric_value(m, key)) << key;
}

// An absolute file with a confidence column (ties included) and missing queries, scored per
// threshold; every map-free metric of the rows equals the numpy reference of the published
// definitions on the same queries (tests/protocol/field_metrics_reference.py).
TEST(ScoreMapFree, AbsoluteRowsEqualTheNumpyReference) {
  if (!test::python_with_numpy()) GTEST_SKIP() << "/usr/bin/python3 with numpy is not available";
  const std::vector<Frame>& frames = data().test.frames;
  std::string text = "# name qw qx qy qz tx ty tz confidence\n";
  std::vector<nlohmann::json> queries(frames.size());
  char line[512];
  for (size_t i = 0; i < frames.size(); ++i) {
    const Rigid3& truth = frames[i].world_from_cam;
    const Camera& k = frames[i].camera;
    queries[i] = {
        {"scene", 0},
        {"estimated", false},
        {"true_q_c2w",
         {truth.rotation.w(), truth.rotation.x(), truth.rotation.y(), truth.rotation.z()}},
        {"true_c", {truth.translation.x(), truth.translation.y(), truth.translation.z()}},
        {"K", {k.fx, k.fy, k.cx, k.cy, k.width, k.height}}};
    if (i % 4 == 3) continue;  // missing
    const double deg = 0.5 + static_cast<double>(i % 17);
    const Eigen::Vector3d axis =
        Eigen::Vector3d(std::sin(0.3 * i), 1.0, std::cos(0.9 * i)).normalized();
    const Rigid3 estimate(
        truth.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180, axis)),
        truth.translation + 0.02 * static_cast<double>(i % 13) * axis);
    const Rigid3 w2c = estimate.inverse();
    const Eigen::Vector4d q = w2c.quaternion_wxyz();
    const double confidence = static_cast<double>((i * 7) % 5);  // ties
    std::snprintf(line, sizeof(line), "%s %.17g %.17g %.17g %.17g %.17g %.17g %.17g %g\n",
                  frames[i].name.c_str(), q[0], q[1], q[2], q[3], w2c.translation.x(),
                  w2c.translation.y(), w2c.translation.z(), confidence);
    text += line;
    queries[i]["estimated"] = true;
    queries[i]["est_q_w2c"] = {q[0], q[1], q[2], q[3]};
    queries[i]["est_t_w2c"] = {w2c.translation.x(), w2c.translation.y(), w2c.translation.z()};
    queries[i]["confidence"] = confidence;
  }
  const AbsoluteScore s = score_text(text);
  nlohmann::json input = {{"mapfree", nlohmann::json::array()},
                          {"pose_auc", nlohmann::json::array()}};
  for (size_t r = 0; r < s.rows.size(); ++r) {
    nlohmann::json kept = nlohmann::json::array();
    for (const AbsoluteQuery& a : s.queries) {
      if (a.overlap >= s.rows[r].threshold) kept.push_back(queries[a.query]);
    }
    if (kept.empty()) continue;
    input["mapfree"].push_back({{"name", std::to_string(r)}, {"scenes", 1}, {"queries", kept}});
  }
  const nlohmann::json output = test::field_metrics_reference(input);
  ASSERT_TRUE(output.is_object());
  const nlohmann::json& reference = output["mapfree"];
  ASSERT_GE(reference.size(), 2u);
  for (size_t r = 0; r < s.rows.size(); ++r) {
    if (!reference.contains(std::to_string(r))) continue;
    const nlohmann::json& expected = reference[std::to_string(r)];
    for (const FieldMetricDefinition& d : mapfree_definitions()) {
      const double got = mapfree_value(s.rows[r].model.mapfree, d.key);
      if (expected[d.key].is_null()) {
        EXPECT_TRUE(std::isnan(got)) << "row " << r << " " << d.key;
      } else {
        EXPECT_NEAR(got, expected[d.key].get<double>(), 1e-9) << "row " << r << " " << d.key;
      }
    }
    // The predicted-only entry estimates every query it holds; the naive one has no confidence.
    EXPECT_EQ(s.rows[r].model_predicted.mapfree.frames_estimated, 1.0);
    EXPECT_TRUE(std::isnan(s.rows[r].naive.mapfree.auc_25cm_5deg));
  }
  EXPECT_NEAR(s.rows[0].model.mapfree.frames_estimated, 0.75, 0.01);
}

}  // namespace
}  // namespace rpr
