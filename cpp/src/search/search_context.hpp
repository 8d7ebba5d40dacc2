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
  /// `deadline`: options.time_limit after `start` (none without a limit).
  SearchProgress(const SearchOptions& options, Clock::time_point start = Clock::now())
      : callback_(options.progress), top_(static_cast<size_t>(options.top)) {
    best_.reserve(std::min<size_t>(top_, 1024) + 1);  // --top may exceed every candidate: grow as values come
    // Beyond 10^9 s (30 years) a limit is none: the sum would overflow the clock.
    if (options.time_limit > 0.0 && options.time_limit <= 1e9)
      deadline_ = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.time_limit));
  }
  /// The search proper starts, over `feasible` candidates.
  void begin_search(long feasible) { total_ = feasible; }
  /// Tell the callback where the search stands; false once it has asked to stop.
  bool report() { return report_phase("search", settled_, total_); }
  /// The same for a phase of work before the search proper.
  bool report_phase(const char* phase, long done, long total) {
    last_report_ = Clock::now();
    if (!interrupted_ && last_report_ >= deadline_) interrupted_ = timed_out_ = true;
    if (callback_ && !interrupted_)
      interrupted_ = !callback_(Progress{done, total, best_.empty() ? lp::kInfinity : best_.front(), phase});
    return !interrupted_;
  }
  /// workers.parallel_for(n, body, chunk), told as `phase` (items done of
  /// `offset + n` in `total`) in slices when there is a callback or a time
  /// limit; one loop when there is none. Items are independent, so slicing
  /// changes no result; once stopped, the slices left are not run.
  template <class Body>
  void parallel_for(Workers& workers, long n, const Body& body, long chunk, const char* phase, long offset,
                    long total) {
    if (!callback_ && deadline_ == Clock::time_point::max()) {
      workers.parallel_for(n, body, chunk);
      return;
    }
    constexpr long kSlices = 64;
    const long slice = std::max(n / kSlices + 1, chunk * workers.threads());
    for (long begin = 0; begin < n && !interrupted_; begin += slice) {  // a stop skips the slices left
      const long end = std::min(n, begin + slice);
      workers.parallel_for(end - begin, [&](long i, int thread) { body(begin + i, thread); }, chunk);
      report_phase(phase, offset + end, total);
    }
  }
  /// Between steps of the search: the time limit, and the callback (so
  /// Ctrl-C) every 0.1 s; false once stopped.
  bool poll() {
    if (interrupted_) return false;
    const auto now = Clock::now();
    if (now >= deadline_ || (callback_ && now - last_report_ >= std::chrono::milliseconds(100))) report();
    return !interrupted_;
  }
  /// The stop came from the time limit.
  bool timed_out() const { return timed_out_; }
  bool has_callback() const { return static_cast<bool>(callback_); }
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
  long total_ = 0;
  long settled_ = 0;
  size_t top_;
  std::vector<double> best_;  // the least values proved, ascending, at most top_
  bool interrupted_ = false;
  bool timed_out_ = false;
  Clock::time_point deadline_ = Clock::time_point::max();
  Clock::time_point last_report_ = Clock::now();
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
