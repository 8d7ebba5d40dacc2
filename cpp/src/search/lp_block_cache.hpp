// graspopt internals: the LP blocks of the search's finger tracks, pose by
// pose, each made on first need by whichever thread gets there first: the
// refinement asks on one thread while a helper makes them ahead of it.
// Blocks are the same numbers whoever makes them, so who makes them changes
// only the timing.
#pragma once

#include "step1_table.hpp"

#include <atomic>
#include <memory>
#include <vector>

namespace graspopt {
namespace detail {

class LpBlockCache {
 public:
  /// `feasible`: the tracks the search uses and each candidate's fingers'
  /// tracks (gather_feasible); the table makes the blocks, a search thread t
  /// on the table's workspaces of thread t + `first_workspace` (searches run
  /// side by side on one thread each use workspaces of their own).
  LpBlockCache(const Scenario& scenario, Step1Table& table, std::vector<FingerTrack*> tracks,
               std::vector<size_t> candidate_tracks, int first_workspace = 0);

  /// Every track's blocks at `pose`, in parallel.
  void make_all(Workers& workers, int pose);
  /// Candidate `c`'s blocks at `pose` (see make).
  void make_for(size_t c, int pose, int thread, bool wait = true) {
    for (int k = 0; k < fingers_; ++k) make(candidate_tracks_[c * fingers_ + k], pose, thread, wait);
  }
  bool ready_for(size_t c, int pose) const {
    for (int k = 0; k < fingers_; ++k)
      if (!ready(candidate_tracks_[c * fingers_ + k], pose)) return false;
    return true;
  }
  /// Track `track`'s blocks at `pose`, made on `thread`'s workspace unless
  /// another thread has made them or is making them: then it waits for
  /// them, or with `wait` false goes on at once.
  void make(size_t track, int pose, int thread, bool wait = true) {
    if (!ready(track, pose)) make_missing(track, pose, thread, wait);
  }

  /// Free every block, each by the thread that made it (free_by_maker).
  void release(Workers& workers);

 private:
  enum : unsigned char { kMissing, kMaking, kReady };
  void make_missing(size_t track, int pose, int thread, bool wait);
  bool ready(size_t track, int pose) const { return state(track, pose).load(std::memory_order_acquire) == kReady; }
  std::atomic<unsigned char>& state(size_t track, int pose) const {
    return state_[track * static_cast<size_t>(poses_) + static_cast<size_t>(pose)];
  }
  Step1Table& table_;
  std::vector<FingerTrack*> tracks_;
  std::vector<size_t> candidate_tracks_;
  int fingers_;
  int poses_;
  int first_workspace_;
  std::unique_ptr<std::atomic<unsigned char>[]> state_;
  std::vector<unsigned char> maker_;  // per (track, pose): the thread that made its blocks
};

}  // namespace detail
}  // namespace graspopt
