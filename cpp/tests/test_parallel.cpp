// The search gives the same answer, bit for bit, on any number of threads
// (with 2 or more, a helper works beside its sequential part); the thread
// team itself is tested in test_thread_team.cpp.
#include "gtest_support.hpp"
#include "small_case1.hpp"

#include <graspopt/parallel.hpp>
#include <graspopt/search.hpp>

#include <cmath>
#include <string>

namespace {

// Bit for bit what the search on 1 thread gave: the answer, the LP count,
// the bound's eliminations, and the optimum's evaluation (every φ, the worst
// vertex, every torque there).
void expect_identical(const graspopt::SearchResult& r, const graspopt::SearchResult& one) {
  EXPECT_EQ(r.status, one.status);
  EXPECT_EQ(r.optimum_index, one.optimum_index);
  EXPECT_EQ(r.rho, one.rho);
  EXPECT_EQ(r.stats.lp_solves, one.stats.lp_solves);
  EXPECT_EQ(r.stats.eliminated, one.stats.eliminated);
  EXPECT_EQ(r.stats.feasible, one.stats.feasible);
  ASSERT_EQ(r.optimum.values.size(), one.optimum.values.size());
  for (size_t k = 0; k < r.optimum.values.size(); ++k)
    if (!(std::isnan(r.optimum.values[k]) && std::isnan(one.optimum.values[k])))
      EXPECT_EQ(r.optimum.values[k], one.optimum.values[k]) << "φ of the optimum at pose × vertex " << k;
  EXPECT_TRUE(r.optimum.result.worst == one.optimum.result.worst) << "the optimum's worst vertex";
  const Eigen::VectorXd &tau = r.optimum.result.at_worst.tau, &tau_one = one.optimum.result.at_worst.tau;
  ASSERT_EQ(tau.size(), tau_one.size());
  for (Eigen::Index k = 0; k < tau.size(); ++k) EXPECT_EQ(tau[k], tau_one[k]) << "τ_" << k << " at the worst vertex";
}

// The search on 1 to 4 threads, by branch and bound and by exhaustive
// search: the same result to the bit (with 2 or more threads the helper
// makes LP blocks beside the refinement, and the optimum is swept on all),
// and branch and bound = exhaustive search.
TEST(Parallel, SearchThreads) {
  const graspopt::Scenario s = graspopt_test_scenarios::small_case1();
  graspopt::SearchOptions o;
  graspopt::SearchResult one, ex;
  for (bool exhaustive : {false, true}) {
    o.exhaustive = exhaustive;
    o.threads = 1;
    const graspopt::SearchResult first = graspopt::solve(s, o);
    EXPECT_EQ(first.status, graspopt::SearchStatus::Optimal);
    for (int threads = 2; threads <= 4; ++threads) {
      SCOPED_TRACE(std::string(exhaustive ? "exhaustive" : "branch and bound") + " on " + std::to_string(threads) +
                   " threads vs 1");
      o.threads = threads;
      expect_identical(graspopt::solve(s, o), first);
    }
    (exhaustive ? ex : one) = first;
  }
  EXPECT_EQ(ex.optimum_index, one.optimum_index);
  EXPECT_LE(std::abs(ex.rho - one.rho), 1e-12);
  // evaluate() on a team kept by the caller, used again and again.
  graspopt::Workers w(2);
  const graspopt::Candidate c = graspopt::candidate_at(s, one.optimum_index);
  for (int k = 0; k < 3; ++k) {
    const graspopt::Evaluation e = graspopt::evaluate(s, c, w);
    EXPECT_TRUE(e.feasible) << "evaluation " << k;
    EXPECT_EQ(e.result.rho, one.rho) << "evaluation " << k << " on a kept team vs solve()";
  }
}

}  // namespace

