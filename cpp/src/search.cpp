#include "graspopt/search.hpp"

#include "graspopt/parallel.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <thread>

namespace graspopt {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

long tuples_per_base(const Scenario& s) {
  return count_candidates(s) / std::max<long>(1, static_cast<long>(s.search.bases.size()));
}

// A deterministic subsample of k of n indices, sorted (splitmix64 and a
// partial Fisher–Yates shuffle: the same seed gives the same sample anywhere).
std::vector<long> subsample(long n, long k, std::uint64_t seed) {
  std::uint64_t state = seed;
  auto next = [&state]() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  };
  std::vector<long> idx(static_cast<size_t>(n));
  std::iota(idx.begin(), idx.end(), 0L);
  k = std::min(k, n);
  for (long i = 0; i < k; ++i) {
    const long j = i + static_cast<long>(next() % static_cast<std::uint64_t>(n - i));
    std::swap(idx[i], idx[j]);
  }
  idx.resize(static_cast<size_t>(k));
  std::sort(idx.begin(), idx.end());
  return idx;
}

// free_item(i) for every item i, run in parallel, each by the thread that
// made it (maker[i]): each thread then frees into its own malloc arena. One
// thread freeing everything took ~1.3 ms of Case II's solve; freeing into
// another thread's arena contends for its lock.
template <class Free>
void free_by_maker(Workers& workers, const std::vector<unsigned char>& maker, const Free& free_item) {
  workers.parallel_for(workers.threads(), [&](long owner, int) {
    for (size_t i = 0; i < maker.size(); ++i)
      if (maker[i] == owner) free_item(i);
  }, 1);
}

// Step 1 over a list of candidates: the finger tracks they need (each
// computed once), the bases' clearance, and each candidate's verdict.
struct Step1 {
  std::unique_ptr<Step1Context> context;             // the object placed at every pose
  std::vector<std::vector<FingerWorkspace>> ws;      // [thread][finger]: KDL solvers
  // Per track [(base · F + finger) · P + point]: its verdict, and the track
  // itself only when feasible (most are not: they cost no memory).
  std::vector<Rejection> track_verdict;
  std::vector<std::unique_ptr<FingerTrack>> tracks;
  std::vector<unsigned char> maker;                  // per track: the thread that made it
  std::vector<signed char> base_ok;                  // per base: -1 unknown, 0 no, 1 yes
  std::vector<long> feasible;                        // the candidates that pass, in index order
  std::array<long, kRejectionKinds> rejected{};      // the others, counted by reason
  int fingers = 0, points = 0;
  long per_base = 0;  // candidates per base
  size_t slot(int base, int finger, int point) const {
    return (static_cast<size_t>(base) * fingers + finger) * points + point;
  }
  Rejection rejection(int base, int finger, int point) const { return track_verdict[slot(base, finger, point)]; }
  /// Free the tracks, each by the thread that made it (free_by_maker).
  void release(Workers& workers) {
    free_by_maker(workers, maker, [&](size_t t) { tracks[t].reset(); });
    tracks.clear();
  }
  FingerTrack* track(int base, int finger, int point) const { return tracks[slot(base, finger, point)].get(); }
};

// Step 1's verdict of a candidate from its fingers' verdicts and, when each
// is feasible, their clearance from each other (check_candidate's order).
Rejection verdict_of(const Scenario& s, const Step1& st, int base, const int* points,
                     std::vector<const FingerTrack*>& tracks) {
  for (int k = 0; k < st.fingers; ++k) {
    const Rejection r = st.rejection(base, k, points[k]);
    if (r != Rejection::None) return r;
    tracks[k] = st.track(base, k, points[k]);
  }
  return fingers_clear(s, tracks) ? Rejection::None : Rejection::FingerFinger;
}

// What step 1 finds in one part of the candidates (a base, a block of a list).
struct Verdicts {
  std::vector<long> feasible;               // in index order
  std::array<long, kRejectionKinds> rejected{};
};

// Step 1's verdicts for every candidate of one base, in candidate order:
// fingers choose distinct points in turn, and the completions of a prefix
// are a contiguous range of candidates.
struct TupleVisitor {
  const Scenario& s;
  const Step1& st;
  int base;
  Verdicts& out;
  std::vector<const FingerTrack*> tracks = std::vector<const FingerTrack*>(st.fingers);
  std::vector<char> taken = std::vector<char>(st.points, 0);
  long next = 0;  // the next candidate, counted from the base's first

  // Candidates that share the points of fingers 0 … i.
  long completions(int i) const {
    long n = 1;
    for (int r = i + 1; r < st.fingers; ++r) n *= st.points - r;
    return n;
  }
  void run() { visit(0); }
  void visit(int i) {
    const long span = completions(i);
    for (int p = 0; p < st.points; ++p) {
      if (taken[p]) continue;
      const Rejection r = st.rejection(base, i, p);
      if (r != Rejection::None) {  // every completion fails on this finger's rule
        out.rejected[static_cast<size_t>(r)] += span;
        next += span;
        continue;
      }
      tracks[i] = st.track(base, i, p);
      if (i + 1 == st.fingers) {
        if (fingers_clear(s, tracks))
          out.feasible.push_back(base * st.per_base + next);
        else
          ++out.rejected[static_cast<size_t>(Rejection::FingerFinger)];
        ++next;
      } else {
        taken[p] = 1;
        visit(i + 1);
        taken[p] = 0;
      }
    }
  }
};

