#include "util/allocator.h"

#include <cstdlib>
#include <cstring>
#include <mutex>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace rpr {

AllocatorPolicy retain_freed_memory() {
  static std::once_flag once;
  static AllocatorPolicy policy;
  std::call_once(once, [] {
    const char* env = std::getenv("RPR_MALLOC_RETAIN");
    if (env != nullptr && std::strcmp(env, "0") == 0) {
      policy.detail = "RPR_MALLOC_RETAIN=0: allocator left as it is";
      return;
    }
#if defined(__GLIBC__)
    // No mmap()ed blocks: every block comes from the arenas' heaps and goes back to them. Free
    // memory at the top of a heap is returned to the kernel only beyond 1 GiB, and the main heap
    // grows in 64 MiB steps.
    const bool ok = mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1 &&
                    mallopt(M_TOP_PAD, 64 << 20) == 1;
    policy.applied = ok;
    policy.detail = ok ? "glibc malloc: no mmap blocks, trim threshold 1 GiB, 64 MiB top pad"
                       : "glibc malloc: mallopt refused the settings";
#else
    policy.detail = "not glibc: allocator left as it is";
#endif
  });
  return policy;
}

}  // namespace rpr
