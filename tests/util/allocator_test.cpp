// The heap policy of util/allocator.h: a block freed and allocated again is served from memory
// the process already has, without page faults. Its own test binary: the policy is process-wide.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>

#include "util/allocator.h"

namespace rpr {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizedHeap = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitizedHeap = true;
#else
constexpr bool kSanitizedHeap = false;
#endif
#else
constexpr bool kSanitizedHeap = false;
#endif

long minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// Allocates `bytes`, writes one byte per page, frees it; returns the minor faults it took.
long faults_of_one_pass(size_t bytes) {
  const long page = sysconf(_SC_PAGESIZE);
  const long before = minor_faults();
  auto* volatile block = static_cast<unsigned char*>(std::malloc(bytes));
  if (block == nullptr) return -1;
  for (size_t i = 0; i < bytes; i += static_cast<size_t>(page)) block[i] = 1;
  std::free(block);
  return minor_faults() - before;
}

TEST(Allocator, AFreedBlockIsReusedWithoutPageFaults) {
  if (kSanitizedHeap) GTEST_SKIP() << "the sanitizer's allocator replaces malloc";
  const AllocatorPolicy policy = retain_freed_memory();
  ASSERT_TRUE(policy.applied) << policy.detail;
  EXPECT_TRUE(retain_freed_memory().applied);  // idempotent
  // 48 MiB: above glibc's largest dynamic mmap threshold (32 MiB), so without the policy every
  // pass would be a fresh mmap() and fault in all 12,288 pages again.
  constexpr size_t kBytes = size_t{48} << 20;
  const long pages = static_cast<long>(kBytes / static_cast<size_t>(sysconf(_SC_PAGESIZE)));
  const long first = faults_of_one_pass(kBytes);
  ASSERT_GE(first, 0);
  EXPECT_GT(first, pages / 2);  // the first pass does fault the block in (the count works)
  for (int pass = 0; pass < 3; ++pass) {
    EXPECT_LT(faults_of_one_pass(kBytes), pages / 20) << "pass " << pass + 2;
  }
}

}  // namespace
}  // namespace rpr
