#pragma once
// A minimal parallel loop over an index range on std::thread, with dynamic chunking so that
// uneven work (pair culling makes rows very uneven) balances across threads.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace rpr {

// Number of threads to use: `requested` when > 0, else all hardware threads.
int resolve_threads(int requested);

// Calls body(begin, end, thread_index) over [0, n) in chunks of `chunk` indices, on `threads`
// threads (resolved with resolve_threads). The first exception thrown by a body is rethrown.
template <typename Body>
void parallel_for(size_t n, int threads, size_t chunk, Body&& body) {
  threads = resolve_threads(threads);
  chunk = std::max<size_t>(chunk, 1);
  const size_t chunks = (n + chunk - 1) / chunk;
  threads = static_cast<int>(std::min<size_t>(threads, std::max<size_t>(chunks, 1)));
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int thread_index) {
    while (true) {
      const size_t c = next.fetch_add(1);
      if (c >= chunks) return;
      try {
        body(c * chunk, std::min(n, (c + 1) * chunk), thread_index);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(chunks);
        return;
      }
    }
  };
  if (threads <= 1) {
    worker(0);
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker, t);
    for (auto& thread : pool) thread.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace rpr
