// graspopt: a deterministic parallel loop. Work items are independent and
// write only their own slots, so results do not depend on the thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace graspopt {

/// The thread count to use: `requested`, or every core when it is 0.
inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

/// \brief Run body(i, thread) for i in [0, n) on `threads` threads, items
/// handed out in chunks. The first exception thrown by a body is rethrown.
inline void parallel_for(long n, int threads, const std::function<void(long, int)>& body, long chunk = 64) {
  if (n <= 0) return;
  threads = std::max(1, std::min<int>(threads, static_cast<int>((n + chunk - 1) / chunk)));
  if (threads == 1) {
    for (long i = 0; i < n; ++i) body(i, 0);
    return;
  }
  std::atomic<long> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int t) {
    try {
      for (;;) {
        const long begin = next.fetch_add(chunk);
        if (begin >= n) return;
        const long end = std::min(n, begin + chunk);
        for (long i = begin; i < end; ++i) body(i, t);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next.store(n);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace graspopt
