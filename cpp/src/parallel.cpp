#include "graspopt/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define GRASPOPT_PAUSE() _mm_pause()
#else
#define GRASPOPT_PAUSE() std::this_thread::yield()
#endif

namespace graspopt {
namespace {

// How long a thread spins for new work (or for a loop's end) before it
// sleeps, and it yields the core between bursts of pauses. On a shared
// machine a spinning helper takes the core that its caller or another
// process needs: with 5 ms of spin, 2 threads beside 2 busy processes were
// 2.5-9x slower than one, and 8 threads 14-34x, whatever the load
// (bench/bench_threads.py); with 200 us, at most ~1.05x, and the idle
// speed-up is the same (a sleeping helper wakes within ~2 ms on this VM, and
// the caller does not wait for one that has not started: below).
constexpr std::chrono::microseconds kSpin{200};

template <class Ready>
bool spin_until(const Ready& ready) {
  const auto end = std::chrono::steady_clock::now() + kSpin;
  for (;;) {
    for (int k = 0; k < 64; ++k) {
      if (ready()) return true;
      GRASPOPT_PAUSE();
    }
    if (std::chrono::steady_clock::now() > end) return ready();
    std::this_thread::yield();
  }
}

// A helper's mailbox: kLoop offers it the current loop, which it claims by
// turning it into kBusy; the caller takes back an offer not yet claimed.
enum Work : int { kIdle = 0, kLoop = 1, kTask = 2, kStop = 3, kBusy = 4 };

}  // namespace

struct Workers::Team {
  // Each helper's mailbox on a cache line of its own: the caller writes it,
  // the helper spins on it.
  struct alignas(64) Helper {
    std::atomic<int> work{kIdle};
    std::thread thread;
  };
  std::vector<std::unique_ptr<Helper>> helpers;  // helper k is thread k + 1
  std::mutex mutex;                              // guards sleeping, with `changed`
  std::condition_variable changed;

  // The loop being run.
  const std::function<void(long, int)>* body = nullptr;
  long n = 0, chunk = 1;
  alignas(64) std::atomic<long> next{0};
  alignas(64) std::atomic<int> in_loop{0};  // helpers still in the loop
  std::exception_ptr error;
  std::mutex error_mutex;
  std::atomic<bool> looping{false};

  // The background task, on the last helper.
  std::function<void(int)> task;
  std::exception_ptr task_error;

  void set(Helper& h, int work) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      h.work.store(work, std::memory_order_release);
    }
    changed.notify_all();
  }
  template <class Ready>
  void wait(const Ready& ready) {
    if (spin_until(ready)) return;
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait(lock, ready);
  }

  void run_chunks(int thread) {
    try {
      for (;;) {
        const long begin = next.fetch_add(chunk);
        if (begin >= n) return;
        const long end = std::min(n, begin + chunk);
        for (long i = begin; i < end; ++i) (*body)(i, thread);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next.store(n);
    }
  }

  void helper_main(int k) {
    Helper& h = *helpers[static_cast<size_t>(k)];
    for (;;) {
      wait([&] { return h.work.load(std::memory_order_acquire) != kIdle; });
      const int work = h.work.load(std::memory_order_acquire);
      if (work == kStop) return;
      if (work == kLoop) {
        int offered = kLoop;
        if (!h.work.compare_exchange_strong(offered, kBusy, std::memory_order_acq_rel)) continue;  // taken back
        run_chunks(k + 1);
        h.work.store(kIdle, std::memory_order_release);
        if (in_loop.fetch_sub(1, std::memory_order_acq_rel) == 1) {
          std::lock_guard<std::mutex> lock(mutex);  // the caller may sleep on it
        }
        changed.notify_all();
      } else if (work == kTask) {
        try {
          task(k + 1);
        } catch (...) {
          task_error = std::current_exception();
        }
        set(h, kIdle);
      }
    }
  }
};