// Step 1 over every candidate (list null) or over a sorted list of them.
Step1 run_step1(const Scenario& s, const std::vector<long>* list, Workers& workers) {
  const int threads = workers.threads();
  Step1 st;
  st.fingers = static_cast<int>(s.hand.fingers.size());
  st.points = static_cast<int>(s.object.candidates.size());
  const long per_base = tuples_per_base(s);
  st.per_base = per_base;
  const size_t bases = s.search.bases.size();
  st.tracks.resize(bases * st.fingers * st.points);
  st.track_verdict.assign(st.tracks.size(), Rejection::BaseObject);
  st.maker.assign(st.tracks.size(), 0);
  st.base_ok.assign(bases, -1);
  std::vector<char> needed(st.tracks.size(), 0);
  std::vector<int> pts(st.fingers);
  auto mark_needed = [&](long c) {
    const long b = c / per_base;
    point_tuple(st.points, st.fingers, c % per_base, pts.data());
    for (int i = 0; i < st.fingers; ++i) needed[(static_cast<size_t>(b) * st.fingers + i) * st.points + pts[i]] = 1;
  };
  const bool full = list == nullptr;
  if (full) {
    std::fill(st.base_ok.begin(), st.base_ok.end(), 0);
    std::fill(needed.begin(), needed.end(), 1);
  } else {
    for (long c : *list) {
      st.base_ok[c / per_base] = 0;
      mark_needed(c);
    }
  }
  st.context = std::make_unique<Step1Context>(s);
  const Step1Context& context = *st.context;
  std::vector<long> base_list;
  for (size_t b = 0; b < bases; ++b)
    if (st.base_ok[b] == 0) base_list.push_back(static_cast<long>(b));
  workers.parallel_for(static_cast<long>(base_list.size()), [&](long i, int) {
    const long b = base_list[i];
    st.base_ok[b] = base_clear(s, context, s.search.bases[b]) ? 1 : 0;
  }, 8);
  std::vector<long> track_list;
  for (size_t t = 0; t < needed.size(); ++t)
    if (needed[t] && st.base_ok[t / (st.fingers * st.points)] == 1) track_list.push_back(static_cast<long>(t));
  // Per thread: one workspace per finger (KDL solvers keep scratch memory,
  // and KDL joints cache their last pose) and a scratch track. Each thread
  // makes its own, so that they lie in its own memory, not on cache lines
  // another thread writes.
  st.ws.resize(static_cast<size_t>(threads));
  auto& ws = st.ws;
  // Each track is worked out on its thread's scratch track (no allocation
  // once warm) and kept only when feasible: moved out, so that the scratch
  // gets a new pose vector (one allocation, and no copy).
  std::vector<std::unique_ptr<FingerTrack>> scratch(static_cast<size_t>(threads));
  auto own_workspaces = [&](int thread) {
    if (ws[thread].empty())
      for (const Finger& f : s.hand.fingers) ws[thread].emplace_back(f);
    if (!scratch[thread]) scratch[thread] = std::make_unique<FingerTrack>();
  };
  workers.parallel_for(static_cast<long>(track_list.size()), [&](long i, int thread) {
    const long t = track_list[i];
    const int point = static_cast<int>(t % st.points);
    const int finger = static_cast<int>((t / st.points) % st.fingers);
    const long base = t / (static_cast<long>(st.points) * st.fingers);
    own_workspaces(thread);
    FingerTrack& work = *scratch[thread];
    track_finger(s, context, finger, s.search.bases[base], point, ws[thread][finger], work);
    st.track_verdict[t] = work.rejection;
    if (work.feasible()) {
      st.tracks[t] = std::make_unique<FingerTrack>(std::move(work));
      st.maker[t] = static_cast<unsigned char>(thread);
    }
  }, 16);
  for (int t = 0; t < threads; ++t) own_workspaces(t);  // any thread the loop left without work

  // Verdicts per part, gathered in order: the same for any thread count.
  std::vector<Verdicts> parts;
  if (full) {
    // Every candidate of every base, in order: the completions of a prefix
    // of points are contiguous, so a finger whose track fails settles all
    // of them at once.
    parts.resize(bases);
    workers.parallel_for(static_cast<long>(bases), [&](long b, int) {
      if (st.base_ok[b] != 1) {
        parts[b].rejected[static_cast<size_t>(Rejection::BaseObject)] = per_base;
        return;
      }
      TupleVisitor visit{s, st, static_cast<int>(b), parts[b]};
      visit.run();
    }, 4);
  } else {
    const long chunk = 1024, n = static_cast<long>(list->size());
    parts.resize(static_cast<size_t>((n + chunk - 1) / chunk));
    workers.parallel_for(static_cast<long>(parts.size()), [&](long block, int) {
      std::vector<int> p(st.fingers);
      std::vector<const FingerTrack*> f(st.fingers);
      Verdicts& out = parts[block];
      for (long i = block * chunk; i < std::min(n, (block + 1) * chunk); ++i) {
        const long c = (*list)[i], b = c / per_base;
        Rejection r = Rejection::BaseObject;
        if (st.base_ok[b] == 1) {
          point_tuple(st.points, st.fingers, c % per_base, p.data());
          r = verdict_of(s, st, static_cast<int>(b), p.data(), f);
        }
        if (r == Rejection::None)
          out.feasible.push_back(c);
        else
          ++out.rejected[static_cast<size_t>(r)];
      }
    }, 1);
  }
  for (const Verdicts& part : parts) {
    st.feasible.insert(st.feasible.end(), part.feasible.begin(), part.feasible.end());
    for (size_t r = 0; r < kRejectionKinds; ++r) st.rejected[r] += part.rejected[r];
  }

  // The mechanics (FingerStates) come later, per pose, for the tracks and
  // poses the search needs (add_lp_blocks_at).
  return st;
}

