#include "step1_table.hpp"

#include "graspopt/candidates.hpp"

#include <algorithm>

namespace graspopt {
namespace detail {

// What step 1 finds in one part of the candidates (a base, a block of a list).
struct Step1Table::Verdicts {
  std::vector<long> feasible;  // in index order
  std::array<long, kRejectionKinds> rejected{};
};

namespace {

// Step 1's verdicts for every candidate of one base, in candidate order:
// fingers choose distinct points in turn, and the completions of a prefix
// are a contiguous range of candidates, so a finger whose track fails
// settles all of them at once.
template <class Verdicts>
struct TupleVisitor {
  const Step1Table& table;
  int base;
  Verdicts& out;
  std::vector<const FingerTrack*> tracks = std::vector<const FingerTrack*>(table.fingers());
  std::vector<char> taken = std::vector<char>(table.points(), 0);
  long next = 0;  // the next candidate, counted from the base's first

  // Candidates that share the points of fingers 0 … i.
  long completions(int i) const {
    long n = 1;
    for (int r = i + 1; r < table.fingers(); ++r) n *= table.points() - r;
    return n;
  }
  void run() { visit(0); }
  void visit(int i) {
    const long span = completions(i);
    for (int p = 0; p < table.points(); ++p) {
      if (taken[p]) continue;
      const Rejection r = table.rejection(base, i, p);
      if (r != Rejection::None) {  // every completion fails on this finger's rule
        out.rejected[static_cast<size_t>(r)] += span;
        next += span;
        continue;
      }
      tracks[i] = table.track(base, i, p);
      if (i + 1 == table.fingers()) {
        const Rejection r = table.step1().fingers_rejection(tracks);
        if (r == Rejection::None)
          out.feasible.push_back(base * table.per_base() + next);
        else
          ++out.rejected[static_cast<size_t>(r)];
        ++next;
      } else {
        taken[p] = 1;
        visit(i + 1);
        taken[p] = 0;
      }
    }
  }
};

}  // namespace

Step1Table::Step1Table(const Scenario& s, const Step1& step1, const std::vector<long>* list, Workers& workers,
                       SearchProgress& progress)
    : s_(s), step1_(step1) {
  fingers_ = static_cast<int>(s.hand.fingers.size());
  points_ = static_cast<int>(s.object.candidates.size());
  const size_t bases = s.search.bases.size();
  per_base_ = count_candidates(s) / std::max<long>(1, static_cast<long>(bases));
  tracks_.resize(bases * fingers_ * points_);
  track_verdict_.assign(tracks_.size(), Rejection::BaseObject);
  maker_.assign(tracks_.size(), 0);
  base_ok_.assign(bases, -1);
  base_verdict_.assign(bases, Rejection::BaseObject);

  // The tracks the candidates need, and the bases whose clearance is asked.
  std::vector<char> needed(tracks_.size(), 0);
  const bool full = list == nullptr;
  if (full) {
    std::fill(base_ok_.begin(), base_ok_.end(), 0);
    std::fill(needed.begin(), needed.end(), 1);
  } else {
    std::vector<int> pts(fingers_);
    for (long c : *list) {
      const long b = c / per_base_;
      base_ok_[b] = 0;
      point_tuple(points_, fingers_, c % per_base_, pts.data());
      for (int i = 0; i < fingers_; ++i) needed[slot(static_cast<int>(b), i, pts[i])] = 1;
    }
  }
  std::vector<long> base_list;
  for (size_t b = 0; b < bases; ++b)
    if (base_ok_[b] == 0) base_list.push_back(static_cast<long>(b));
  workers.parallel_for(static_cast<long>(base_list.size()), [&](long i, int) {
    const long b = base_list[i];
    base_verdict_[b] = step1_.base_rejection(s_.search.palm(static_cast<size_t>(b)));
    base_ok_[b] = base_verdict_[b] == Rejection::None ? 1 : 0;
  }, 8);
  work_out_tracks(needed, workers, progress);
  if (progress.interrupted()) return;  // stopped in step 1: no verdicts, not complete (solve reports the stop)

  // Verdicts per part, gathered in order: the same for any thread count.
  std::vector<Verdicts> parts;
  if (full)
    every_candidate(workers, parts, progress);
  else
    listed_candidates(*list, workers, parts, progress);
  for (const Verdicts& part : parts) {
    feasible_.insert(feasible_.end(), part.feasible.begin(), part.feasible.end());
    for (size_t r = 0; r < kRejectionKinds; ++r) rejected_[r] += part.rejected[r];
  }
  complete_ = !progress.interrupted();  // a stop in the verdicts' slices left some out
  // The mechanics (FingerStates) come later, per pose, for the tracks and
  // poses the search needs (Step1::add_lp_blocks_at).
}

void Step1Table::work_out_tracks(const std::vector<char>& needed, Workers& workers, SearchProgress& progress) {
  const int threads = workers.threads();
  std::vector<long> track_list;
  for (size_t t = 0; t < needed.size(); ++t)
    if (needed[t] && base_ok_[t / (fingers_ * points_)] == 1) track_list.push_back(static_cast<long>(t));
  const long tracks = static_cast<long>(track_list.size());
  const long parts = static_cast<long>(s_.search.bases.size());  // about as many parts as bases
  work_ = tracks + parts;
  // Per thread: one workspace per finger and a scratch track. Each thread
  // makes its own, so that they lie in its own memory, not on cache lines
  // another thread writes.
  ws_.resize(static_cast<size_t>(threads));
  // Each track is worked out on its thread's scratch track (no allocation
  // once warm) and kept only when feasible: moved out, so that the scratch
  // gets a new pose vector (one allocation, and no copy).
  std::vector<std::unique_ptr<FingerTrack>> scratch(static_cast<size_t>(threads));
  auto own_workspaces = [&](int thread) {
    if (ws_[thread].empty())
      for (const Finger& f : s_.hand.fingers) ws_[thread].emplace_back(f);
    if (!scratch[thread]) scratch[thread] = std::make_unique<FingerTrack>();
  };
  progress.parallel_for(workers, tracks, [&](long i, int thread) {
    const long t = track_list[i];
    const int point = static_cast<int>(t % points_);
    const int finger = static_cast<int>((t / points_) % fingers_);
    const long base = t / (static_cast<long>(points_) * fingers_);
    own_workspaces(thread);
    FingerTrack& work = *scratch[thread];
    step1_.track_finger(finger, s_.search.palm(static_cast<size_t>(base)), point, ws_[thread][finger], work);
    track_verdict_[t] = work.rejection;
    if (work.feasible()) {
      tracks_[t] = std::make_unique<FingerTrack>(std::move(work));
      maker_[t] = static_cast<unsigned char>(thread);
    }
  }, 16, "step 1", 0, work_);
  for (int t = 0; t < threads; ++t) own_workspaces(t);  // any thread the loop left without work
}

void Step1Table::every_candidate(Workers& workers, std::vector<Verdicts>& parts, SearchProgress& progress) const {
  parts.resize(s_.search.bases.size());
  const long done = work_ - static_cast<long>(parts.size());
  progress.parallel_for(workers, static_cast<long>(parts.size()), [&](long b, int) {
    if (base_ok_[b] != 1) {
      parts[b].rejected[static_cast<size_t>(base_verdict_[b])] = per_base_;
      return;
    }
    TupleVisitor<Verdicts> visit{*this, static_cast<int>(b), parts[b]};
    visit.run();
  }, 4, "step 1", done, done + static_cast<long>(parts.size()));
}

void Step1Table::listed_candidates(const std::vector<long>& list, Workers& workers, std::vector<Verdicts>& parts,
                                   SearchProgress& progress) const {
  const long chunk = 1024, n = static_cast<long>(list.size());
  parts.resize(static_cast<size_t>((n + chunk - 1) / chunk));
  const long done = work_ - static_cast<long>(s_.search.bases.size());
  progress.parallel_for(workers, static_cast<long>(parts.size()), [&](long block, int) {
    std::vector<int> p(fingers_);
    std::vector<const FingerTrack*> f(fingers_);
    Verdicts& out = parts[block];
    for (long i = block * chunk; i < std::min(n, (block + 1) * chunk); ++i) {
      const long c = list[i], b = c / per_base_;
      // The candidate's fingers' verdicts, then their clearance from each
      // other (Step1::check_candidate's order).
      Rejection r = base_verdict_[b];
      if (base_ok_[b] == 1) {
        point_tuple(points_, fingers_, c % per_base_, p.data());
        r = Rejection::None;
        for (int k = 0; k < fingers_ && r == Rejection::None; ++k) {
          r = rejection(static_cast<int>(b), k, p[k]);
          f[k] = track(static_cast<int>(b), k, p[k]);
        }
        if (r == Rejection::None) r = step1_.fingers_rejection(f);
      }
      if (r == Rejection::None)
        out.feasible.push_back(c);
      else
        ++out.rejected[static_cast<size_t>(r)];
    }
  }, 1, "step 1", done, done + static_cast<long>(parts.size()));
}

void Step1Table::release(Workers& workers) {
  free_by_maker(workers, maker_, [&](size_t t) { tracks_[t].reset(); });
  tracks_.clear();
}

FeasibleSet gather_feasible(const Step1Table& table, Workers& workers) {
  const int fingers = table.fingers();
  const long per_base = table.per_base();
  const std::vector<long>& feasible = table.feasible();
  FeasibleSet out;
  out.candidates.resize(feasible.size());
  std::vector<size_t> slots(feasible.size() * static_cast<size_t>(fingers));
  std::vector<char> enveloping(feasible.size(), 0);
  std::vector<std::vector<int>> point_scratch(static_cast<size_t>(workers.threads()), std::vector<int>(fingers));
  // In parallel: each candidate is its own.
  workers.parallel_for(static_cast<long>(feasible.size()), [&](long i, int thread) {
    FeasibleCandidate& c = out.candidates[i];
    c.index = feasible[i];
    std::vector<int>& pts = point_scratch[thread];
    point_tuple(table.points(), fingers, c.index % per_base, pts.data());
    const int base = static_cast<int>(c.index / per_base);
    c.fingers.resize(static_cast<size_t>(fingers));
    for (int k = 0; k < fingers; ++k) {
      slots[i * fingers + k] = table.slot(base, k, pts[k]);
      c.fingers[k] = table.track(base, k, pts[k]);
      enveloping[i] = enveloping[i] || c.fingers[k]->enveloping();
    }
  }, 256);
  for (char e : enveloping) out.enveloping += e;
  // The tracks of feasible candidates, each once, in slot order.
  for (size_t slot : renumber_distinct(slots)) out.tracks.push_back(table.track(slot));
  out.candidate_tracks = std::move(slots);
  return out;
}

std::vector<size_t> renumber_distinct(std::vector<size_t>& refs) {
  std::vector<size_t> distinct(refs);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  for (size_t& r : refs) r = static_cast<size_t>(std::lower_bound(distinct.begin(), distinct.end(), r) - distinct.begin());
  return distinct;
}

}  // namespace detail
}  // namespace graspopt
