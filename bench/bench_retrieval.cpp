// Retrieval benchmark: queries/s of the exact cosine search at 10k, 100k and 1M database
// descriptors (256-d, synthetic clustered vectors), and of FAISS IVF with its recall@1 against
// the exact search. Prints a Markdown table.
#include <chrono>
#include <cstdio>
#include <random>

#include "eval/retrieval.h"

namespace {

rpr::DescriptorMatrix clustered(int rows, int dim, int clusters, std::mt19937& rng) {
  std::normal_distribution<float> normal;
  rpr::DescriptorMatrix centres(clusters, dim);
  for (int r = 0; r < clusters; ++r) {
    for (int c = 0; c < dim; ++c) centres(r, c) = normal(rng);
  }
  rpr::DescriptorMatrix m(rows, dim);
  for (int r = 0; r < rows; ++r) {
    const int centre = static_cast<int>(rng() % clusters);
    for (int c = 0; c < dim; ++c) m(r, c) = centres(centre, c) + 0.5f * normal(rng);
  }
  return m;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main() {
  constexpr int kDim = 256;
  std::mt19937 rng(7);
  std::printf("| database | queries | method | build s | queries/s | recall@1 vs exact |\n");
  std::printf("|---:|---:|---|---:|---:|---:|\n");
  for (int size : {10000, 100000, 1000000}) {
    const rpr::DescriptorMatrix database = clustered(size, kDim, 1000, rng);
    const int query_count = size >= 1000000 ? 200 : 1000;
    rpr::DescriptorMatrix queries = database.topRows(query_count);
    std::normal_distribution<float> noise(0, 0.2f);
    for (int r = 0; r < query_count; ++r) {
      for (int c = 0; c < kDim; ++c) queries(r, c) += noise(rng);
    }
    auto start = std::chrono::steady_clock::now();
    const rpr::DescriptorDatabase exact(database, rpr::RetrievalOptions{});
    const double exact_build = seconds_since(start);
    start = std::chrono::steady_clock::now();
    const rpr::Neighbours truth = exact.search(queries, 1);
    const double exact_search = seconds_since(start);
    std::printf("| %d | %d | exact | %.2f | %.0f | 1 |\n", size, query_count, exact_build,
                query_count / exact_search);
    std::fflush(stdout);
    if (!rpr::faiss_available()) continue;
    rpr::RetrievalOptions options;
    options.method = "faiss_ivf";
    start = std::chrono::steady_clock::now();
    const rpr::DescriptorDatabase approx(database, options);
    const double faiss_build = seconds_since(start);
    start = std::chrono::steady_clock::now();
    const rpr::Neighbours found = approx.search(queries, 1);
    const double faiss_search = seconds_since(start);
    std::printf("| %d | %d | faiss_ivf (nlist %d, nprobe %d) | %.2f | %.0f | %.3f |\n", size,
                query_count, static_cast<int>(4 * std::sqrt(size)), options.faiss_nprobe,
                faiss_build, query_count / faiss_search, rpr::recall_at_1(found, truth));
    std::fflush(stdout);
  }
  return 0;
}
