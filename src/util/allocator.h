#pragma once
// The process's heap policy for tensor work. glibc's malloc hands every freed block above its
// trim threshold back to the kernel and serves large blocks with fresh mmap()s, so a training or
// evaluation loop that frees and reallocates the same activation buffers every step pays page
// faults on every byte of them, every step (measured: 772k minor faults in 200 quick-config
// steps, about a tenth of the step time spent in the kernel). retain_freed_memory() makes the
// heap keep what it has grown to: freed blocks are reused, not unmapped and faulted in again.

#include <string>

namespace rpr {

struct AllocatorPolicy {
  bool applied = false;  // false: not glibc, or switched off by RPR_MALLOC_RETAIN=0
  std::string detail;    // what was set, for the log
};

// Idempotent; call once at start-up, before the first large allocation. The environment
// variable RPR_MALLOC_RETAIN=0 leaves the allocator as it is (e.g. under a preloaded jemalloc).
AllocatorPolicy retain_freed_memory();

}  // namespace rpr
