#include "eval/eval_report.h"
#include "eval/generalize_report.h"
#include "eval/reloc_report.h"
#include "eval/sweep_report.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "small_sweep.h"
#include "test_util.h"
#include "util/files.h"
#include "util/gnuplot.h"

namespace rpr {
namespace {

TEST(Report, EvalReportSaysNaForEmptyThresholdsEverywhere) {
  test::TempDir dir;
  SweepOptions options;
  std::vector<PairPrediction> predictions;
  NaivePrediction naive;
  const SweepResult sweep = test::small_sweep(options, &predictions, &naive);
  EvalReportInfo info;
  info.scene = "tiny";
  info.plots = gnuplot_available();
  const ReportFiles files = write_eval_report(dir.path(), sweep, options, predictions, naive, info);
  EXPECT_TRUE(files.warnings.empty()) << files.warnings.front();
  const std::string md = read_file(files.markdown);
  EXPECT_NE(md.find("### overlap >= 0.9\n\nNo test pairs at this threshold"), std::string::npos);
  EXPECT_NE(md.find("| 0.9 | 0 | n/a (no test pairs)"), std::string::npos);
  EXPECT_NE(md.find("| 0.1 | 40 |"), std::string::npos);
  const nlohmann::json json = nlohmann::json::parse(read_file(dir.file("metrics.json")));
  EXPECT_EQ(json["rows"].size(), 9u);
  EXPECT_TRUE(json["rows"][8]["model"]["median_t"].is_null());
  EXPECT_TRUE(json["rows"][0]["model"]["median_t"].is_number());
  EXPECT_NEAR(json["rows"][0]["naive"]["mase_t_l1"].get<double>(), 1.0, 1e-12);
  // metrics.csv: a header and two rows per threshold, empty fields for n/a.
  const std::string csv = read_file(dir.file("metrics.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 9);
  EXPECT_NE(csv.find("0.9,model,0,,"), std::string::npos);
  if (info.plots) {
    for (const char* png : {"errors_translation", "errors_rotation", "auc", "translation_scatter",
                            "pair_histogram", "subspace_diameter"}) {
      EXPECT_TRUE(is_file(dir.file(std::string("plots/") + png + ".png"))) << png;
      EXPECT_NE(md.find(std::string("(plots/") + png + ".png)"), std::string::npos) << png;
    }
  }
}

TEST(Report, RelocReportListsEveryEstimateAndQuery) {
  test::TempDir dir;
  RelocResult result;
  result.k = 3;
  result.has_naive = true;
  for (int i = 0; i < 5; ++i) {
    RelocQuery q;
    q.query = i;
    q.anchors = {0, 1, 2};
    q.similarity = {0.9f, 0.8f, 0.7f};
    q.anchor_overlap = 0.1 * i;
    q.best_overlap = 0.5;
    q.truth = test::random_pose();
    q.retrieval = q.top1 = q.fused = q.naive = q.truth;
    result.queries.push_back(q);
  }
  const std::vector<std::pair<double, double>> thresholds = {{0.05, 5.0}};
  result.retrieval = result.top1 = result.fused = result.naive =
      summarize_errors({0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, thresholds);
  RelocOptions options;
  options.thresholds = thresholds;
  RelocReportInfo info;
  info.plots = gnuplot_available();
  const ReportFiles files = write_reloc_report(dir.path(), result, options, {"m0", "m1", "m2"},
                                               {"q0", "q1", "q2", "q3", "q4"}, info);
  const std::string md = read_file(files.markdown);
  for (const char* row :
       {"retrieval only", "model, top-1 anchor", "model, fused top-3", "naive model"}) {
    EXPECT_NE(md.find(row), std::string::npos) << row;
  }
  const std::string queries = read_file(dir.file("queries.csv"));
  EXPECT_EQ(std::count(queries.begin(), queries.end(), '\n'), 6);
  EXPECT_NE(queries.find("0,q0,0,m0,0.8999999762,0,0.5,0 1 2,"), std::string::npos)
      << queries.substr(0, 400);
  if (info.plots) {
    EXPECT_TRUE(is_file(dir.file("plots/reloc_errors.png")));
    EXPECT_TRUE(is_file(dir.file("plots/reloc_overlap.png")));
  }
}

TEST(Report, GeneralizeTablesAreSceneBySceneWithSimilarity) {
  test::TempDir dir;
  GeneralizeResult r;
  r.scenes = {"a", "b"};
  r.trained = {"a"};
  r.checkpoints = {"a.pt"};
  std::vector<PairPrediction> predictions;
  NaivePrediction naive;
  const SweepResult sweep = test::small_sweep(r.sweep, &predictions, &naive);
  r.cells = {{GeneralizeCell{"a", "a", sweep},
              GeneralizeCell{"a", "b", sweep_thresholds({}, naive, r.sweep)}}};
  r.similarity_model = "a";
  r.similarity_samples = 4;
  r.similarity = {{SimilarityStats{0.1, 0.5, 0.9, 12}, SimilarityStats{-0.2, 0.1, 0.3, 16}},
                  {SimilarityStats{-0.2, 0.1, 0.3, 16}, SimilarityStats{0.2, 0.6, 0.8, 12}}};
  const ReportFiles files = write_generalize_report(dir.path(), r, "", gnuplot_available());
  const std::string md = read_file(files.markdown);
  EXPECT_NE(md.find("| trained on \\ evaluated on | a | b |"), std::string::npos);
  EXPECT_NE(md.find("| a | 20 (same) | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("0.1000 / 0.5000 / 0.9000"), std::string::npos);
  const std::string csv = read_file(dir.file("generalize.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 9 * 2);
  if (gnuplot_available()) {
    EXPECT_TRUE(is_file(dir.file("plots/generalize_heatmap.png")));
    EXPECT_TRUE(is_file(dir.file("plots/similarity.png")));
  }
}

TEST(Report, FormatMetric) {
  EXPECT_EQ(format_metric(NAN), "n/a");
  EXPECT_EQ(format_metric(0.12345), "0.1235");
  EXPECT_EQ(format_metric(12.345), "12.35");
  EXPECT_EQ(format_metric(0.0001234), "1.234e-04");
}

}  // namespace
}  // namespace rpr
