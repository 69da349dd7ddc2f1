#pragma once
// How two overlap scores of the same pairs relate (e.g. frustum vs depth reprojection): two
// pair files mined on the same frames are joined on (anchor, query), and the scores compared
// by Pearson and Spearman correlation, a table of B's mean score per bin of A's score, and a
// scatter plot (pair_plots.h).
//
// A pair file keeps only pairs with score > 0 (culled pairs score 0 too). When neither file was
// filtered (min_score 0, max_score 1), a pair absent from one file scores 0 there, and the
// comparison runs over the union; otherwise the absent scores are unknown and it runs over the
// pairs in both files only. Correlations over the pairs in both files are always reported.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "data/pair_file.h"

namespace rpr {

// Pearson's r of two equally long samples; NaN when shorter than 2 or either is constant.
double pearson_correlation(const std::vector<double>& x, const std::vector<double>& y);
// Ranks 1..n, ties sharing their average rank.
std::vector<double> average_ranks(const std::vector<double>& values);
// Spearman's rho: Pearson's r of the average ranks.
double spearman_correlation(const std::vector<double>& x, const std::vector<double>& y);

struct PairComparison {
  std::string label_a;           // e.g. "frustum"
  std::string label_b;           // e.g. "depth"
  uint64_t both = 0;             // pairs in both files
  uint64_t only_a = 0;           // pairs only in A
  uint64_t only_b = 0;           // pairs only in B
  bool union_join = false;       // rows below are the union (absent = 0), else the intersection
  std::vector<uint32_t> anchor;  // joined rows, sorted by (anchor, query)
  std::vector<uint32_t> query;
  std::vector<float> score_a;
  std::vector<float> score_b;
  double pearson = 0.0;  // over the joined rows
  double spearman = 0.0;
  double pearson_both = 0.0;  // over the pairs in both files
  double spearman_both = 0.0;
  std::array<uint64_t, 10> bin_count{};  // joined rows per bin of score_a (bin 0 includes 0)
  std::array<double, 10> bin_mean_b{};   // mean score_b per bin (NaN when empty)
};

// Joins `a` and `b`. Throws InputError when they were not mined on the same frames (scene,
// splits and frame names must agree), naming both files.
PairComparison compare_pair_sets(const PairSet& a, const PairSet& b, const std::string& label_a,
                                 const std::string& label_b, const std::string& file_a = "A",
                                 const std::string& file_b = "B");

// Summary as Markdown and JSON text; the joined rows as CSV
// (anchor,query,anchor_name,query_name,score_<label_a>,score_<label_b>).
std::string comparison_markdown(const PairComparison& comparison);
std::string comparison_json(const PairComparison& comparison);
void write_comparison_csv(const std::string& path, const PairComparison& comparison,
                          const PairSetInfo& info);

}  // namespace rpr
