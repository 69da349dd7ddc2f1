#pragma once
// The thread pool of the BLAS library that libtorch's CPU matrix products call. Debian's libtorch
// is built against the system BLAS (BLAS_INFO=generic), which is OpenBLAS's pthread flavour where
// scripts/install_deps.sh installs it: a second pool, beside torch's OpenMP one, whose threads
// spin after every call. In training, where the products are small and each is followed by
// OpenMP convolutions, those spinning threads take the cores from OpenMP (measured in the
// quick config on 2 cores: 205 pairs/s with OpenBLAS's 2 threads, 275 with 1). Large products
// (the decoder over 65,536-pair batches in evaluation) do gain from BLAS threads, so the pool is
// narrowed only for the scope that asks for it.
//
// The library is found at run time (dlsym): OpenBLAS (openblas_set_num_threads) or BLIS
// (bli_thread_set_num_threads); with any other BLAS (single-threaded netlib, or none) this does
// nothing and says so.

#include <string>

namespace rpr {

class ScopedBlasThreads {
 public:
  // threads >= 1: the BLAS pool's size for this object's lifetime; 0: leave it as it is.
  explicit ScopedBlasThreads(int threads);
  ~ScopedBlasThreads();
  ScopedBlasThreads(const ScopedBlasThreads&) = delete;
  ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;

  // What was done, for the log: "OpenBLAS: 2 -> 1 threads", "no threaded BLAS found", ...
  const std::string& description() const { return description_; }

 private:
  void (*set_)(int) = nullptr;
  int previous_ = 0;
  std::string description_;
};

}  // namespace rpr
