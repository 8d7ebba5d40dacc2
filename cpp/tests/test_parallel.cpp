// The threads of graspopt: a Workers team runs every item of a loop exactly
// once, on thread numbers it owns, loop after loop; errors come back to the
// caller; a background task runs beside the caller while loops use the other
// threads. And the search gives the same answer, bit for bit, on any number
// of threads (with 2 or more, a helper works beside its sequential part).
#include "check.hpp"
#include "small_case1.hpp"

#include <graspopt/parallel.hpp>
#include <graspopt/search.hpp>

#include <atomic>
#include <chrono>
#include <stdexcept>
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

void test_loops() {
  for (int threads = 1; threads <= 4; ++threads) {
    Workers w(threads);
    CHECK(w.threads() == threads);
    for (long n : {0L, 1L, 3L, 64L, 1000L, 4097L})
      for (long chunk : {1L, 7L, 64L, 5000L}) CHECK(covers_once(w, n, chunk));
    // Many short loops in a row on one team (the search runs a dozen).
    bool all = true;
    for (int k = 0; k < 300; ++k) all = all && covers_once(w, 50, 1);
    CHECK(all);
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
  CHECK(met.load());
  // A zero or negative count is one thread.
  CHECK(Workers(0).threads() == 1);
  CHECK(Workers(-3).threads() == 1);
  // The loop of a single run of threads.
  std::vector<int> once(100, 0);
  graspopt::parallel_for(100, 3, [&](long i, int) { ++once[static_cast<size_t>(i)]; }, 8);
  bool each = true;
  for (int c : once) each = each && c == 1;
  CHECK(each);
}

void test_errors() {
  Workers w(3);
  bool caught = false;
  try {
    w.parallel_for(1000, [&](long i, int) {
      if (i == 517) throw std::runtime_error("item 517");
    }, 4);
  } catch (const std::runtime_error& e) {
    caught = std::string(e.what()) == "item 517";
  }
  CHECK(caught);
  CHECK(covers_once(w, 1000, 4));  // the team still works
  bool nested = false;
  try {
    w.parallel_for(10, [&](long, int) { w.parallel_for(10, [](long, int) {}, 1); }, 1);
  } catch (const std::logic_error&) {
    nested = true;
  }
  CHECK(nested);
  CHECK(covers_once(w, 100, 1));
}

void test_background() {
  Workers one(1);
  bool ran = false;
  CHECK(!one.start_background([&](int) { ran = true; }));
  CHECK(!ran);
  one.finish_background();  // nothing to wait for

  Workers two(2);
  std::atomic<bool> go{false}, done{false};
  std::atomic<int> task_thread{-1};
  CHECK(two.start_background([&](int thread) {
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
  CHECK(only_caller.load());
  bool twice = false;
  try {
    two.start_background([](int) {});
  } catch (const std::logic_error&) {
    twice = true;
  }
  CHECK(twice);
  go.store(true);
  two.finish_background();
  CHECK(done.load());
  CHECK(task_thread.load() == 1);
  CHECK(covers_once(two, 500, 3));  // both threads again

  Workers three(3);
  three.start_background([](int) { throw std::runtime_error("from the task"); });
  bool rethrown = false;
  try {
    three.finish_background();
  } catch (const std::runtime_error& e) {
    rethrown = std::string(e.what()) == "from the task";
  }
  CHECK(rethrown);
  // With its last helper busy, a loop of three uses the caller and helper 1.
  std::atomic<bool> hold{true};
  three.start_background([&](int) {
    while (hold.load()) std::this_thread::yield();
  });
  std::atomic<bool> third_used{false};
  three.parallel_for(300, [&](long, int thread) {
    if (thread == 2) third_used.store(true);
  }, 1);
  CHECK(!third_used.load());
  hold.store(false);
  three.finish_background();
}

// The search on 1 to 4 threads: the same answer, the same LPs, the same
// evaluation of the optimum to the bit (with 2 or more threads the helper
// makes LP blocks beside the refinement, and the optimum is swept on all),
// and branch and bound = exhaustive search.
void test_search_threads() {
  const graspopt::Scenario s = graspopt_test_scenarios::small_case1();
  graspopt::SearchOptions o;
  o.threads = 1;
  const graspopt::SearchResult one = graspopt::solve(s, o);
  CHECK(one.status == graspopt::SearchStatus::Optimal);
  for (int threads = 2; threads <= 4; ++threads) {
    o.threads = threads;
    const graspopt::SearchResult r = graspopt::solve(s, o);
    CHECK(r.status == one.status);
    CHECK(r.optimum_index == one.optimum_index);
    CHECK(r.rho == one.rho);
    CHECK(r.stats.lp_solves == one.stats.lp_solves);
    CHECK(r.stats.feasible == one.stats.feasible);
    CHECK(r.optimum.values.size() == one.optimum.values.size());
    bool same_values = r.optimum.values.size() == one.optimum.values.size();
    for (size_t k = 0; same_values && k < r.optimum.values.size(); ++k)
      same_values = (r.optimum.values[k] == one.optimum.values[k]) ||
                    (std::isnan(r.optimum.values[k]) && std::isnan(one.optimum.values[k]));
    CHECK(same_values);
    CHECK(r.optimum.result.worst == one.optimum.result.worst);
    CHECK(r.optimum.result.at_worst.tau == one.optimum.result.at_worst.tau);
  }
  o.threads = 2;
  o.exhaustive = true;
  const graspopt::SearchResult ex = graspopt::solve(s, o);
  CHECK(ex.optimum_index == one.optimum_index);
  CHECK(std::abs(ex.rho - one.rho) <= 1e-12);
  // evaluate() on a team kept by the caller, used again and again.
  Workers w(2);
  const graspopt::Candidate c = graspopt::candidate_at(s, one.optimum_index);
  for (int k = 0; k < 3; ++k) {
    const graspopt::Evaluation e = graspopt::evaluate(s, c, w);
    CHECK(e.feasible && e.result.rho == one.rho);
  }
}

}  // namespace

int main() {
  test_loops();
  test_errors();
  test_background();
  test_search_threads();
  return graspopt_test::finish("test_parallel");
}
