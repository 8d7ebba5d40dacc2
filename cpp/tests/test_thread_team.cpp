// The thread team of graspopt (parallel.hpp): a Workers team runs every item
// of a loop exactly once, on thread numbers it owns, loop after loop; errors
// come back to the caller; a background task runs beside the caller while
// loops use the other threads. These tests need parallel.cpp alone, so the
// default tier runs them under ThreadSanitizer without building the rest of
// the library there (scripts/test.sh); test_parallel.cpp runs the search on
// several threads.
#include <graspopt/parallel.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using graspopt::Workers;

// Every item once, each on a thread number below threads().
bool covers_once(Workers& w, long n, long chunk) {
  std::vector<std::atomic<int>> hits(static_cast<size_t>(n));
  for (auto& h : hits) h.store(0);
  std::atomic<bool> bad_thread{false};
  w.parallel_for(n, [&](long i, int thread) {
    hits[static_cast<size_t>(i)].fetch_add(1);
    if (thread < 0 || thread >= w.threads()) bad_thread.store(true);
  }, chunk);
  for (auto& h : hits)
    if (h.load() != 1) return false;
  return !bad_thread.load();
}

TEST(Parallel, Loops) {
  for (int threads = 1; threads <= 4; ++threads) {
    Workers w(threads);
    EXPECT_EQ(w.threads(), threads);
    for (long n : {0L, 1L, 3L, 64L, 1000L, 4097L})
      for (long chunk : {1L, 7L, 64L, 5000L})
        EXPECT_TRUE(covers_once(w, n, chunk)) << threads << " threads, " << n << " items, chunks of " << chunk;
    // Many short loops in a row on one team (the search runs a dozen).
    bool all = true;
    for (int k = 0; k < 300; ++k) all = all && covers_once(w, 50, 1);
    EXPECT_TRUE(all) << "300 short loops on one team of " << threads;
  }
  // The threads do share the work: with 2 threads and items that wait for
  // each other, both threads must be in the loop at once.
  Workers two(2);
  std::atomic<int> arrived{0};
  std::atomic<bool> met{false};
  two.parallel_for(2, [&](long, int) {
    arrived.fetch_add(1);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (arrived.load() < 2 && std::chrono::steady_clock::now() < end) std::this_thread::yield();
    if (arrived.load() == 2) met.store(true);
  }, 1);
  EXPECT_TRUE(met.load()) << "the two items of a loop on 2 threads never ran at once";
  // A zero or negative count is one thread.
  EXPECT_EQ(Workers(0).threads(), 1);
  EXPECT_EQ(Workers(-3).threads(), 1);
  // The loop of a single run of threads.
  std::vector<int> once(100, 0);
  graspopt::parallel_for(100, 3, [&](long i, int) { ++once[static_cast<size_t>(i)]; }, 8);
  bool each = true;
  for (int c : once) each = each && c == 1;
  EXPECT_TRUE(each) << "graspopt::parallel_for ran an item other than once";
}

TEST(Parallel, Errors) {
  Workers w(3);
  bool caught = false;
  try {
    w.parallel_for(1000, [&](long i, int) {
      if (i == 517) throw std::runtime_error("item 517");
    }, 4);
  } catch (const std::runtime_error& e) {
    caught = std::string(e.what()) == "item 517";
  }
  EXPECT_TRUE(caught) << "the item's std::runtime_error(\"item 517\") should reach the caller";
  EXPECT_TRUE(covers_once(w, 1000, 4));  // the team still works
  bool nested = false;
  try {
    w.parallel_for(10, [&](long, int) { w.parallel_for(10, [](long, int) {}, 1); }, 1);
  } catch (const std::logic_error&) {
    nested = true;
  }
  EXPECT_TRUE(nested) << "a nested parallel_for should throw std::logic_error";
  EXPECT_TRUE(covers_once(w, 100, 1));
}

TEST(Parallel, Background) {
  Workers one(1);
  bool ran = false;
  EXPECT_FALSE(one.start_background([&](int) { ran = true; }));
  EXPECT_FALSE(ran);
  one.finish_background();  // nothing to wait for

  Workers two(2);
  std::atomic<bool> go{false}, done{false};
  std::atomic<int> task_thread{-1};
  EXPECT_TRUE(two.start_background([&](int thread) {
    task_thread.store(thread);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!go.load() && std::chrono::steady_clock::now() < end) std::this_thread::yield();
    done.store(go.load());
  }));
  // The task waits for the caller: it runs beside it. Meanwhile a loop runs
  // on the caller alone (thread 0), its helper being busy.
  std::atomic<bool> only_caller{true};
  two.parallel_for(200, [&](long, int thread) {
    if (thread != 0) only_caller.store(false);
  }, 1);
  EXPECT_TRUE(only_caller.load()) << "with its helper busy, a loop ran on a thread other than the caller";
  bool twice = false;
  try {
    two.start_background([](int) {});
  } catch (const std::logic_error&) {
    twice = true;
  }
  EXPECT_TRUE(twice) << "a second background task should throw std::logic_error";
  go.store(true);
  two.finish_background();
  EXPECT_TRUE(done.load()) << "the background task ended before the caller let it";
  EXPECT_EQ(task_thread.load(), 1);
  EXPECT_TRUE(covers_once(two, 500, 3));  // both threads again

  Workers three(3);
  three.start_background([](int) { throw std::runtime_error("from the task"); });
  bool rethrown = false;
  try {
    three.finish_background();
  } catch (const std::runtime_error& e) {
    rethrown = std::string(e.what()) == "from the task";
  }
  EXPECT_TRUE(rethrown) << "finish_background() should rethrow the task's error";
  // With its last helper busy, a loop of three uses the caller and helper 1.
  std::atomic<bool> hold{true};
  three.start_background([&](int) {
    while (hold.load()) std::this_thread::yield();
  });
  std::atomic<bool> third_used{false};
  three.parallel_for(300, [&](long, int thread) {
    if (thread == 2) third_used.store(true);
  }, 1);
  EXPECT_FALSE(third_used.load()) << "the loop used the helper that runs the background task";
  hold.store(false);
  three.finish_background();
}

}  // namespace
