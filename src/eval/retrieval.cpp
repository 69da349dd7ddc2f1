#include "eval/retrieval.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "util/error.h"
#include "util/parallel.h"

#ifdef RPR_WITH_FAISS
#include <faiss/Index.h>
#include <faiss/IndexFlat.h>
#include <faiss/IndexIVFFlat.h>
#include <faiss/MetricType.h>
#endif

namespace rpr {

void RetrievalOptions::check() const {
  if (method != "exact" && method != "faiss_ivf") {
    throw ConfigError(str_cat("method must be exact or faiss_ivf (got '", method, "')"));
  }
  if (method == "faiss_ivf" && !faiss_available()) {
    throw ConfigError(
        "method faiss_ivf needs a build with FAISS (libfaiss-dev, -DRPR_WITH_FAISS=ON)");
  }
  if (k < 1) throw ConfigError(str_cat("k must be >= 1 (got ", k, ")"));
  if (threads < 0) throw ConfigError(str_cat("threads must be >= 0 (got ", threads, ")"));
  if (faiss_nlist < 0) throw ConfigError("faiss_nlist must be >= 0");
  if (faiss_nprobe < 1) throw ConfigError("faiss_nprobe must be >= 1");
}

bool faiss_available() {
#ifdef RPR_WITH_FAISS
  return true;
#else
  return false;
#endif
}

void normalise_rows(DescriptorMatrix* matrix) {
  for (Eigen::Index r = 0; r < matrix->rows(); ++r) {
    const float norm = matrix->row(r).norm();
    if (!(norm > 0) || !std::isfinite(norm)) {
      throw InputError(str_cat("descriptor row ", r, " has norm ", norm, " (expected > 0)"));
    }
    matrix->row(r) /= norm;
  }
}

#ifdef RPR_WITH_FAISS
struct DescriptorDatabase::FaissIndex {
  std::unique_ptr<faiss::IndexFlatIP> quantizer;
  std::unique_ptr<faiss::IndexIVFFlat> index;
};
#else
struct DescriptorDatabase::FaissIndex {};
#endif

DescriptorDatabase::DescriptorDatabase(DescriptorMatrix descriptors,
                                       const RetrievalOptions& options)
    : descriptors_(std::move(descriptors)), options_(options) {
  options_.check();
  if (descriptors_.rows() == 0) throw InputError("descriptor database is empty (no map images)");
  normalise_rows(&descriptors_);
#ifdef RPR_WITH_FAISS
  if (options_.method == "faiss_ivf") {
    const int n = size();
    const int nlist = options_.faiss_nlist > 0
                          ? options_.faiss_nlist
                          : std::max(1, std::min(n, static_cast<int>(4 * std::sqrt(n))));
    faiss_ = std::make_unique<FaissIndex>();
    faiss_->quantizer = std::make_unique<faiss::IndexFlatIP>(dim());
    faiss_->index = std::make_unique<faiss::IndexIVFFlat>(faiss_->quantizer.get(), dim(), nlist,
                                                          faiss::METRIC_INNER_PRODUCT);
    faiss_->index->train(n, descriptors_.data());
    faiss_->index->add(n, descriptors_.data());
    faiss_->index->nprobe = options_.faiss_nprobe;
  }
#endif
}

DescriptorDatabase::~DescriptorDatabase() = default;
DescriptorDatabase::DescriptorDatabase(DescriptorDatabase&&) noexcept = default;

Neighbours DescriptorDatabase::search(const DescriptorMatrix& queries, int k) const {
  if (k < 1 || k > size()) {
    throw ConfigError(
        str_cat("retrieval k = ", k, " must be in [1, ", size(), "] (the database size)"));
  }
  if (queries.cols() != dim()) {
    throw InputError(
        str_cat("query descriptors have ", queries.cols(), " dimensions, the database ", dim()));
  }
#ifdef RPR_WITH_FAISS
  if (faiss_) {
    DescriptorMatrix normalised = queries;
    normalise_rows(&normalised);
    Neighbours out;
    out.k = k;
    std::vector<faiss::Index::idx_t> labels(static_cast<size_t>(queries.rows()) * k);
    out.similarity.resize(labels.size());
    faiss_->index->search(queries.rows(), normalised.data(), k, out.similarity.data(),
                          labels.data());
    out.index.assign(labels.begin(), labels.end());
    return out;
  }
#endif
  return search_exact(queries, k);
}

Neighbours DescriptorDatabase::search_exact(const DescriptorMatrix& queries, int k) const {
  DescriptorMatrix normalised = queries;
  normalise_rows(&normalised);
  const Eigen::Index nq = normalised.rows();
  Neighbours out;
  out.k = k;
  out.index.assign(static_cast<size_t>(nq) * k, -1);
  out.similarity.assign(static_cast<size_t>(nq) * k, -2.0f);
  // Blocks of queries x blocks of the database: the product of two blocks stays in cache, and
  // each query keeps a running top-k (a small sorted array).
  constexpr Eigen::Index kQueryBlock = 64;
  constexpr Eigen::Index kDatabaseBlock = 4096;
  const Eigen::Index n = descriptors_.rows();
  const size_t query_blocks = static_cast<size_t>((nq + kQueryBlock - 1) / kQueryBlock);
  parallel_for(query_blocks, options_.threads, 1, [&](size_t begin, size_t end, int) {
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> scores;
    for (size_t block = begin; block < end; ++block) {
      const Eigen::Index q0 = static_cast<Eigen::Index>(block) * kQueryBlock;
      const Eigen::Index q_count = std::min(kQueryBlock, nq - q0);
      for (Eigen::Index d0 = 0; d0 < n; d0 += kDatabaseBlock) {
        const Eigen::Index d_count = std::min(kDatabaseBlock, n - d0);
        scores.noalias() =
            normalised.middleRows(q0, q_count) * descriptors_.middleRows(d0, d_count).transpose();
        for (Eigen::Index q = 0; q < q_count; ++q) {
          float* best = &out.similarity[static_cast<size_t>(q0 + q) * k];
          int* best_index = &out.index[static_cast<size_t>(q0 + q) * k];
          const float* row = scores.row(q).data();
          for (Eigen::Index d = 0; d < d_count; ++d) {
            const float s = row[d];
            if (s <= best[k - 1]) continue;
            int slot = k - 1;
            while (slot > 0 && best[slot - 1] < s) {
              best[slot] = best[slot - 1];
              best_index[slot] = best_index[slot - 1];
              --slot;
            }
            best[slot] = s;
            best_index[slot] = static_cast<int>(d0 + d);
          }
        }
      }
    }
  });
  return out;
}

double recall_at_1(const Neighbours& approximate, const Neighbours& exact) {
  const size_t queries = exact.k > 0 ? exact.index.size() / exact.k : 0;
  if (queries == 0) return NAN;
  size_t hits = 0;
  for (size_t q = 0; q < queries; ++q) {
    hits += approximate.index[q * approximate.k] == exact.index[q * exact.k];
  }
  return static_cast<double>(hits) / queries;
}

}  // namespace rpr