// The LP blocks of the search's finger tracks, pose by pose, each made on
// first need by whichever thread gets there first: the refinement asks on
// one thread while a helper makes them ahead of it. Blocks are the same
// numbers whoever makes them, so who makes them changes only the timing.
class LpBlockMaker {
 public:
  /// `tracks`: the tracks the search uses; `candidate_tracks`: each
  /// candidate's fingers' tracks, as indices into `tracks` (fingers per candidate).
  LpBlockMaker(const Scenario& s, Step1& st, std::vector<FingerTrack*> tracks, std::vector<size_t> candidate_tracks,
               int fingers)
      : s_(s), st_(st), tracks_(std::move(tracks)), candidate_tracks_(std::move(candidate_tracks)),
        fingers_(fingers), poses_(static_cast<int>(s.poses.size())),
        state_(new std::atomic<unsigned char>[tracks_.size() * static_cast<size_t>(poses_)]),
        maker_(tracks_.size() * static_cast<size_t>(poses_), 0) {
    for (size_t i = 0; i < tracks_.size() * static_cast<size_t>(poses_); ++i) state_[i].store(kMissing);
  }

  /// Every track's blocks at `pose`, in parallel.
  void make_all(Workers& workers, int pose) {
    workers.parallel_for(static_cast<long>(tracks_.size()), [&](long i, int thread) {
      make(static_cast<size_t>(i), pose, thread);
    }, 16);
  }
  /// Candidate `node`'s blocks at `pose` (see make).
  void make_for(size_t node, int pose, int thread, bool wait = true) {
    for (int k = 0; k < fingers_; ++k) make(candidate_tracks_[node * fingers_ + k], pose, thread, wait);
  }
  bool ready_for(size_t node, int pose) const {
    for (int k = 0; k < fingers_; ++k)
      if (!ready(candidate_tracks_[node * fingers_ + k], pose)) return false;
    return true;
  }

  /// Free every block, each by the thread that made it (free_by_maker).
  void release(Workers& workers) {
    free_by_maker(workers, maker_, [&](size_t i) {
      if (state_[i].load(std::memory_order_relaxed) == kReady)
        tracks_[i / static_cast<size_t>(poses_)]->poses[i % static_cast<size_t>(poses_)].lp.reset();
    });
  }

  /// Track `track`'s blocks at `pose`, made on `thread`'s workspace unless
  /// another thread has made them or is making them: then it waits for
  /// them, or with `wait` false goes on at once.
  void make(size_t track, int pose, int thread, bool wait = true) {
    std::atomic<unsigned char>& state = this->state(track, pose);
    for (;;) {
      unsigned char seen = state.load(std::memory_order_acquire);
      if (seen == kReady || (seen == kMaking && !wait)) return;
      if (seen == kMissing && state.compare_exchange_strong(seen, kMaking, std::memory_order_acq_rel)) {
        try {
          FingerTrack& t = *tracks_[track];
          add_lp_blocks_at(s_, *st_.context, st_.ws[static_cast<size_t>(thread)][t.finger], t, pose);
        } catch (...) {
          state.store(kMissing, std::memory_order_release);
          throw;
        }
        maker_[track * static_cast<size_t>(poses_) + static_cast<size_t>(pose)] = static_cast<unsigned char>(thread);
        state.store(kReady, std::memory_order_release);
        return;
      }
      std::this_thread::yield();  // another thread is making them: a few microseconds
    }
  }

 private:
  enum : unsigned char { kMissing, kMaking, kReady };
  bool ready(size_t track, int pose) const { return state(track, pose).load(std::memory_order_acquire) == kReady; }
  std::atomic<unsigned char>& state(size_t track, int pose) const {
    return state_[track * static_cast<size_t>(poses_) + static_cast<size_t>(pose)];
  }
  const Scenario& s_;
  Step1& st_;
  std::vector<FingerTrack*> tracks_;
  std::vector<size_t> candidate_tracks_;
  int fingers_;
  int poses_;
  std::unique_ptr<std::atomic<unsigned char>[]> state_;
  std::vector<unsigned char> maker_;  // per (track, pose): the thread that made its blocks
};

// A background task of the search, stopped (through `stop`, which the task
// watches) and waited for when the search leaves its scope by any path: it
// reads what the search owns, so declare it after what the task uses.
class Background {
 public:
  Background(Workers& workers, std::atomic<bool>& stop) : workers_(workers), stop_(stop) {}
  ~Background() {
    try {
      finish();
    } catch (...) {  // an error of the search itself is on its way out already
    }
  }
  bool start(std::function<void(int)> task) {
    stop_.store(false);
    running_ = workers_.start_background(std::move(task));
    return running_;
  }
  void finish() {
    stop_.store(true);
    if (running_) {
      running_ = false;
      workers_.finish_background();
    }
  }

 private:
  Workers& workers_;
  std::atomic<bool>& stop_;
  bool running_ = false;
};

// How many vertices at the head of the shared order every candidate tries first.
constexpr size_t kOrderHead = 8;
// How far ahead of the refinement the prefetching helper goes: candidates at
// every pose, and candidates at the head poses.
constexpr long kPrefetchEverywhere = 16, kPrefetchWindow = 64;
// A candidate the refinement has solved exactly at 1/kEvaluateAt of its
// vertices is most likely the optimum (in Case II only the optimum gets that
// far, in Case I the optimum and its mirror twin): the rest of its vertices
// are not refined one by one but swept as evaluate() sweeps them, on every
// thread; the result needs that evaluation of the optimum anyway.
constexpr long kEvaluateAt = 8;

