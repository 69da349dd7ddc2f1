#pragma once
// Figures of pair statistics, drawn by gnuplot (util/gnuplot.h). Each writer puts
// <stem>.dat, <stem>.gp and <stem>.png into `dir` and returns the PNG's path; it throws
// InputError when gnuplot is missing or fails (the data and script are written first).

#include <string>
#include <vector>

#include "data/pair_compare.h"
#include "data/pair_stats.h"

namespace rpr {

// Pairs per overlap bin, one bar group per bin and one bar per scene (pair file).
std::string plot_overlap_histogram(const std::vector<PairStats>& stats, const std::string& dir,
                                   const std::string& stem = "overlap_histogram");

// Score B against score A, one dot per joined pair (at most `max_points`, evenly subsampled),
// with the diagonal and the correlations in the title.
std::string plot_score_scatter(const PairComparison& comparison, const std::string& dir,
                               const std::string& stem = "score_scatter",
                               size_t max_points = 200000);

}  // namespace rpr
