#include "eval/retrieval.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "test_util.h"
#include "util/error.h"

namespace rpr {
namespace {

DescriptorMatrix random_descriptors(int rows, int dim) {
  std::normal_distribution<float> normal;
  DescriptorMatrix m(rows, dim);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < dim; ++c) m(r, c) = normal(test::rng());
  }
  return m;
}

TEST(Retrieval, ExactTopKEqualsBruteForceSort) {
  const DescriptorMatrix database = random_descriptors(5000, 32);
  const DescriptorMatrix queries = random_descriptors(100, 32);
  RetrievalOptions options;
  options.threads = 2;
  const DescriptorDatabase db(database, options);
  const Neighbours found = db.search(queries, 5);
  for (int q = 0; q < 100; ++q) {
    // Independent: cosine similarity by hand, full sort.
    std::vector<std::pair<float, int>> all;
    for (int d = 0; d < 5000; ++d) {
      const float cosine =
          queries.row(q).dot(database.row(d)) / (queries.row(q).norm() * database.row(d).norm());
      all.emplace_back(cosine, d);
    }
    std::sort(all.begin(), all.end(), std::greater<>());
    for (int k = 0; k < 5; ++k) {
      EXPECT_EQ(found.index[q * 5 + k], all[k].second) << q << " " << k;
      EXPECT_NEAR(found.similarity[q * 5 + k], all[k].first, 1e-5);
    }
  }
}

TEST(Retrieval, QueryEqualToADatabaseRowFindsIt) {
  const DescriptorMatrix database = random_descriptors(300, 16);
  const DescriptorDatabase db(database, RetrievalOptions{});
  const Neighbours found = db.search(database.middleRows(10, 20) * 3.0f, 1);
  for (int q = 0; q < 20; ++q) {
    EXPECT_EQ(found.index[q], 10 + q);
    EXPECT_NEAR(found.similarity[q], 1.0f, 1e-5);
  }
}

TEST(Retrieval, BadInput) {
  EXPECT_THROW(DescriptorDatabase(DescriptorMatrix(0, 8), RetrievalOptions{}), InputError);
  const DescriptorDatabase db(random_descriptors(10, 8), RetrievalOptions{});
  try {
    db.search(random_descriptors(2, 8), 11);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("[1, 10]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(db.search(random_descriptors(2, 9), 1), InputError);
  DescriptorMatrix zero = DescriptorMatrix::Zero(3, 8);
  EXPECT_THROW(DescriptorDatabase(zero, RetrievalOptions{}), InputError);
  RetrievalOptions bad;
  bad.method = "annoy";
  EXPECT_THROW(bad.check(), ConfigError);
}

TEST(Retrieval, FaissIvfRecall) {
  if (!faiss_available()) GTEST_SKIP() << "built without FAISS";
  // Clustered data: IVF with enough probes finds the exact neighbour almost always.
  const DescriptorMatrix centres = random_descriptors(20, 32);
  DescriptorMatrix database(4000, 32);
  std::normal_distribution<float> noise(0, 0.3f);
  for (int r = 0; r < 4000; ++r) {
    for (int c = 0; c < 32; ++c) database(r, c) = centres(r % 20, c) + noise(test::rng());
  }
  RetrievalOptions options;
  options.method = "faiss_ivf";
  options.faiss_nprobe = 16;
  const DescriptorDatabase approx(database, options);
  const DescriptorDatabase exact(database, RetrievalOptions{});
  const DescriptorMatrix queries = database.topRows(200) + 0.05f * random_descriptors(200, 32);
  EXPECT_GT(recall_at_1(approx.search(queries, 1), exact.search(queries, 1)), 0.9);
}

}  // namespace
}  // namespace rpr