// With two threads or more, a helper works beside the refinement (which is
// sequential) and makes LP blocks ahead of need: the rest of the poses of
// the candidate being refined, from the last pose down (the refinement goes
// up); then, since candidates are first refined in the order of their probe
// values, the next few in that order at every pose (the best ones are solved
// everywhere), and a window of the next ones at the poses at the head of the
// vertex order (where most stays end). It changes who computes what, never a
// value.
struct RefinementHelper {
  RefinementHelper(const Scenario& scenario, LpBlockMaker& made, const std::vector<size_t>& order)
      : s(scenario), blocks(made), queue(order) {}
  const Scenario& s;
  LpBlockMaker& blocks;
  const std::vector<size_t>& queue;  // the candidates in the order of their probe values
  std::atomic<bool> stop{false};
  // Hints the refinement publishes (relaxed: they steer the helper, they are
  // not data).
  std::atomic<long> first_refined{0};    // how far along `queue` the refinement is
  std::atomic<long> refining{-1};        // the candidate being refined
  std::array<std::atomic<int>, kOrderHead> head_poses{};

  bool stopping() const { return stop.load(std::memory_order_relaxed); }
  void run(int thread) {
    const int poses = static_cast<int>(s.poses.size());
    const long size = static_cast<long>(queue.size());
    // One pose of the candidate being refined: true if there was one to make.
    auto one_pose_of_current = [&]() {
      const long c = refining.load(std::memory_order_relaxed);
      if (c < 0) return false;
      for (int p = poses - 1; p >= 0; --p) {
        if (blocks.ready_for(static_cast<size_t>(c), p)) continue;
        blocks.make_for(static_cast<size_t>(c), p, thread, false);
        return true;
      }
      return false;
    };
    long next = 0, deep = 0;  // the next candidate to prefetch at the head poses, at every pose
    while (!stopping()) {
      if (one_pose_of_current()) continue;
      const long from = first_refined.load(std::memory_order_relaxed);
      next = std::max(next, from);
      deep = std::max(deep, from);
      if (deep < std::min(size, from + kPrefetchEverywhere)) {
        for (int p = poses - 1; p >= 0 && !stopping(); --p) {
          blocks.make_for(queue[deep], p, thread, false);
          while (one_pose_of_current()) {  // what the refinement needs now comes first
          }
        }
        ++deep;
      } else if (next < std::min(size, from + kPrefetchWindow)) {
        for (const auto& head : head_poses) {
          const int p = head.load(std::memory_order_relaxed);
          if (p >= 0) blocks.make_for(queue[next], p, thread, false);
        }
        ++next;
      } else {
        std::this_thread::yield();
      }
    }
  }
};

// The vertex order follows the leading candidate once it has this many values.
constexpr long kLeaderMinimum = 8;
// What the search knows of one vertex of one candidate.
constexpr char kUnsolved = 0, kExact = 1, kBounded = 2;  // kBounded: only "above the cut-off"

// What the branch and bound knows of one feasible candidate.
struct Node {
  long index = 0;                       // candidate index
  std::vector<const FingerTrack*> fingers;
  double lower = -lp::kInfinity;        // ρ̂_C: the largest vertex value solved so far
  double rho = lp::kInfinity;           // ρ_C once fully solved
  bool solved = false;
  bool alive = true;
};

}  // namespace

const char* to_string(SearchStatus status) {
  switch (status) {
    case SearchStatus::Optimal: return "optimal";
    case SearchStatus::Infeasible: return "infeasible";
    case SearchStatus::Interrupted: return "interrupted";
  }
  return "?";
}

const char* to_string(SearchMethod method) {
  return method == SearchMethod::Exhaustive ? "exhaustive" : "branch-and-bound";
}

bool Evaluation::enveloping() const {
  for (const FingerTrack& t : fingers)
    if (t.enveloping()) return true;
  return false;
}

Candidate candidate_at(const Scenario& s, long index) {
  const long total = count_candidates(s);
  if (index < 0 || index >= total)
    throw std::invalid_argument("index: expected 0.." + std::to_string(total - 1) + ", got " + std::to_string(index));
  const long per_base = tuples_per_base(s);
  Candidate c;
  c.base = s.search.bases[index / per_base];
  c.points = point_tuple(static_cast<int>(s.object.candidates.size()), static_cast<int>(s.hand.fingers.size()),
                         index % per_base);
  return c;
}

Evaluation evaluate(const Scenario& s, const Candidate& candidate, int threads) {
  Workers workers(std::min(resolve_threads(threads), std::max(1, static_cast<int>(s.poses.size()))));
  return evaluate(s, candidate, workers);
}

