#include "data/pair_compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "data/pair_plots.h"
#include "test_util.h"
#include "util/error.h"
#include "util/files.h"
#include "util/gnuplot.h"

namespace rpr {
namespace {

TEST(Correlation, PearsonAndSpearmanOnHandComputedData) {
  // Deviations from the means: dx = (-1.5, -0.5, 0.5, 1.5), dy = (-1.5, 0.5, -0.5, 1.5);
  // sum dx dy = 2.25 - 0.25 - 0.25 + 2.25 = 4, sum dx^2 = sum dy^2 = 5, so r = 4 / 5.
  const std::vector<double> x = {1, 2, 3, 4};
  const std::vector<double> y = {1, 3, 2, 4};
  EXPECT_NEAR(pearson_correlation(x, y), 0.8, 1e-12);
  EXPECT_NEAR(spearman_correlation(x, y), 0.8, 1e-12);
  // Spearman sees only the order: a monotone transform gives rho = 1, r < 1.
  const std::vector<double> cubes = {1, 8, 27, 64};
  EXPECT_NEAR(spearman_correlation(x, cubes), 1.0, 1e-12);
  EXPECT_LT(pearson_correlation(x, cubes), 0.99);
  EXPECT_NEAR(pearson_correlation(x, {8, 6, 4, 2}), -1.0, 1e-12);
  EXPECT_TRUE(std::isnan(pearson_correlation({1, 1, 1}, {1, 2, 3})));
  EXPECT_TRUE(std::isnan(pearson_correlation({1}, {1})));
}

TEST(Correlation, TiesShareTheAverageRank) {
  EXPECT_EQ(average_ranks({10, 20, 20, 30}), (std::vector<double>{1, 2.5, 2.5, 4}));
  EXPECT_EQ(average_ranks({5, 5, 5}), (std::vector<double>{2, 2, 2}));
  EXPECT_EQ(average_ranks({3, 1, 2}), (std::vector<double>{3, 1, 2}));
}

PairSet make_set(const std::vector<std::tuple<uint32_t, uint32_t, float>>& pairs,
                 const std::string& method) {
  PairSet set;
  set.info.scene = "s";
  set.info.anchor_split = set.info.query_split = "train";
  set.info.anchor_names = set.info.query_names = {"f0", "f1", "f2", "f3"};
  set.info.method = method;
  for (const auto& [a, q, s] : pairs) {
    PairRecord r;
    r.anchor = a;
    r.query = q;
    r.score = s;
    set.pairs.push_back(r);
  }
  return set;
}

TEST(ComparePairSets, JoinsOnAnchorAndQuery) {
  // Unsorted input; (0, 1) is in both, (0, 2) only in A, (1, 2) only in B.
  const PairSet a = make_set({{0, 2, 0.3f}, {0, 1, 0.5f}}, "frustum");
  const PairSet b = make_set({{1, 2, 0.9f}, {0, 1, 0.4f}}, "depth");
  const PairComparison c = compare_pair_sets(a, b, "frustum", "depth");
  EXPECT_EQ(c.both, 1u);
  EXPECT_EQ(c.only_a, 1u);
  EXPECT_EQ(c.only_b, 1u);
  ASSERT_TRUE(c.union_join);
  ASSERT_EQ(c.score_a.size(), 3u);
  EXPECT_EQ(c.anchor, (std::vector<uint32_t>{0, 0, 1}));
  EXPECT_EQ(c.query, (std::vector<uint32_t>{1, 2, 2}));
  EXPECT_EQ(c.score_a, (std::vector<float>{0.5f, 0.3f, 0.0f}));
  EXPECT_EQ(c.score_b, (std::vector<float>{0.4f, 0.0f, 0.9f}));
  EXPECT_NEAR(c.pearson, pearson_correlation({0.5f, 0.3f, 0.0f}, {0.4f, 0.0f, 0.9f}), 1e-12);
  EXPECT_TRUE(std::isnan(c.pearson_both));  // one common pair
  EXPECT_EQ(c.bin_count[0], 1u);            // score_a 0 falls in bin 0
  EXPECT_EQ(c.bin_count[3], 1u);
  EXPECT_EQ(c.bin_count[5], 1u);
  EXPECT_NEAR(c.bin_mean_b[5], 0.4, 1e-6);
  EXPECT_THAT(comparison_markdown(c), testing::HasSubstr("| 1 | 1 | 1 | 3 (union, absent = 0)"));
  EXPECT_THAT(comparison_json(c), testing::HasSubstr("\"join\": \"union\""));
}

TEST(ComparePairSets, FilteredFilesJoinOnTheIntersection) {
  PairSet a = make_set({{0, 2, 0.3f}, {0, 1, 0.5f}, {2, 3, 0.7f}}, "frustum");
  const PairSet b = make_set({{0, 1, 0.4f}, {1, 2, 0.9f}, {2, 3, 0.6f}}, "depth");
  a.info.min_score = 0.2;
  const PairComparison c = compare_pair_sets(a, b, "frustum", "depth");
  EXPECT_FALSE(c.union_join);
  EXPECT_EQ(c.score_a, (std::vector<float>{0.5f, 0.7f}));
  EXPECT_EQ(c.score_b, (std::vector<float>{0.4f, 0.6f}));
  EXPECT_NEAR(c.pearson, 1.0, 1e-9);
}

TEST(ComparePairSets, DifferentFramesAreAnError) {
  const PairSet a = make_set({{0, 1, 0.5f}}, "frustum");
  PairSet b = make_set({{0, 1, 0.5f}}, "depth");
  b.info.query_names[3] = "other";
  try {
    compare_pair_sets(a, b, "frustum", "depth", "a.npy", "b.npy");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("a.npy and b.npy were not mined on the same frames"));
  }
}

TEST(PairPlots, HistogramAndScatterArePngs) {
  if (!gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  test::TempDir dir;
  PairStats s;
  s.scene = "chess";
  s.bins = {5, 7, 9, 3, 2, 1, 1, 0, 0, 4};
  PairStats t = s;
  t.scene = "fire";
  const std::string histogram = plot_overlap_histogram({s, t}, dir.path());
  const cv::Mat h = cv::imread(histogram);
  ASSERT_FALSE(h.empty()) << histogram;
  EXPECT_EQ(h.cols, 1000);
  EXPECT_EQ(h.rows, 600);
  EXPECT_TRUE(is_file(dir.file("overlap_histogram.gp")));
  EXPECT_TRUE(is_file(dir.file("overlap_histogram.dat")));

  const PairComparison c =
      compare_pair_sets(make_set({{0, 1, 0.5f}, {0, 2, 0.2f}}, "frustum"),
                        make_set({{0, 1, 0.6f}, {0, 2, 0.1f}}, "depth"), "frustum", "depth");
  const cv::Mat scatter = cv::imread(plot_score_scatter(c, dir.path()));
  ASSERT_FALSE(scatter.empty());
  EXPECT_EQ(scatter.cols, 800);
}

}  // namespace
}  // namespace rpr
