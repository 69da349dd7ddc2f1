#include "util/blas_threads.h"

#include <dlfcn.h>

#include "util/error.h"

namespace rpr {

namespace {

template <typename F>
F lookup(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_DEFAULT, name));  // NOLINT: dlsym's own interface
}

}  // namespace

ScopedBlasThreads::ScopedBlasThreads(int threads) {
  if (threads <= 0) {
    description_ = "BLAS threads left as they are";
    return;
  }
  using Set = void (*)(int);
  using Get = int (*)();
  struct Library {
    const char* name;
    const char* set;
    const char* get;
  };
  for (const Library& library :
       {Library{"OpenBLAS", "openblas_set_num_threads", "openblas_get_num_threads"},
        Library{"BLIS", "bli_thread_set_num_threads", "bli_thread_get_num_threads"}}) {
    const auto set = lookup<Set>(library.set);
    const auto get = lookup<Get>(library.get);
    if (set == nullptr || get == nullptr) continue;
    previous_ = get();
    set_ = set;
    set_(threads);
    description_ = str_cat(library.name, ": ", previous_, " -> ", threads, " thread(s)");
    return;
  }
  description_ = "no threaded BLAS library found (nothing to set)";
}

ScopedBlasThreads::~ScopedBlasThreads() {
  if (set_ != nullptr && previous_ > 0) set_(previous_);
}

}  // namespace rpr
