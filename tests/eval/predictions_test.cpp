#include "eval/predictions.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "data/pose_codec.h"
#include "eval/eval_report.h"
#include "eval/sweep_report.h"
#include "test_util.h"
#include "util/error.h"
#include "util/npy.h"
#include "util/text.h"

namespace rpr {
namespace {

using test::PoseNear;

// Predictions of a noisy model on random pairs (scores spread over (0, 1)).
std::vector<PairPrediction> random_predictions(size_t n, const NaivePrediction& naive) {
  std::uniform_real_distribution<double> uniform(0.02, 0.98);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<PairPrediction> out;
  for (size_t i = 0; i < n; ++i) {
    PairPrediction p;
    p.anchor = static_cast<uint32_t>(i % 7);
    p.query = static_cast<uint32_t>(i % 5);
    p.score = uniform(test::rng());
    p.truth = canonical_pose(test::random_pose(1.0 - 0.8 * p.score));
    const Eigen::Quaterniond wobble(
        Eigen::AngleAxisd(noise(test::rng()), Eigen::Vector3d::UnitX()));
    p.model = canonical_pose(
        Rigid3(p.truth.rotation * wobble,
               p.truth.translation + Eigen::Vector3d(noise(test::rng()), 0, noise(test::rng()))));
    p.naive = canonical_pose(naive.as_pose());
    out.push_back(p);
  }
  return out;
}

NaivePrediction some_naive() {
  const Rigid3 pose = canonical_pose(test::random_pose(0.3));
  NaivePrediction naive;
  naive.translation = pose.translation;
  naive.rotation = pose.rotation;
  return naive;
}

bool python_with_numpy() {
  return std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0;
}

int recompute(const std::string& dir) {
  const std::string command =
      "/usr/bin/python3 " + test::source_dir() + "/tools/recompute_metrics.py --quiet " + dir;
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Predictions, NpyRoundTripIsExact) {
  test::TempDir dir;
  const std::vector<PairPrediction> written = random_predictions(100, some_naive());
  write_predictions_npy(dir.file("p.npy"), written);
  const std::vector<PairPrediction> read = read_predictions_npy(dir.file("p.npy"));
  ASSERT_EQ(read.size(), written.size());
  for (size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].anchor, written[i].anchor);
    EXPECT_EQ(read[i].score, written[i].score);
    EXPECT_EQ(read[i].truth.translation, written[i].truth.translation);
    EXPECT_EQ(read[i].model.rotation.coeffs(), written[i].model.rotation.coeffs());
    EXPECT_EQ(read[i].naive.rotation.coeffs(), written[i].naive.rotation.coeffs());
  }
}

TEST(Predictions, ReadingOtherFilesFailsClearly) {
  test::TempDir dir;
  EXPECT_THROW(read_predictions_npy(dir.file("missing.npy")), InputError);
  test::write_file(dir.file("bad.npy"), "not an npy");
  EXPECT_THROW(read_predictions_npy(dir.file("bad.npy")), InputError);
  write_predictions_npy(dir.file("ok.npy"), random_predictions(10, some_naive()));
  std::ifstream in(dir.file("ok.npy"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  test::write_file(dir.file("cut.npy"), bytes.substr(0, bytes.size() - 50));
  try {
    read_predictions_npy(dir.file("cut.npy"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

// A header that claims more records than the file holds is refused before anything is
// allocated, also when count * record size overflows 64 bits.
TEST(Predictions, HeaderCountIsCheckedAgainstTheFileSizeFirst) {
  test::TempDir dir;
  std::vector<NpyField> fields = {{"anchor", "<u4"}, {"query", "<u4"}, {"score", "<f8"}};
  for (const std::string prefix : {"", "model_", "naive_"}) {
    for (const char* name : kPoseValueNames) fields.push_back({prefix + name, "<f8"});
  }
  for (const uint64_t count : {uint64_t{1} << 40, (uint64_t{1} << 62) + 1, ~uint64_t{0} / 2}) {
    const std::string path = dir.file("forged.npy");
    test::write_file(path, npy_header(fields, count) + std::string(184 * 3, '\0'));
    try {
      read_predictions_npy(path);
      FAIL() << "expected InputError for count " << count;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("the file holds 552 data bytes"), std::string::npos)
          << e.what();
    }
  }
}

TEST(Predictions, CsvHasOneRowPerPairWithNames) {
  test::TempDir dir;
  const std::vector<PairPrediction> p = random_predictions(3, some_naive());
  write_predictions_csv(dir.file("p.csv"), p, {"a0", "a1", "a2", "a3", "a4", "a5", "a6"},
                        {"q0", "q1", "q2", "q3", "q4"});
  std::ifstream in(dir.file("p.csv"));
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(
      header.rfind("anchor,query,anchor_name,query_name,score,tx,ty,tz,qw,qx,qy,qz,model_tx", 0),
      0u);
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 3);
}

// Names holding a comma or a quote are CSV-quoted (RFC 4180), so the columns stay in place.
TEST(Predictions, CsvNamesAreQuoted) {
  test::TempDir dir;
  const std::vector<PairPrediction> p = random_predictions(1, some_naive());
  write_predictions_csv(dir.file("p.csv"), p, {"seq 1/a,0.png"}, {"say \"q\".png"});
  std::ifstream in(dir.file("p.csv"));
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  EXPECT_EQ(line.rfind("0,0,\"seq 1/a,0.png\",\"say \"\"q\"\".png\",", 0), 0u) << line;
  EXPECT_EQ(csv_field("plain name.png"), "plain name.png");
  EXPECT_EQ(csv_field("a\nb"), "\"a\nb\"");
}

// The metrics of the report recomputed from the per-pair file by an independent implementation
// (numpy, tools/recompute_metrics.py): they agree, and a tampered value is caught.
TEST(Predictions, IndependentRecomputationAgrees) {
  if (!python_with_numpy()) GTEST_SKIP() << "python3 with numpy not available";
  for (MaseReference reference : {MaseReference::kTrain, MaseReference::kEvaluated}) {
    test::TempDir dir;
    const NaivePrediction naive = some_naive();
    const std::vector<PairPrediction> predictions = random_predictions(400, naive);
    SweepOptions options;
    options.thresholds = {0.1, 0.3, 0.5, 0.7, 0.9, 0.99};  // 0.99: no pairs
    options.mase_reference = reference;
    const SweepResult sweep = sweep_thresholds(predictions, naive, options);
    ASSERT_EQ(sweep.rows.back().pairs, 0u);
    write_predictions_npy(dir.file("predictions.npy"), predictions);
    EvalReportInfo info;
    info.plots = false;
    write_eval_report(dir.path(), sweep, options, predictions, naive, info);
    EXPECT_EQ(recompute(dir.path()), 0) << to_string(reference);

    std::ifstream in(dir.file("metrics.json"));
    nlohmann::json json = nlohmann::json::parse(in);
    json["rows"][1]["model"]["mase_t_l1"] =
        json["rows"][1]["model"]["mase_t_l1"].get<double>() * 1.001;
    test::write_file(dir.file("metrics.json"), json.dump());
    EXPECT_EQ(recompute(dir.path()), 1);
  }
}

}  // namespace
}  // namespace rpr
