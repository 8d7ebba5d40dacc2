// graspopt internals: what every method of the search shares: the feasible
// candidates, the threads and their scratch, progress and the statistics.
#pragma once

#include "graspopt/parallel.hpp"
#include "graspopt/search.hpp"
#include "graspopt/subproblem1.hpp"

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <vector>

namespace graspopt {
namespace detail {

class LpBlockCache;

using Clock = std::chrono::steady_clock;
inline double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// A candidate that passed step 1: its index and its fingers' tracks.
struct FeasibleCandidate {
  long index = 0;
  std::vector<const FingerTrack*> fingers;
};

/// Per thread, on cache lines of its own: the threads write these at every LP.
struct alignas(64) ThreadState {
  Subproblem1Workspace sp1;
  long solves = 0;
};

/// Where the search stands (feasible candidates settled, the incumbent ρ̂),
/// told to the caller's progress callback, which may stop the search.
class SearchProgress {
 public:
  SearchProgress(const SearchOptions& options, long total) : callback_(options.progress), total_(total) {}
  /// Tell the callback; false once it has asked to stop.
  bool report() {
    if (callback_ && !interrupted_) interrupted_ = !callback_(Progress{settled_, total_, incumbent_});
    return !interrupted_;
  }
  void settle() { ++settled_; }
  void settled_up_to(long n) { settled_ = n; }
  long settled() const { return settled_; }
  void improve(double rho) { incumbent_ = std::min(incumbent_, rho); }
  double incumbent() const { return incumbent_; }
  bool interrupted() const { return interrupted_; }

 private:
  const std::function<bool(const Progress&)>& callback_;
  long total_;
  long settled_ = 0;
  double incumbent_ = lp::kInfinity;
  bool interrupted_ = false;
};

/// Everything a method of the search (branch and bound, exhaustive) works on.
struct SearchContext {
  const Scenario& scenario;
  const SearchOptions& options;
  Workers& workers;
  const std::vector<FeasibleCandidate>& candidates;
  LpBlockCache& blocks;
  std::vector<ThreadState>& per_thread;
  SearchProgress& progress;
  SearchStats& stats;  ///< the method adds eliminated, lp_infeasible, refine_seconds
};

/// What a method proved: per feasible candidate, ρ_C when it was solved
/// (NaN otherwise: eliminated, infeasible, or not reached), and the
/// evaluations it made in full (by candidate index; the optimum may be there).
struct MethodResult {
  std::vector<double> rho;
  std::map<long, Evaluation> evaluations;
};

}  // namespace detail
}  // namespace graspopt
