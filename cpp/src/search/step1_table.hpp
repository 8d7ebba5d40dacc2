// graspopt internals: step 1 over the search space (paper §4.1 step 1) as a
// table: each finger track worked out once per (base, finger, point) and
// looked up by every candidate that uses it, the bases' clearance, and each
// candidate's verdict.
#pragma once

#include "graspopt/parallel.hpp"
#include "graspopt/step1.hpp"
#include "search_context.hpp"

#include <array>
#include <memory>
#include <vector>

namespace graspopt {
namespace detail {

/// \brief Step 1 over every candidate (list null) or over a sorted list of
/// candidate indices (a subsample), on the threads of `workers`.
class Step1Table {
 public:
  /// Told to `progress` as phase "step 1".
  Step1Table(const Scenario& scenario, const Step1& step1, const std::vector<long>* list, Workers& workers,
             SearchProgress& progress);

  const Step1& step1() const { return step1_; }
  /// Every candidate has its verdict (false: a stop during step 1 ended it early).
  bool complete() const { return complete_; }
  /// [thread][finger]: the finger solvers of each thread (KDL solvers keep
  /// scratch memory, and KDL joints cache their last pose).
  FingerWorkspace& workspace(int thread, int finger) { return ws_[static_cast<size_t>(thread)][finger]; }

  int fingers() const { return fingers_; }
  int points() const { return points_; }
  long per_base() const { return per_base_; }
  /// The candidates that pass, in index order.
  const std::vector<long>& feasible() const { return feasible_; }
  /// The others, counted by the first rule they break.
  const std::array<long, kRejectionKinds>& rejected() const { return rejected_; }

  /// A track's slot: (base · F + finger) · P + point.
  size_t slot(int base, int finger, int point) const {
    return (static_cast<size_t>(base) * fingers_ + finger) * points_ + point;
  }
  size_t slots() const { return tracks_.size(); }
  Rejection rejection(int base, int finger, int point) const { return track_verdict_[slot(base, finger, point)]; }
  /// The track in a slot, kept only when feasible (null otherwise).
  FingerTrack* track(size_t slot) const { return tracks_[slot].get(); }
  FingerTrack* track(int base, int finger, int point) const { return track(slot(base, finger, point)); }

  /// Free the tracks, each by the thread that made it (free_by_maker).
  void release(Workers& workers);

 private:
  struct Verdicts;
  void work_out_tracks(const std::vector<char>& needed, Workers& workers, SearchProgress& progress);
  void every_candidate(Workers& workers, std::vector<Verdicts>& parts, SearchProgress& progress) const;
  void listed_candidates(const std::vector<long>& list, Workers& workers, std::vector<Verdicts>& parts,
                         SearchProgress& progress) const;
  long work_ = 0;  // step 1's items for progress: tracks to work out, then parts of candidates

  const Scenario& s_;
  const Step1& step1_;
  std::vector<std::vector<FingerWorkspace>> ws_;
  // Per track slot: its verdict, and the track itself only when feasible
  // (most are not: they cost no memory).
  std::vector<Rejection> track_verdict_;
  std::vector<std::unique_ptr<FingerTrack>> tracks_;
  std::vector<unsigned char> maker_;  // per track: the thread that made it
  std::vector<signed char> base_ok_;  // per base: -1 unknown, 0 no, 1 yes
  std::vector<Rejection> base_verdict_;  // per base asked: its base_rejection
  std::vector<long> feasible_;
  std::array<long, kRejectionKinds> rejected_{};
  bool complete_ = false;
  int fingers_ = 0, points_ = 0;
  long per_base_ = 0;
};

/// \brief The feasible candidates of a table as the search's methods take
/// them, and the finger tracks they use, each once (in slot order).
struct FeasibleSet {
  std::vector<FeasibleCandidate> candidates;
  std::vector<FingerTrack*> tracks;
  /// Each candidate's fingers' tracks, as indices into `tracks` (fingers per candidate).
  std::vector<size_t> candidate_tracks;
  long enveloping = 0;  ///< candidates with an enveloping contact
};
FeasibleSet gather_feasible(const Step1Table& table, Workers& workers);

/// \brief The distinct values of `refs`, ascending; each of `refs` is then
/// rewritten as its value's position among them (the tracks a set of
/// candidates uses, each once, in slot order).
std::vector<size_t> renumber_distinct(std::vector<size_t>& refs);

/// free_item(i) for every item i, run in parallel, each by the thread that
/// made it (maker[i]): each thread then frees into its own malloc arena
/// (docs/decisions.md, "Speed").
template <class Free>
void free_by_maker(Workers& workers, const std::vector<unsigned char>& maker, const Free& free_item) {
  workers.parallel_for(workers.threads(), [&](long owner, int) {
    for (size_t i = 0; i < maker.size(); ++i)
      if (maker[i] == owner) free_item(i);
  }, 1);
}

}  // namespace detail
}  // namespace graspopt
