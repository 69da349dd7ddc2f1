#include "eval/generalize.h"

#include <gtest/gtest.h>

#include <cmath>

#include "util/error.h"

namespace rpr {
namespace {

TEST(Generalize, SimilarityHandWorked) {
  DescriptorMatrix a(2, 2), b(1, 2);
  a << 1, 0, 0, 2;  // unit after normalisation: (1, 0), (0, 1)
  b << 1, 1;        // (1, 1) / sqrt 2
  const SimilarityStats ab = descriptor_similarity(a, b, false);
  EXPECT_EQ(ab.pairs, 2u);
  EXPECT_NEAR(ab.min, 1 / std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(ab.max, 1 / std::sqrt(2.0), 1e-6);
  // Within one set the self pairs are left out: (1,0).(0,1) = 0 both ways.
  const SimilarityStats aa = descriptor_similarity(a, a, true);
  EXPECT_EQ(aa.pairs, 2u);
  EXPECT_NEAR(aa.mean, 0.0, 1e-7);
  EXPECT_TRUE(std::isnan(descriptor_similarity(DescriptorMatrix(0, 2), b, false).mean));
  EXPECT_THROW(descriptor_similarity(a, DescriptorMatrix::Ones(1, 3), false), InputError);
}

TEST(Generalize, EvenSampleSpreadsOverTheRange) {
  EXPECT_EQ(even_sample(10, 5), (std::vector<size_t>{0, 2, 4, 6, 8}));
  EXPECT_EQ(even_sample(3, 5), (std::vector<size_t>{0, 1, 2}));
  EXPECT_TRUE(even_sample(0, 5).empty());
}

TEST(Generalize, TableThresholdMustBeInTheSweep) {
  GeneralizeResult r;
  r.threshold = 0.3;
  EXPECT_EQ(r.threshold_index(), 2u);
  r.threshold = 0.35;
  EXPECT_THROW(r.threshold_index(), ConfigError);
}

}  // namespace
}  // namespace rpr
