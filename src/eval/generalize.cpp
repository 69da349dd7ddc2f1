#include "eval/generalize.h"

#include <algorithm>

#include "util/error.h"

namespace rpr {

SimilarityStats descriptor_similarity(const DescriptorMatrix& a, const DescriptorMatrix& b,
                                      bool same_set) {
  SimilarityStats stats;
  if (a.rows() == 0 || b.rows() == 0) return stats;
  if (a.cols() != b.cols()) {
    throw InputError(str_cat("descriptor similarity: ", a.cols(), "- and ", b.cols(),
                             "-dimensional descriptors"));
  }
  DescriptorMatrix na = a, nb = b;
  normalise_rows(&na);
  normalise_rows(&nb);
  const Eigen::MatrixXf s = na * nb.transpose();
  double sum = 0.0;
  double lo = INFINITY, hi = -INFINITY;
  for (Eigen::Index i = 0; i < s.rows(); ++i) {
    for (Eigen::Index j = 0; j < s.cols(); ++j) {
      if (same_set && i == j) continue;
      const double v = s(i, j);
      sum += v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      ++stats.pairs;
    }
  }
  if (stats.pairs == 0) return stats;
  stats.min = lo;
  stats.max = hi;
  stats.mean = sum / static_cast<double>(stats.pairs);
  return stats;
}

std::vector<size_t> even_sample(size_t n, size_t count) {
  std::vector<size_t> out;
  if (n == 0 || count == 0) return out;
  if (n <= count) {
    for (size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  for (size_t i = 0; i < count; ++i) out.push_back(i * n / count);
  return out;
}

size_t GeneralizeResult::threshold_index() const {
  for (size_t i = 0; i < sweep.thresholds.size(); ++i) {
    if (std::abs(sweep.thresholds[i] - threshold) < 1e-9) return i;
  }
  throw ConfigError(str_cat("generalize.threshold ", threshold, " must be one of eval.thresholds"));
}

}  // namespace rpr