Evaluation evaluate(const Scenario& s, const Candidate& candidate, Workers& workers) {
  const int F = static_cast<int>(s.hand.fingers.size());
  const int P = static_cast<int>(s.object.candidates.size());
  if (static_cast<int>(candidate.points.size()) != F)
    throw std::invalid_argument("candidate.points: expected one point per finger (" + std::to_string(F) + "), got " +
                                std::to_string(candidate.points.size()));
  for (size_t i = 0; i < candidate.points.size(); ++i) {
    const int p = candidate.points[i];
    if (p < 0 || p >= P)
      throw std::invalid_argument("candidate.points[" + std::to_string(i) + "]: expected 0.." +
                                  std::to_string(P - 1) + ", got " + std::to_string(p));
    for (size_t j = 0; j < i; ++j)
      if (candidate.points[j] == p)
        throw std::invalid_argument("candidate.points: the fingers must take different points");
  }
  check::finite(candidate.base, "candidate.base");

  Evaluation e;
  e.candidate = candidate;
  const Step1Context context(s);
  const bool base_ok = base_clear(s, context, candidate.base);
  for (int i = 0; i < F; ++i) {
    FingerWorkspace ws(s.hand.fingers[i]);
    e.fingers.push_back(track_finger(s, context, i, candidate.base, candidate.points[i], ws));
    add_mechanics(s, context, ws, e.fingers.back());
  }
  std::vector<const FingerTrack*> f;
  for (const FingerTrack& t : e.fingers) f.push_back(&t);
  e.rejection = check_candidate(s, base_ok, f);
  if (e.rejection != Rejection::None) {
    e.reason = std::string("step 1: ") + to_string(e.rejection);
    return e;
  }
  Subproblem1Workspace ws;
  e.result = solve_subproblem1(s, f, ws, lp::kInfinity, &e.values, workers);
  if (e.result.status != Subproblem1Status::Optimal) {
    e.reason = std::string("vertex LP: ") + to_string(e.result.failure) + " at pose " +
               std::to_string(e.result.worst.pose) + ", acceleration vertex " +
               std::to_string(e.result.worst.acceleration) + ", wrench vertex " + std::to_string(e.result.worst.wrench);
    return e;
  }
  e.feasible = true;
  return e;
}

