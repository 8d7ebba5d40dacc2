// graspopt: deterministic parallel loops. Work items are independent and
// write only their own slots, so results do not depend on the thread count.
#pragma once

#include <functional>
#include <memory>
#include <thread>

namespace graspopt {

/// The thread count to use: `requested`, or every core when it is 0.
/// The most threads a search or an evaluation takes (more is refused): far
/// beyond any useful count, well below what starting them would exhaust.
constexpr int kMaxThreads = 1024;

inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

/// \brief A team of threads kept for a run of parallel loops: the caller is
/// thread 0 and `threads - 1` helpers wait between loops. Starting a thread
/// costs longer than some of the search's loops (docs/decisions.md,
/// "Speed"), and a helper kept warm keeps its caches and its malloc arena.
///
/// One helper can also run a background task while the caller goes on (the
/// search prefetches with it); loops started meanwhile use the other threads.
/// A team is used from one thread at a time, and loops do not nest. A team
/// of one thread is nothing: its loops run on the caller, with no allocation.
class Workers {
 public:
  explicit Workers(int threads);
  ~Workers();
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  int threads() const { return threads_; }

  /// \brief Run body(i, thread) for i in [0, n), items handed out in chunks;
  /// `thread` in [0, threads()) names the thread (for per-thread scratch).
  /// The first exception thrown by a body is rethrown here.
  void parallel_for(long n, const std::function<void(long, int)>& body, long chunk = 64);

  /// \brief Start task(thread) on the last helper and return at once; false
  /// (and nothing run) with a single thread. finish_background() waits for it.
  bool start_background(std::function<void(int)> task);
  /// Wait for the background task; rethrows what it threw.
  void finish_background();

 private:
  struct Team;
  int threads_;
  std::unique_ptr<Team> team_;
};

/// \brief Run body(i, thread) for i in [0, n) on `threads` threads started
/// for this loop alone (a Workers team serves a run of loops better).
void parallel_for(long n, int threads, const std::function<void(long, int)>& body, long chunk = 64);

}  // namespace graspopt
