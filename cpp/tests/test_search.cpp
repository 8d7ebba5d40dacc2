// The search (eq. (13): the best candidate, proved optimal) through the
// public API only (graspopt/search.hpp) on the small Case I: branch and
// bound against exhaustive search, the optimum evaluated again on its own, a
// subsample, the progress callback stopping it, bad options, and a scenario
// with no feasible candidate. (The same result on 1-4 threads, both methods,
// is Parallel.SearchThreads: the ThreadSanitizer run builds only that test.)
#include "gtest_support.hpp"
#include "small_case1.hpp"

#include <graspopt/candidates.hpp>
#include <graspopt/diagnose.hpp>
#include <graspopt/errors.hpp>
#include <graspopt/parallel.hpp>
#include <graspopt/search.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace {

using graspopt::Scenario;
using graspopt::SearchOptions;
using graspopt::SearchResult;
using graspopt::SearchStatus;

// One solve of the small Case I per process (ctest runs each case alone).
const SearchResult& branch_and_bound() {
  static const SearchResult r = graspopt::solve(graspopt_test_scenarios::small_case1());
  return r;
}

TEST(Search, BranchAndBoundEqualsExhaustiveSearch) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  const SearchResult& bb = branch_and_bound();
  SearchOptions o;
  o.exhaustive = true;
  const SearchResult ex = graspopt::solve(s, o);
  ASSERT_EQ(bb.status, SearchStatus::Optimal) << bb.reason;
  ASSERT_EQ(ex.status, SearchStatus::Optimal) << ex.reason;
  EXPECT_EQ(bb.stats.method, graspopt::SearchMethod::BranchAndBound);
  EXPECT_EQ(ex.stats.method, graspopt::SearchMethod::Exhaustive);
  EXPECT_EQ(ex.optimum_index, bb.optimum_index);
  EXPECT_NEAR(ex.rho, bb.rho, 1e-12);
  EXPECT_GE(ex.stats.lp_solves, bb.stats.lp_solves) << "exhaustive search solves every LP the bound could skip";
  EXPECT_EQ(ex.stats.eliminated, 0) << "exhaustive search has no bound";
  EXPECT_EQ(ex.stats.feasible, bb.stats.feasible);
  EXPECT_TRUE(bb.optimum.enveloping()) << "the small Case I is built around an enveloping optimum";
}

// The optimum, evaluated again on its own, is the candidate of that index
// and has the same ρ.
TEST(Search, EvaluatingTheOptimumGivesItsRho) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  const SearchResult& r = branch_and_bound();
  ASSERT_EQ(r.status, SearchStatus::Optimal) << r.reason;
  const graspopt::Candidate c = graspopt::candidate_at(s, r.optimum_index);
  EXPECT_EQ(r.optimum.candidate.points, c.points);
  EXPECT_EQ(r.optimum.candidate.base, c.base);
  const graspopt::Evaluation e = graspopt::evaluate(s, r.optimum.candidate);
  EXPECT_TRUE(e.feasible) << e.reason;
  EXPECT_EQ(e.rejection, graspopt::Rejection::None);
  EXPECT_EQ(e.rho(), r.rho) << "Evaluation::rho() is the value, as in Python";
  EXPECT_EQ(r.optimum.result.rho, r.rho);
}

// A subsample searches fewer candidates: its best is no better than the
// full optimum, the same seed gives the same result, and its optimum's index
// is in the full search space's order.
TEST(Search, SubsampleIsNoBetterAndRepeatable) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  const SearchResult& full = branch_and_bound();
  SearchOptions o;
  o.subsample = full.stats.candidates / 4;
  o.seed = 12;
  const SearchResult a = graspopt::solve(s, o), b = graspopt::solve(s, o);
  EXPECT_EQ(a.stats.candidates, o.subsample);
  ASSERT_EQ(a.status, SearchStatus::Optimal) << a.reason;
  EXPECT_GE(a.rho, full.rho);
  EXPECT_EQ(b.status, a.status);
  EXPECT_EQ(b.rho, a.rho);
  EXPECT_EQ(b.optimum_index, a.optimum_index);
  EXPECT_EQ(b.stats.feasible, a.stats.feasible);
  EXPECT_EQ(b.stats.lp_solves, a.stats.lp_solves);
  EXPECT_EQ(graspopt::evaluate(s, graspopt::candidate_at(s, a.optimum_index)).result.rho, a.rho);
  // As many as there are, or more: the whole space.
  o.subsample = full.stats.candidates;
  const SearchResult all = graspopt::solve(s, o);
  EXPECT_EQ(all.stats.candidates, full.stats.candidates);
  EXPECT_EQ(all.optimum_index, full.optimum_index);
  EXPECT_EQ(all.rho, full.rho);
}

