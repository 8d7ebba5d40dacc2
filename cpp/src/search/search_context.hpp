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

/// Where the search stands (feasible candidates settled, the values proved
/// so far), told to the caller's progress callback, which may stop the
/// search. The bound a method prunes with is the k-th least value proved
/// (k = options.top): a candidate above it cannot be among the k best.
class SearchProgress {
 public:
  SearchProgress(const SearchOptions& options, long total)
      : callback_(options.progress), total_(total), top_(static_cast<size_t>(options.top)) {
    best_.reserve(top_ + 1);
  }
  /// Tell the callback; false once it has asked to stop.
  bool report() {
    if (callback_ && !interrupted_)
      interrupted_ = !callback_(Progress{settled_, total_, best_.empty() ? lp::kInfinity : best_.front()});
    return !interrupted_;
  }
  void settle() { ++settled_; }
  void settled_up_to(long n) { settled_ = n; }
  long settled() const { return settled_; }
  /// A candidate's value, proved.
  void improve(double rho) {
    best_.insert(std::upper_bound(best_.begin(), best_.end(), rho), rho);
    if (best_.size() > top_) best_.pop_back();
  }
  /// ρ̂: the k-th least value proved so far (infinite before k are).
  double incumbent() const { return best_.size() == top_ ? best_.back() : lp::kInfinity; }
  bool interrupted() const { return interrupted_; }

 private:
  const std::function<bool(const Progress&)>& callback_;
  long total_;
  long settled_ = 0;
  size_t top_;
  std::vector<double> best_;  // the least values proved, ascending, at most top_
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
/// (NaN otherwise: eliminated, infeasible, or not reached), the lower bound
/// it proved (ρ_C itself when solved; NaN when a vertex LP has no solution
/// or nothing was proved), and the evaluations it made in full (by
/// candidate index; the optimum may be there).
struct MethodResult {
  std::vector<double> rho;
  std::vector<double> lower;
  std::vector<char> infeasible;  ///< per feasible candidate: a vertex LP of it has no solution
  std::map<long, Evaluation> evaluations;
};

}  // namespace detail
}  // namespace graspopt