SearchResult solve(const Scenario& s, const SearchOptions& options) {
  const auto t0 = Clock::now();
  if (!(options.epsilon >= 0.0) || !std::isfinite(options.epsilon))
    throw std::invalid_argument("epsilon: must be a finite non-negative number");
  if (options.subsample < 0) throw std::invalid_argument("subsample: must not be negative");
  const int threads = resolve_threads(options.threads);
  Workers workers(threads);
  SearchResult out;
  out.stats.threads = threads;
  out.stats.method = options.exhaustive ? SearchMethod::Exhaustive : SearchMethod::BranchAndBound;

  const long total = count_candidates(s);
  std::vector<long> list;  // a subsample; every candidate when empty
  if (options.subsample > 0 && options.subsample < total) list = subsample(total, options.subsample, options.seed);
  out.stats.candidates = list.empty() ? total : static_cast<long>(list.size());

  // Step 1: the LIST of feasible candidates, in index order.
  Step1 st = run_step1(s, list.empty() ? nullptr : &list, workers);
  // The candidates that pass, as search nodes (in parallel: each is its own).
  const long per_base = tuples_per_base(s);
  std::vector<Node> nodes(st.feasible.size());
  std::vector<size_t> node_tracks(nodes.size() * static_cast<size_t>(st.fingers));  // slots, then used tracks
  std::vector<char> node_enveloping(nodes.size(), 0);
  std::vector<std::vector<int>> point_scratch(static_cast<size_t>(threads), std::vector<int>(st.fingers));
  workers.parallel_for(static_cast<long>(nodes.size()), [&](long i, int thread) {
    Node& n = nodes[i];
    n.index = st.feasible[i];
    std::vector<int>& pts = point_scratch[thread];
    point_tuple(st.points, st.fingers, n.index % per_base, pts.data());
    const int base = static_cast<int>(n.index / per_base);
    n.fingers.resize(static_cast<size_t>(st.fingers));
    for (int k = 0; k < st.fingers; ++k) {
      node_tracks[i * st.fingers + k] = st.slot(base, k, pts[k]);
      n.fingers[k] = st.track(base, k, pts[k]);
      node_enveloping[i] = node_enveloping[i] || n.fingers[k]->enveloping();
    }
  }, 256);
  for (char e : node_enveloping) out.stats.enveloping += e;
  // The finger tracks of feasible candidates, each once (in slot order);
  // their LP blocks are made pose by pose as the search needs them.
  constexpr size_t kUnused = static_cast<size_t>(-1);
  std::vector<size_t> used_of_slot(st.tracks.size(), kUnused);
  for (size_t slot : node_tracks) used_of_slot[slot] = 0;
  std::vector<FingerTrack*> used;
  for (size_t slot = 0; slot < used_of_slot.size(); ++slot) {
    if (used_of_slot[slot] == kUnused) continue;
    used_of_slot[slot] = used.size();
    used.push_back(st.tracks[slot].get());
  }
  for (size_t& t : node_tracks) t = used_of_slot[t];
  LpBlockMaker blocks(s, st, std::move(used), std::move(node_tracks), st.fingers);
  for (size_t r = 1; r < st.rejected.size(); ++r)
    if (st.rejected[r] > 0) out.stats.rejected[to_string(static_cast<Rejection>(r))] = st.rejected[r];
  out.stats.feasible = static_cast<long>(nodes.size());
  out.stats.step1_seconds = since(t0);

  const double eps = options.epsilon;
  // Per thread, on cache lines of its own: the threads write these at every LP.
  struct alignas(64) ThreadState {
    Subproblem1Workspace sp1;
    long solves = 0;
  };
  std::vector<ThreadState> per_thread(static_cast<size_t>(threads));
  bool interrupted = false;
  // The candidates the refinement evaluated in full, by index (a few; the
  // optimum among them): the result takes the optimum's from here.
  std::map<long, Evaluation> evaluations;
  long settled = 0;
  double incumbent = lp::kInfinity;
  auto report = [&]() {
    if (options.progress && !interrupted)
      interrupted = !options.progress(Progress{settled, static_cast<long>(nodes.size()), incumbent});
    return !interrupted;
  };
  auto drop = [&](Node& n, bool infeasible) {
    n.alive = false;
    ++settled;
    ++(infeasible ? out.stats.lp_infeasible : out.stats.eliminated);
  };

  if (options.exhaustive) {
    for (int p = 0; p < static_cast<int>(s.poses.size()); ++p) blocks.make_all(workers, p);
    std::vector<Subproblem1Result> results(nodes.size());
    std::vector<char> ran(nodes.size(), 0);
    const long block = 256;
    for (long begin = 0; begin < static_cast<long>(nodes.size()) && report(); begin += block) {
      const long end = std::min<long>(begin + block, static_cast<long>(nodes.size()));
      workers.parallel_for(end - begin, [&](long i, int thread) {
        results[begin + i] = solve_subproblem1(s, nodes[begin + i].fingers, per_thread[thread].sp1);
        per_thread[thread].solves += results[begin + i].lp_solves;
        ran[begin + i] = 1;
      }, 1);
      for (long i = begin; i < end; ++i)
        if (results[i].status == Subproblem1Status::Optimal) incumbent = std::min(incumbent, results[i].rho);
      settled = end;
    }
    for (size_t i = 0; i < nodes.size(); ++i) {
      if (ran[i] && results[i].status == Subproblem1Status::Optimal) {
        nodes[i].solved = true;
        nodes[i].rho = results[i].rho;
      } else {
        nodes[i].alive = false;
        if (ran[i]) ++out.stats.lp_infeasible;
      }
    }
  } else {
    // The paper's branch and bound (§4.1), its open choices made to solve
    // few LPs (docs/decisions.md): steps 2-4 become one probe of every
    // candidate at a likely worst vertex; steps 5-7 become best-first
    // refinement: the candidate with the least lower bound ρ̂_C gets its
    // next vertex solved, until its bound passes the next candidate's, or
    // until it is solved at 1/kEvaluateAt of its vertices: then the rest
    // are swept in full (as evaluate() does), and its value is known.
    std::vector<VertexRef> all;  // every vertex of W_cB over S_B, in (pose, j, ξ) order
    for (int p = 0; p < static_cast<int>(s.poses.size()); ++p)
      for (int j = 0; j < static_cast<int>(s.sets.accelerations[p].size()); ++j)
        for (int xi = 0; xi < static_cast<int>(s.sets.wrenches[p].size()); ++xi) all.push_back(VertexRef{p, j, xi});
    const std::vector<size_t> slot_offset = vertex_offsets(s);  // first slot of each pose
    auto slot_of = [&](const VertexRef& v) {
      return slot_offset[v.pose] + static_cast<size_t>(v.acceleration * s.sets.wrenches[v.pose].size() + v.wrench);
    };

    // A likely worst vertex x₀, by a coordinate search on the first
    // candidate (in index order) whose LPs are solvable: every RAS × REFS
    // vertex at the first pose, then the best of them at every pose.
    VertexRef seed;
    bool seeded = false;
    for (size_t k = 0; k < nodes.size() && !seeded; ++k) {
      Node& n = nodes[k];
      for (int p = 0; p < static_cast<int>(s.poses.size()); ++p) blocks.make_for(k, p, 0);
      Subproblem1Workspace& ws = per_thread[0].sp1;
      ws.begin(s, n.fingers);
      double best = -lp::kInfinity;
      bool ok = true;
      auto try_vertex = [&](const VertexRef& v) {
        const VertexResult r = solve_at(s, ws.at(v.pose), v, lp::kInfinity, VertexOutput::ValueOnly);
        ++per_thread[0].solves;
        ok = r.feasible();
        if (ok && r.phi > best) best = r.phi, seed = v;
      };
      for (int j = 0; j < static_cast<int>(s.sets.accelerations[0].size()) && ok; ++j)
        for (int xi = 0; xi < static_cast<int>(s.sets.wrenches[0].size()) && ok; ++xi) try_vertex(VertexRef{0, j, xi});
      const VertexRef pair = seed;
      for (int p = 1; p < static_cast<int>(s.poses.size()) && ok; ++p)
        if (pair.acceleration < static_cast<int>(s.sets.accelerations[p].size()) &&
            pair.wrench < static_cast<int>(s.sets.wrenches[p].size()))
          try_vertex(VertexRef{p, pair.acceleration, pair.wrench});
      if (!ok) {
        drop(n, true);
        continue;
      }
      seeded = true;
    }

    // The order in which a candidate's vertices are tried: x₀, x₀'s (j, ξ)
    // at every pose, then the rest; a vertex that lifts a candidate's bound
    // past its rival moves to the front (it is likely binding for others).
    std::vector<size_t> order;
    if (seeded) {
      order.push_back(slot_of(seed));
      for (size_t v = 0; v < all.size(); ++v)
        if (all[v].acceleration == seed.acceleration && all[v].wrench == seed.wrench && v != order[0]) order.push_back(v);
      std::vector<char> listed(all.size(), 0);
      for (size_t v : order) listed[v] = 1;
      for (size_t v = 0; v < all.size(); ++v)
        if (!listed[v]) order.push_back(v);
    }

    // Step 4 at x₀ for every candidate (in parallel): its first lower bound.
    std::vector<std::vector<char>> done(nodes.size());  // per candidate, per vertex slot: kUnsolved, kExact, kBounded
    std::vector<std::vector<size_t>> bounded(nodes.size());  // per candidate: slots the cut-off left inexact
    std::vector<long> solved_count(nodes.size(), 0);
    std::vector<size_t> worst_slot(nodes.size(), 0);  // per candidate: its worst vertex so far
    std::vector<std::vector<std::pair<size_t, double>>> solved_values(nodes.size());  // (slot, φ) solved so far
    const size_t x0 = seeded ? order[0] : 0;  // the probe's vertex slot
    if (seeded) {
      blocks.make_all(workers, all[x0].pose);
      std::vector<char> infeasible(nodes.size(), 0);
      workers.parallel_for(static_cast<long>(nodes.size()), [&](long i, int thread) {
        Node& n = nodes[i];
        if (!n.alive) return;
        per_thread[thread].sp1.begin(s, n.fingers);
        const VertexResult r =
            solve_at(s, per_thread[thread].sp1.at(all[x0].pose), all[x0], lp::kInfinity, VertexOutput::ValueOnly);
        ++per_thread[thread].solves;
        if (!r.feasible()) {
          infeasible[i] = 1;
          return;
        }
        n.lower = r.phi;  // the rest of what is known is set up if it is ever refined
        solved_count[i] = 1;
        worst_slot[i] = x0;
      }, 32);
      for (size_t i = 0; i < nodes.size(); ++i)
        if (infeasible[i]) drop(nodes[i], true);
    }
    report();

    // Steps 5-7, best first.
    auto worse = [&](size_t a, size_t b) {  // heap order: least bound, then least index, on top
      return nodes[a].lower > nodes[b].lower || (nodes[a].lower == nodes[b].lower && nodes[a].index > nodes[b].index);
    };
    std::vector<size_t> heap;
    for (size_t i = 0; i < nodes.size(); ++i)
      if (nodes[i].alive) heap.push_back(i);
    std::make_heap(heap.begin(), heap.end(), worse);
    long leader_count = 0;

    // The helper beside the refinement (with two threads or more).
    std::vector<size_t> queue = heap;
    std::sort(queue.begin(), queue.end(), [&](size_t a, size_t b) { return worse(b, a); });
    RefinementHelper helper(s, blocks, queue);
    Background beside(workers, helper.stop);
    auto publish_head = [&]() {
      for (size_t k = 0; k < kOrderHead; ++k)
        helper.head_poses[k].store(k < order.size() ? all[order[k]].pose : -1, std::memory_order_relaxed);
    };
    publish_head();
    auto start_helper = [&]() { beside.start([&](int thread) { helper.run(thread); }); };  // none on one thread
    if (seeded) start_helper();

    // A candidate to evaluate in full (see kEvaluateAt) waits until a step
    // of the refinement needs its value: the refinement goes on as far as
    // its steps cannot depend on it (the value is at least what the
    // refinement had found, `pending_lower`, so the incumbent is needed only
    // above that). Then every thread sweeps it, the helper too.
    long pending = -1;  // the node to evaluate
    double pending_lower = 0.0;
    auto settle_pending = [&]() {
      if (pending < 0) return;
      Node& n = nodes[static_cast<size_t>(pending)];
      pending = -1;
      beside.finish();
      Evaluation e = evaluate(s, candidate_at(s, n.index), workers);
      start_helper();
      per_thread[0].solves += e.result.lp_solves;
      if (e.result.status != Subproblem1Status::Optimal) {
        drop(n, true);
        return;
      }
      n.solved = true;
      // Never below the bound the refinement proved (its LPs and the sweep's
      // may differ in the last bit), so that waiting above changes nothing.
      n.rho = std::max(n.lower, e.result.rho);
      ++settled;
      incumbent = std::min(incumbent, n.rho);
      evaluations.emplace(n.index, std::move(e));
    };
    auto evaluate_in_full = [&](size_t c) {
      settle_pending();  // one at a time
      pending = static_cast<long>(c);
      pending_lower = nodes[c].lower;
    };
    auto incumbent_for = [&](double value) {  // as a comparison with `value` needs it
      if (pending >= 0 && value > pending_lower + eps) settle_pending();
      return incumbent;
    };

    // The next vertex to solve for candidate c: one the cut-off left
    // inexact (it bounds c from below, so its exact value comes first);
    // then the head of the shared order (where the leader peaks, and what
    // beat rivals lately); then a coordinate search around c's own worst
    // vertex (its (j, ξ) at every pose, then every (j, ξ) at its pose);
    // then the rest of the order.
    // Within a stay a vertex once solved stays solved, so the scans below
    // resume where they last stopped (a long stay would rescan otherwise).
    struct StayScans {
      size_t cursor = 0;                        // in `order`
      size_t swept_worst = static_cast<size_t>(-1);  // a worst vertex whose (j, ξ) is solved at every pose
      std::vector<size_t> pose_next;            // per pose: no unsolved slot before this one
    } scans;
    auto next_vertex = [&](size_t c, long& order_pos) {
      if (!bounded[c].empty()) return bounded[c].back();
      for (size_t k = 0; k < std::min(kOrderHead, order.size()); ++k) {
        if (done[c][order[k]] == kUnsolved) {
          order_pos = static_cast<long>(k);
          return order[k];
        }
      }
      const VertexRef w = all[worst_slot[c]];
      if (scans.swept_worst != worst_slot[c]) {
        for (int p = 0; p < static_cast<int>(s.poses.size()); ++p) {
          if (w.acceleration >= static_cast<int>(s.sets.accelerations[p].size()) ||
              w.wrench >= static_cast<int>(s.sets.wrenches[p].size()))
            continue;
          const size_t slot = slot_of(VertexRef{p, w.acceleration, w.wrench});
          if (done[c][slot] == kUnsolved) return slot;
        }
        scans.swept_worst = worst_slot[c];
      }
      for (size_t& slot = scans.pose_next[w.pose]; slot < slot_offset[w.pose + 1]; ++slot)
        if (done[c][slot] == kUnsolved) return slot;
      size_t& cursor = scans.cursor;
      while (done[c][order[cursor]] != kUnsolved) ++cursor;
      order_pos = static_cast<long>(cursor);
      return order[cursor];
    };
    const auto refine_start = Clock::now();
    while (!heap.empty() && !interrupted) {
      std::pop_heap(heap.begin(), heap.end(), worse);
      const size_t c = heap.back();
      heap.pop_back();
      Node& n = nodes[c];
      helper.refining.store(static_cast<long>(c), std::memory_order_relaxed);
      if (n.lower > incumbent_for(n.lower) + eps) {  // everyone left is worse than the best
        heap.push_back(c);
        break;
      }
      const double rival = heap.empty() ? lp::kInfinity : nodes[heap.front()].lower;
      const double stop = std::min(rival, incumbent_for(rival) + eps);
      if (done[c].empty()) {  // first refinement: x₀ is known from the probe
        helper.first_refined.fetch_add(1, std::memory_order_relaxed);
        done[c].assign(all.size(), kUnsolved);
        done[c][x0] = kExact;
        solved_values[c].emplace_back(x0, n.lower);
      }
      Subproblem1Workspace& ws = per_thread[0].sp1;
      ws.begin(s, n.fingers);
      bool infeasible = false;
      scans.cursor = 0;
      scans.swept_worst = static_cast<size_t>(-1);
      scans.pose_next.assign(slot_offset.begin(), slot_offset.end() - 1);
      const long evaluate_at = std::max(1L, static_cast<long>(all.size()) / kEvaluateAt);
      while (solved_count[c] < evaluate_at && n.lower <= stop) {
        long order_pos = -1;
        const size_t v = next_vertex(c, order_pos);
        // A new vertex only needs to be known above `stop`: the LP may stop
        // there (cut-off). A vertex left inexact that way is solved exactly.
        const bool again = done[c][v] == kBounded;
        blocks.make_for(c, all[v].pose, 0);
        const VertexResult r =
            solve_at(s, ws.at(all[v].pose), all[v], again ? lp::kInfinity : stop, VertexOutput::ValueOnly);
        ++per_thread[0].solves;
        if (!r.feasible()) {
          infeasible = true;
          break;
        }
        if (r.status == VertexStatus::CutOff) {
          done[c][v] = kBounded;
          bounded[c].push_back(v);
        } else {
          if (again) bounded[c].pop_back();
          done[c][v] = kExact;
          ++solved_count[c];
        }
        solved_values[c].emplace_back(v, r.phi);
        if (r.phi > n.lower) {
          n.lower = r.phi;
          worst_slot[c] = v;
          if (n.lower > stop && order_pos > 0) {  // move to front: it beat a rival
            order.erase(order.begin() + order_pos);
            order.insert(order.begin(), v);
            publish_head();
          }
        }
      }
      // The leader (the candidate solved at the most vertices) is the best
      // guess of the optimum: whenever its count doubles, its largest
      // values go first in the order, since a rival close to it most
      // likely exceeds it where it peaks.
      if (!infeasible && solved_count[c] >= 2 * leader_count && solved_count[c] >= kLeaderMinimum) {
        leader_count = solved_count[c];
        std::vector<double> value(all.size(), -lp::kInfinity);
        for (const auto& sv : solved_values[c]) value[sv.first] = sv.second;
        std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return value[a] > value[b]; });
        publish_head();
      }
      if (infeasible) {
        drop(n, true);
      } else if (solved_count[c] >= evaluate_at && n.lower <= stop) {
        evaluate_in_full(c);
      } else if (n.lower > incumbent_for(n.lower) + eps) {
        drop(n, false);
      } else {
        heap.push_back(c);
        std::push_heap(heap.begin(), heap.end(), worse);
      }
      if (settled % 256 == 0) report();
    }
    settle_pending();
    beside.finish();
    out.stats.refine_seconds = since(refine_start);
    // What is left unsolved was ruled out by the bound.
    for (size_t c : heap) {
      if (nodes[c].alive && !nodes[c].solved) {
        nodes[c].alive = false;
        ++out.stats.eliminated;
        ++settled;
      }
    }
  }

  report();  // the last word: every candidate settled, the incumbent is ρ
  out.stats.search_seconds = since(t0) - out.stats.step1_seconds;
  for (const ThreadState& t : per_thread) out.stats.lp_solves += t.solves;
  // The optimum: the lowest-index candidate within ε of the best value.
  double best = lp::kInfinity;
  for (const Node& n : nodes)
    if (n.alive && n.solved) best = std::min(best, n.rho);
  const Node* chosen = nullptr;
  for (const Node& n : nodes) {
    if (n.alive && n.solved && n.rho <= best + eps) {
      chosen = &n;
      break;
    }
  }
  if (interrupted) {
    out.status = SearchStatus::Interrupted;
    out.reason = "stopped before the optimum was proved";
  } else if (!chosen) {
    out.status = SearchStatus::Infeasible;
    out.reason = nodes.empty() ? "no candidate passes step 1 (reachability, joint limits, interference, contacts)"
                               : "every candidate that passes step 1 has a vertex LP with no solution";
  } else {
    out.status = SearchStatus::Optimal;
    out.optimum_index = chosen->index;
    const auto done_already = evaluations.find(chosen->index);
    out.optimum = done_already != evaluations.end() ? std::move(done_already->second)
                                                    : evaluate(s, candidate_at(s, chosen->index), workers);
    out.rho = out.optimum.result.rho;
  }
  // The search's tracks and blocks, freed here so that the timed solve
  // includes it, each by the thread that made it (freeing on a helper while
  // the search went on was slower: the threads contend for one arena).
  blocks.release(workers);
  st.release(workers);
  nodes.clear();
  out.stats.seconds = since(t0);
  return out;
}

}  // namespace graspopt