// The progress callback sees the count settle up to every feasible
// candidate with the incumbent ending at ρ; returning false stops the search.
TEST(Search, ProgressReportsAndStops) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  SearchOptions o;
  long calls = 0;
  graspopt::Progress last;
  o.progress = [&](const graspopt::Progress& p) {
    ++calls;
    EXPECT_LE(p.done, p.total);
    EXPECT_LE(p.incumbent, last.incumbent) << "the incumbent never gets worse";
    last = p;
    return true;
  };
  const SearchResult r = graspopt::solve(s, o);
  ASSERT_EQ(r.status, SearchStatus::Optimal) << r.reason;
  EXPECT_GT(calls, 0);
  EXPECT_EQ(last.total, r.stats.feasible);
  EXPECT_EQ(last.done, last.total);
  EXPECT_NEAR(last.incumbent, r.rho, 1e-12) << "the bound's value vs the optimum evaluated in full";

  o.progress = [](const graspopt::Progress&) { return false; };
  const SearchResult stopped = graspopt::solve(s, o);
  EXPECT_EQ(stopped.status, SearchStatus::Interrupted);
  EXPECT_FALSE(stopped.reason.empty());
}

// Stopped early (the callback at each of its first reports of the search
// phase, or the time limit): the best candidate solved so far is no better
// than the optimum, and the lower bound no higher.
TEST(Search, StoppedEarlyKeepsTheBestSoFarAndAProvenBound) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  const SearchResult& full = branch_and_bound();
  ASSERT_EQ(full.status, SearchStatus::Optimal);
  EXPECT_EQ(full.lower_bound, full.rho);
  for (int stop_at = 1; stop_at <= 4; ++stop_at) {
    SCOPED_TRACE("stopped at search report " + std::to_string(stop_at));
    SearchOptions o;
    int reports = 0;
    o.progress = [&](const graspopt::Progress& p) { return std::string(p.phase) != "search" || ++reports < stop_at; };
    const SearchResult r = graspopt::solve(s, o);
    if (r.status == SearchStatus::Optimal) break;  // fewer reports than that
    ASSERT_EQ(r.status, SearchStatus::Interrupted);
    // Every candidate has its probe value by the first report of the search.
    ASSERT_FALSE(std::isnan(r.lower_bound));
    EXPECT_LE(r.lower_bound, full.rho + 1e-12);
    if (r.optimum_index >= 0) {
      EXPECT_GE(r.rho, full.rho - 1e-12);
      EXPECT_LE(r.lower_bound, r.rho);
      EXPECT_NEAR(r.optimum.result.rho, r.rho, 1e-12);
    }
  }
  SearchOptions o;
  o.time_limit = 1e-9;  // over before step 1 ends: nothing bounded
  const SearchResult quick = graspopt::solve(s, o);
  EXPECT_EQ(quick.status, SearchStatus::Stopped);
  EXPECT_NE(quick.reason.find("time limit"), std::string::npos) << quick.reason;
  EXPECT_TRUE(std::isnan(quick.lower_bound));
  EXPECT_EQ(quick.optimum_index, -1);
  o.time_limit = 3600.0;  // generous: the optimum, as without a limit
  const SearchResult slow = graspopt::solve(s, o);
  ASSERT_EQ(slow.status, SearchStatus::Optimal);
  EXPECT_EQ(slow.optimum_index, full.optimum_index);
  EXPECT_EQ(slow.rho, full.rho);
}

