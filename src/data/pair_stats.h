#pragma once
// Pair statistics (SPEC sections 4 and 6): counts per overlap bin [0+, 0.1), [0.1, 0.2), ...,
// [0.9, 1.0] (0+ = score > 0; the last bin includes 1), and the subspace diameter
// mean|t| + 2 std|t| (population std) of the pairs with score >= tau for each threshold tau.

#include <array>
#include <string>
#include <vector>

#include "data/pair_file.h"

namespace rpr {

// mean(x) + 2 std(x), std with divisor N; NaN for an empty set.
double subspace_diameter(const std::vector<double>& translation_norms);

// The default thresholds 0.1, 0.2, ..., 0.9.
std::vector<double> default_thresholds();

struct PairStats {
  std::string scene;
  uint64_t total = 0;               // pairs in the set (all with score > 0)
  std::array<uint64_t, 10> bins{};  // counts per bin
  std::vector<double> thresholds;   // tau values
  std::vector<uint64_t> count_at;   // pairs with score >= tau
  std::vector<double> mean_t_at;    // mean |t| of those (NaN when none)
  std::vector<double> diameter_at;  // subspace diameter of those (NaN when none)
};

// Bin index of a score in (0, 1]: floor(10 s) clamped to 9.
int overlap_bin(float score);

PairStats compute_pair_stats(const PairSet& set, const std::vector<double>& thresholds);

// Tables over one or more scenes: a row per scene. Bin counts and diameters.
std::string bins_csv(const std::vector<PairStats>& stats);
std::string bins_markdown(const std::vector<PairStats>& stats);
std::string diameter_csv(const std::vector<PairStats>& stats);
std::string diameter_markdown(const std::vector<PairStats>& stats);

}  // namespace rpr