Workers::Workers(int threads) : threads_(std::max(1, threads)) {
  if (threads_ == 1) return;  // no team: loops run on the caller, and nothing is allocated
  team_ = std::make_unique<Team>();
  for (int k = 0; k + 1 < threads_; ++k) team_->helpers.push_back(std::make_unique<Team::Helper>());
  int started = 0;
  try {
    for (; started + 1 < threads_; ++started)
      team_->helpers[static_cast<size_t>(started)]->thread = std::thread([this, started] { team_->helper_main(started); });
  } catch (...) {  // the system refused a thread: stop the ones that run, then say so
    for (int k = 0; k < started; ++k) team_->set(*team_->helpers[static_cast<size_t>(k)], kStop);
    for (int k = 0; k < started; ++k) team_->helpers[static_cast<size_t>(k)]->thread.join();
    throw;
  }
}

Workers::~Workers() {
  if (!team_) return;
  Team& t = *team_;
  if (!t.helpers.empty()) {
    Team::Helper& last = *t.helpers.back();
    t.wait([&] { return last.work.load(std::memory_order_acquire) != kTask; });
  }
  for (auto& h : t.helpers) t.set(*h, kStop);
  for (auto& h : t.helpers) h->thread.join();
}

void Workers::parallel_for(long n, const std::function<void(long, int)>& body, long chunk) {
  if (n <= 0) return;
  if (!team_) {
    for (long i = 0; i < n; ++i) body(i, 0);
    return;
  }
  Team& t = *team_;
  if (t.looping) throw std::logic_error("Workers::parallel_for: loops do not nest");
  chunk = std::max(1L, chunk);
  std::vector<Team::Helper*> free;
  const long useful = (n + chunk - 1) / chunk - 1;  // more threads than chunks do nothing
  for (auto& h : t.helpers)
    if (static_cast<long>(free.size()) < useful && h->work.load(std::memory_order_acquire) == kIdle)
      free.push_back(h.get());
  if (free.empty()) {
    for (long i = 0; i < n; ++i) body(i, 0);
    return;
  }
  t.looping = true;
  t.body = &body;
  t.n = n;
  t.chunk = chunk;
  t.next.store(0);
  t.error = nullptr;
  t.in_loop.store(static_cast<int>(free.size()));
  for (Team::Helper* h : free) t.set(*h, kLoop);
  t.run_chunks(0);
  // Every chunk is handed out now. A helper that has not claimed its offer
  // yet (asleep, or without a core on a busy machine) is not waited for: the
  // caller takes the offer back, and waits only for helpers inside a chunk.
  for (Team::Helper* h : free) {
    int offered = kLoop;
    if (h->work.compare_exchange_strong(offered, kIdle, std::memory_order_acq_rel))
      t.in_loop.fetch_sub(1, std::memory_order_acq_rel);
  }
  t.wait([&] { return t.in_loop.load(std::memory_order_acquire) == 0; });
  t.looping = false;
  t.body = nullptr;
  if (t.error) std::rethrow_exception(t.error);
}

bool Workers::start_background(std::function<void(int)> task) {
  if (!team_) return false;
  Team& t = *team_;
  Team::Helper& last = *t.helpers.back();
  if (last.work.load(std::memory_order_acquire) != kIdle)
    throw std::logic_error("Workers::start_background: a background task is running already");
  t.task = std::move(task);
  t.task_error = nullptr;
  t.set(last, kTask);
  return true;
}

void Workers::finish_background() {
  if (!team_) return;
  Team& t = *team_;
  Team::Helper& last = *t.helpers.back();
  t.wait([&] { return last.work.load(std::memory_order_acquire) != kTask; });
  t.task = nullptr;
  if (t.task_error) std::rethrow_exception(std::exchange(t.task_error, nullptr));
}

void parallel_for(long n, int threads, const std::function<void(long, int)>& body, long chunk) {
  if (n <= 0) return;
  chunk = std::max(1L, chunk);
  threads = std::max(1, static_cast<int>(std::min<long>(threads, (n + chunk - 1) / chunk)));
  Workers workers(threads);
  workers.parallel_for(n, body, chunk);
}

}  // namespace graspopt