TEST(Search, RefusesInvalidOptions) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  SearchOptions o;
  o.subsample = -1;
  EXPECT_INVALID(graspopt::solve(s, o), "subsample");
  for (double limit : {std::nan(""), -1.0}) {
    o = SearchOptions{};
    o.time_limit = limit;
    EXPECT_INVALID(graspopt::solve(s, o), "time_limit");
  }
  for (int threads : {-1, graspopt::kMaxThreads + 1}) {
    o = SearchOptions{};
    o.threads = threads;
    EXPECT_INVALID(graspopt::solve(s, o), "threads");
  }
  for (double epsilon : {std::nan(""), -1e-9, std::numeric_limits<double>::infinity()}) {
    SCOPED_TRACE("epsilon " + std::to_string(epsilon));
    o = SearchOptions{};
    o.epsilon = epsilon;
    EXPECT_INVALID(graspopt::solve(s, o), "epsilon");
  }
}

// Bases far from the object (farther than l1 + l2 from every candidate
// point): no candidate passes step 1, every one as unreachable.
TEST(Search, NoFeasibleCandidateIsInfeasible) {
  Scenario s = graspopt_test_scenarios::small_case1();
  s.search.bases = {{0.0, -1.0, 0.0}, {1.0, 0.0, 0.0}};
  s.search.grid_nx = s.search.grid_ny = 0;
  const SearchResult r = graspopt::solve(s);
  EXPECT_EQ(r.status, SearchStatus::Infeasible);
  EXPECT_NE(r.reason.find("step 1"), std::string::npos) << "reason: " << r.reason;
  EXPECT_EQ(r.optimum_index, -1);
  EXPECT_TRUE(std::isinf(r.rho));
  EXPECT_EQ(r.stats.feasible, 0);
  EXPECT_EQ(r.stats.lp_solves, 0);
  const long P = static_cast<long>(s.object.candidates.size());
  EXPECT_EQ(r.stats.rejected, (std::map<std::string, long>{{"unreachable", 2 * P * (P - 1)}}));
}

}  // namespace

namespace {

// diagnose_step1's candidate counts are the search's own step-1 tally, rule by rule.
TEST(Search, DiagnoseCountsAreTheSearchsTally) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  const graspopt::Step1Diagnosis d = graspopt::diagnose_step1(s, 2);
  const SearchResult& r = branch_and_bound();
  long total = 0;
  for (size_t k = 0; k < graspopt::kRejectionKinds; ++k) total += static_cast<long>(d.candidates[k]);
  EXPECT_EQ(total, r.stats.candidates);
  EXPECT_EQ(d.candidates[0], r.stats.feasible);
  for (size_t k = 1; k < graspopt::kRejectionKinds; ++k) {
    const std::string rule = graspopt::to_string(static_cast<graspopt::Rejection>(k));
    const auto it = r.stats.rejected.find(rule);
    EXPECT_EQ(d.candidates[k], it == r.stats.rejected.end() ? 0 : it->second) << rule;
  }
  // every track of every clear base counted once
  std::int64_t tracks = 0;
  for (const auto& per_rule : d.tracks)
    for (const auto& per_finger : per_rule)
      for (std::int64_t n : per_finger) tracks += n;
  EXPECT_EQ(tracks, (d.bases - d.bases_touching) * static_cast<std::int64_t>(s.hand.fingers.size()) *
                        static_cast<std::int64_t>(s.object.candidates.size()));
}

// A search space beyond a 64-bit count is refused, never wrapped.
TEST(Search, CandidateCountOverflowIsRefused) {
  Scenario s = graspopt_test_scenarios::small_case1();
  while (s.hand.fingers.size() < 20) s.hand.fingers.push_back(s.hand.fingers[0]);
  for (int i = 0; i < 30; ++i) s.object.candidates.push_back(s.object.candidates[0]);
  EXPECT_THROW(graspopt::count_candidates(s), graspopt::FieldError);
}

}  // namespace
