#pragma once
// Image retrieval for relocalization (SPEC sections 1 and 6): a database of L2-normalised
// descriptors of the map (train split) images, searched by cosine similarity (= inner product
// of unit vectors). The exact search is a blocked matrix product with a running top-k per query
// (Eigen; all cores). Where rpr is built with FAISS (Debian's libfaiss-dev, RPR_WITH_FAISS), an
// approximate IVF index is an option for large maps.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace rpr {

// Row-major descriptor matrix: one row per image.
using DescriptorMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct RetrievalOptions {
  std::string method = "exact";  // "exact" | "faiss_ivf" (needs a FAISS build)
  int k = 1;                     // neighbours per query, 1 <= k <= database size
  int threads = 0;               // 0 = all cores
  int faiss_nlist = 0;           // IVF lists; 0 = 4 sqrt(N)
  int faiss_nprobe = 8;          // IVF lists visited per query

  void check() const;  // throws ConfigError naming the field
};

struct Neighbours {
  std::vector<int> index;         // [queries x k], database row of each neighbour, best first
  std::vector<float> similarity;  // [queries x k], cosine similarity
  int k = 0;
};

// True when this build has FAISS.
bool faiss_available();

class DescriptorDatabase {
 public:
  // Takes the database descriptors (rows need not be normalised: they are normalised here).
  // Throws InputError for an empty database or rows of norm 0.
  DescriptorDatabase(DescriptorMatrix descriptors, const RetrievalOptions& options);
  ~DescriptorDatabase();
  DescriptorDatabase(DescriptorDatabase&&) noexcept;

  // The k most similar database rows of each query row. Throws ConfigError when k exceeds the
  // database size or the dimensions differ.
  Neighbours search(const DescriptorMatrix& queries, int k) const;

  int size() const { return static_cast<int>(descriptors_.rows()); }
  int dim() const { return static_cast<int>(descriptors_.cols()); }

 private:
  Neighbours search_exact(const DescriptorMatrix& queries, int k) const;

  DescriptorMatrix descriptors_;
  RetrievalOptions options_;
  struct FaissIndex;
  std::unique_ptr<FaissIndex> faiss_;
};

// Normalises each row to unit L2 norm in place; throws InputError for a zero row.
void normalise_rows(DescriptorMatrix* matrix);

// Fraction of queries whose top-1 equals the exact top-1 (recall@1 of an approximate search).
double recall_at_1(const Neighbours& approximate, const Neighbours& exact);

}  // namespace rpr
