// The search (paper §4.1): step 1 over the search space, then the branch
// and bound (or exhaustive search) over the feasible candidates, then the
// optimum evaluated. Each part is a file of its own under search/.
#include "graspopt/search.hpp"

#include "graspopt/diagnose.hpp"
#include "graspopt/errors.hpp"
#include "graspopt/parallel.hpp"
#include "search/branch_and_bound.hpp"
#include "search/exhaustive.hpp"
#include "search/lp_block_cache.hpp"
#include "search/step1_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include <unistd.h>

namespace graspopt {

namespace {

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
  // The shuffle's array idx (idx[i] = i at first) held sparsely: only the
  // entries a swap has moved, so memory follows k, not the whole space's n.
  k = std::min(k, n);
  std::unordered_map<long, long> moved;
  moved.reserve(static_cast<size_t>(k));
  auto idx = [&moved](long i) {
    const auto it = moved.find(i);
    return it == moved.end() ? i : it->second;
  };
  std::vector<long> out(static_cast<size_t>(k));
  for (long i = 0; i < k; ++i) {
    const long j = i + static_cast<long>(next() % static_cast<std::uint64_t>(n - i));
    const long at_i = idx(i);
    out[static_cast<size_t>(i)] = idx(j);  // swap(idx[i], idx[j]); position i is never read again
    moved[j] = at_i;
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The positions of the k best solved values (NaN: not solved), best first:
// each time the lowest position within ε of the least value left. In
// O(n log n), so that any k is cheap: positions in order of value feed a heap
// of those within ε of the least value left, lowest position on top (the
// bound only rises, so a position once within stays within).
std::vector<size_t> rank_best(const std::vector<double>& rho, size_t k, double epsilon) {
  std::vector<size_t> by_value;
  for (size_t i = 0; i < rho.size(); ++i)
    if (!std::isnan(rho[i])) by_value.push_back(i);
  std::sort(by_value.begin(), by_value.end(), [&rho](size_t a, size_t b) { return rho[a] < rho[b]; });
  std::vector<char> taken(rho.size(), 0);
  std::priority_queue<size_t, std::vector<size_t>, std::greater<size_t>> within;
  std::vector<size_t> ranked;
  size_t least = 0, next = 0;  // in by_value: the least value not taken, the first not yet within
  while (ranked.size() < k) {
    while (least < by_value.size() && taken[by_value[least]]) ++least;
    if (least == by_value.size()) break;
    const double bound = rho[by_value[least]] + epsilon;
    while (next < by_value.size() && rho[by_value[next]] <= bound) within.push(by_value[next++]);
    const size_t chosen = within.top();
    within.pop();
    taken[chosen] = 1;
    ranked.push_back(chosen);
  }
  return ranked;
}

// Per base, the least ρ_C of its candidates: the branch and bound again on
// each base's feasible candidates alone, over the same finger tracks (each
// base has tracks of its own). Bases are searched side by side, each on one
// thread with the table's workspaces of that thread; each search keeps its
// own statistics, so the main search's stay as they are.
std::vector<double> best_per_base(const Scenario& s, const SearchOptions& options, Workers& workers,
                                  detail::Step1Table& table, const std::vector<detail::FeasibleCandidate>& candidates,
                                  const std::vector<FingerTrack*>& tracks, const std::vector<size_t>& candidate_tracks) {
  const int fingers = table.fingers();
  std::vector<double> best(s.search.bases.size(), std::numeric_limits<double>::quiet_NaN());
  SearchOptions quiet = options;  // no progress callback, the optimum alone, no limit (only after an optimum)
  quiet.progress = nullptr;
  quiet.top = 1;
  quiet.time_limit = 0.0;
  std::vector<size_t> first{0};  // each base's candidates: [first[k], first[k + 1])
  for (size_t i = 1; i <= candidates.size(); ++i)
    if (i == candidates.size() || candidates[i].index / table.per_base() != candidates[i - 1].index / table.per_base())
      first.push_back(i);
  if (candidates.empty()) return best;
  workers.parallel_for(static_cast<long>(first.size()) - 1, [&](long k, int thread) {
    const size_t begin = first[k], end = first[k + 1];
    const long base = candidates[begin].index / table.per_base();
    const std::vector<detail::FeasibleCandidate> own(candidates.begin() + begin, candidates.begin() + end);
    // The base's own tracks only, renumbered: a cache sized by every track
    // would cost more to set up than the base's search.
    std::vector<size_t> own_tracks(candidate_tracks.begin() + begin * fingers,
                                   candidate_tracks.begin() + end * fingers);
    std::vector<FingerTrack*> local;
    for (size_t t : detail::renumber_distinct(own_tracks)) local.push_back(tracks[t]);
    Workers alone(1);
    detail::LpBlockCache blocks(s, table, std::move(local), std::move(own_tracks), thread);
    detail::SearchProgress progress(quiet);
    progress.begin_search(static_cast<long>(own.size()));
    SearchStats stats;
    std::vector<detail::ThreadState> per_thread(1);
    detail::SearchContext context{s, quiet, alone, own, blocks, per_thread, progress, stats};
    const detail::MethodResult found = detail::BranchAndBound(context).run();
    const std::vector<size_t> chosen = rank_best(found.rho, 1, options.epsilon);  // the optimum's tie rule
    if (!chosen.empty()) best[base] = found.rho[chosen[0]];
  }, 1);
  return best;
}

std::vector<CandidateValue> candidate_values(const std::vector<detail::FeasibleCandidate>& candidates,
                                             const detail::MethodResult& found) {
  std::vector<CandidateValue> out(candidates.size());
  for (size_t i = 0; i < candidates.size(); ++i) {
    CandidateValue& v = out[i];
    v.index = candidates[i].index;
    v.value = found.lower[i];
    v.kind = found.infeasible[i]           ? CandidateValue::Kind::Infeasible
             : !std::isnan(found.rho[i])     ? CandidateValue::Kind::Exact
             : !std::isnan(found.lower[i]) ? CandidateValue::Kind::LowerBound
                                           : CandidateValue::Kind::Unknown;
  }
  return out;
}

// A proven lower bound on the optimum: the least bound of the candidates
// (an exact ρ_C, or the largest vertex value solved, which ρ_C is at least);
// one ruled out has a bound above the incumbent, so it is never the least
// (docs/decisions.md, "Stopping early"). NaN while some candidate has none.
double least_bound(const detail::MethodResult& found) {
  double least = lp::kInfinity;
  for (size_t i = 0; i < found.lower.size(); ++i) {
    if (found.infeasible[i]) continue;
    if (std::isnan(found.lower[i])) return std::numeric_limits<double>::quiet_NaN();
    least = std::min(least, found.lower[i]);
  }
  return least;
}

}  // namespace

const char* to_string(SearchStatus status) {
  switch (status) {
    case SearchStatus::Optimal: return "optimal";
    case SearchStatus::Infeasible: return "infeasible";
    case SearchStatus::Interrupted: return "interrupted";
    case SearchStatus::Stopped: return "stopped";
  }
  return "?";
}

const char* to_string(CandidateValue::Kind kind) {
  switch (kind) {
    case CandidateValue::Kind::Exact: return "exact";
    case CandidateValue::Kind::LowerBound: return "lower_bound";
    case CandidateValue::Kind::Infeasible: return "infeasible";
    case CandidateValue::Kind::Unknown: return "unknown";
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
  const long per_base = total / static_cast<long>(s.search.bases.size());
  Candidate c;
  c.base = s.search.bases[index / per_base];
  if (!s.search.rotations.empty()) c.rotation = s.search.rotations[index / per_base];
  c.points = point_tuple(static_cast<int>(s.object.candidates.size()), static_cast<int>(s.hand.fingers.size()),
                         index % per_base);
  return c;
}

Evaluation evaluate(const Scenario& s, const Candidate& candidate, int threads) {
  if (threads < 0 || threads > kMaxThreads)
    throw std::invalid_argument("threads: expected 0 (every core) to " + std::to_string(kMaxThreads) + ", got " +
                                std::to_string(threads));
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
  check::finite(candidate.rotation, "candidate.rotation");
  if (s.space == Space::Planar && !candidate.rotation.isIdentity(0.0))
    throw std::invalid_argument("candidate.rotation: a planar palm does not turn (identity expected)");

  Evaluation e;
  e.candidate = candidate;
  const std::unique_ptr<const Step1> step1 = make_step1(s);
  const Pose palm = candidate.palm();
  const Rejection base_verdict = step1->base_rejection(palm);
  for (int i = 0; i < F; ++i) {
    FingerWorkspace ws(s.hand.fingers[i]);
    e.fingers.push_back(step1->track_finger(i, palm, candidate.points[i], ws));
    step1->add_mechanics(ws, e.fingers.back());
  }
  std::vector<const FingerTrack*> f;
  for (const FingerTrack& t : e.fingers) f.push_back(&t);
  e.rejection = step1->check_candidate(base_verdict, f);
  if (e.rejection != Rejection::None) {
    // Which finger, and where: the first finger whose own track fails
    // (check_candidate's order), else the rule is the base's or the pair's.
    e.reason = std::string("step 1: ") + to_string(e.rejection);
    if (base_verdict == Rejection::Obstacle) e.reason += " (the palm)";
    if (e.rejection == Rejection::CoupledJoints) e.reason += ": " + coupling_detail(s, f);
    const bool finger_rule = base_verdict == Rejection::None && e.rejection != Rejection::FingerFinger &&
                             e.rejection != Rejection::CoupledJoints;
    for (const FingerTrack& t : e.fingers) {
      if (!finger_rule || t.feasible()) continue;
      e.reason += " (finger " + std::to_string(t.finger + 1) + " on point " + std::to_string(t.point) +
                  (t.failed_pose < 0 ? std::string(", at the reference pose B_r)")
                                     : ", at pose " + std::to_string(t.failed_pose) + ")");
      const std::string detail = rejection_detail(s, t);
      if (!detail.empty()) e.reason += ": " + detail;
      break;
    }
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
  canonical_worst(s, e);
  return e;
}

void canonical_worst(const Scenario& s, Evaluation& e) {
  if (!e.feasible) return;
  std::vector<const FingerTrack*> f;
  for (const FingerTrack& t : e.fingers) f.push_back(&t);
  Subproblem1Workspace ws;
  ws.begin(s, f);
  VertexLp& lp = ws.at(e.result.worst.pose);
  VertexResult at = solve_at(s, lp, e.result.worst, lp::kInfinity, VertexOutput::Full);
  if (at.status != VertexStatus::Optimal) return;
  lp.canonicalize(at);
  at.phi = e.result.rho;  // the same vertex: its value, bit for bit, is the sweep's
  e.result.at_worst = std::move(at);
}

// Step 1 keeps each feasible finger track at every pose. Refused before any work: a space whose tracks, were
// every one feasible, would not fit in this machine's memory (10^6 poses of Case I: 9 TB; the paper's cases
// need at most 0.1 GB). docs/decisions.md, "Magnitudes, counts and Ctrl-C".
namespace {
void check_step1_memory(const Scenario& s) {
  const double slots = static_cast<double>(s.search.bases.size()) * static_cast<double>(s.hand.fingers.size()) *
                       static_cast<double>(s.object.candidates.size());
  const double bytes = slots * (sizeof(FingerTrack) + static_cast<double>(s.poses.size()) * sizeof(FingerPose));
  const double machine = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (machine > 0.0 && bytes > machine) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "step 1 may keep " << slots << " finger tracks (bases x fingers x points) at " << s.poses.size()
        << " poses each: " << bytes / 1e9 << " GB were every track feasible, more than this machine's "
        << machine / 1e9 << " GB; use fewer poses, bases or candidate points";
    throw FieldError("workspace", msg.str());
  }
}
// Why a search stopped: the time limit (as the user wrote it, 1e-09 or 2.5, not std::to_string's six
// decimals) or the caller, and `when`.
// Why nothing is feasible when step 1 passed some: the lowest-index such candidate and its first vertex
// whose LP has no solution, so that a user can look at it (`graspopt evaluate`, graspopt.evaluate).
std::string infeasible_lp_example(const Scenario& s, long index, Workers& workers) {
  const Evaluation e = evaluate(s, candidate_at(s, index), workers);
  std::ostringstream out;
  out.precision(6);
  out << "every candidate that passes step 1 has a vertex LP with no solution: e.g. candidate " << index
      << " (base (" << e.candidate.base.x() << ", " << e.candidate.base.y() << ", " << e.candidate.base.z()
      << "), points";
  for (int p : e.candidate.points) out << " " << p;
  out << ")";
  size_t k = 0;
  for (size_t pose = 0; pose < s.sets.accelerations.size(); ++pose)
    for (size_t j = 0; j < s.sets.accelerations[pose].size(); ++j)
      for (size_t xi = 0; xi < s.sets.wrenches[pose].size(); ++xi, ++k)
        if (k < e.values.size() && std::isnan(e.values[k])) {
          out << " at pose " << pose << ", acceleration vertex " << j << ", wrench vertex " << xi
              << ": no contact forces within the friction pyramids meet its equations; `graspopt evaluate` with that "
                 "base and those points shows the candidate";
          return out.str();
        }
  return out.str();
}

std::string stop_reason(const detail::SearchProgress& progress, const SearchOptions& options, const std::string& when) {
  if (!progress.timed_out()) return "stopped " + when;
  std::ostringstream limit;
  limit << options.time_limit;
  return "the time limit (" + limit.str() + " s) was reached " + when;
}
}  // namespace

SearchResult solve(const Scenario& s, const SearchOptions& options) {
  using detail::Clock;
  const auto t0 = Clock::now();
  if (!(options.epsilon >= 0.0) || !std::isfinite(options.epsilon))
    throw std::invalid_argument("epsilon: must be a finite non-negative number");
  if (options.subsample < 0) throw std::invalid_argument("subsample: must not be negative");
  if (options.top < 1) throw std::invalid_argument("top: expected at least 1, got " + std::to_string(options.top));
  if (!(options.time_limit >= 0.0))
    throw std::invalid_argument("time_limit: expected a non-negative number of seconds (0: no limit)");
  if (options.threads < 0 || options.threads > kMaxThreads)
    throw std::invalid_argument("threads: expected 0 (every core) to " + std::to_string(kMaxThreads) + ", got " +
                                std::to_string(options.threads));
  const int threads = resolve_threads(options.threads);
  Workers workers(threads);
  SearchResult out;
  out.stats.threads = threads;
  out.stats.method = options.exhaustive ? SearchMethod::Exhaustive : SearchMethod::BranchAndBound;

  // S_C, or a subsample of it (every candidate when `list` is empty).
  const long total = count_candidates(s);
  check_step1_memory(s);
  std::vector<long> list;
  if (options.subsample > 0 && options.subsample < total) list = subsample(total, options.subsample, options.seed);
  out.stats.candidates = list.empty() ? total : static_cast<long>(list.size());

  // Step 1: the LIST of feasible candidates, in index order.
  const std::unique_ptr<const Step1> step1 = make_step1(s);
  detail::SearchProgress progress(options, t0);
  detail::Step1Table table(s, *step1, list.empty() ? nullptr : &list, workers, progress);
  if (progress.interrupted() && !table.complete()) {  // stopped in step 1: nothing solved, nothing bounded
    out.status = progress.timed_out() ? SearchStatus::Stopped : SearchStatus::Interrupted;
    out.reason = stop_reason(progress, options, "during step 1, before any candidate was solved");
    out.stats.step1_seconds = out.stats.seconds = detail::since(t0);
    table.release(workers);
    return out;
  }
  detail::FeasibleSet feasible = detail::gather_feasible(table, workers);
  // (kept for the per-base searches when they are asked for, else moved)
  detail::LpBlockCache blocks = options.per_base
                                    ? detail::LpBlockCache(s, table, feasible.tracks, feasible.candidate_tracks)
                                    : detail::LpBlockCache(s, table, std::move(feasible.tracks),
                                                           std::move(feasible.candidate_tracks));
  for (size_t r = 1; r < table.rejected().size(); ++r)
    if (table.rejected()[r] > 0) out.stats.rejected[to_string(static_cast<Rejection>(r))] = table.rejected()[r];
  out.stats.feasible = static_cast<long>(feasible.candidates.size());
  out.stats.enveloping = feasible.enveloping;
  out.stats.step1_seconds = detail::since(t0);

  // Steps 2-7: the candidates' values, as far as the optimum needs them.
  std::vector<detail::ThreadState> per_thread(static_cast<size_t>(threads));
  progress.begin_search(out.stats.feasible);
  detail::SearchContext context{s, options, workers, feasible.candidates, blocks, per_thread, progress, out.stats};
  detail::MethodResult found =
      options.exhaustive ? detail::solve_exhaustive(context) : detail::BranchAndBound(context).run();
  progress.report();  // the last word: every candidate settled, the incumbent is ρ
  out.stats.search_seconds = detail::since(t0) - out.stats.step1_seconds;
  for (const detail::ThreadState& t : per_thread) out.stats.lp_solves += t.solves;

  // The optimum: the lowest-index candidate within ε of the best value;
  // the k best: the same rule again among those left.
  std::vector<size_t> ranked = rank_best(found.rho, static_cast<size_t>(options.top), options.epsilon);
  const long chosen = ranked.empty() ? -1 : feasible.candidates[ranked[0]].index;
  if (options.keep_values) out.values = candidate_values(feasible.candidates, found);
  if (options.per_base && !progress.interrupted())
    out.base_best = best_per_base(s, options, workers, table, feasible.candidates, feasible.tracks,
                                  feasible.candidate_tracks);
  if (progress.interrupted()) {
    // What is known so far: the best candidate solved (if any) and the bound.
    out.status = progress.timed_out() ? SearchStatus::Stopped : SearchStatus::Interrupted;
    out.reason = stop_reason(progress, options, "before the optimum was proved");
    out.lower_bound = least_bound(found);
  } else if (chosen < 0) {
    out.status = SearchStatus::Infeasible;
    out.reason = feasible.candidates.empty()
                     ? (s.obstacles.empty()
                            ? "no candidate passes step 1 (reachability, joint limits, interference, contacts)"
                            : "no candidate passes step 1 (reachability, joint limits, interference, contacts, obstacles)")
                     : infeasible_lp_example(s, feasible.candidates.front().index, workers);
  } else {
    out.status = SearchStatus::Optimal;
  }
  if (chosen >= 0) {
    out.optimum_index = chosen;
    const auto done_already = found.evaluations.find(chosen);
    out.optimum = done_already != found.evaluations.end() ? std::move(done_already->second)
                                                          : evaluate(s, candidate_at(s, chosen), workers);
    if (done_already != found.evaluations.end()) canonical_worst(s, out.optimum);
    out.rho = out.optimum.result.rho;
    for (size_t k = 0; k < ranked.size(); ++k) {
      const long index = feasible.candidates[ranked[k]].index;
      out.top_index.push_back(index);
      if (k == 0) {
        out.top.push_back(out.optimum);
        continue;
      }
      const auto done = found.evaluations.find(index);
      out.top.push_back(done != found.evaluations.end() ? std::move(done->second)
                                                        : evaluate(s, candidate_at(s, index), workers));
      if (done != found.evaluations.end()) canonical_worst(s, out.top.back());
    }
    if (out.status == SearchStatus::Optimal) out.lower_bound = out.rho;
  }
  // The search's tracks and blocks, freed here so that the timed solve
  // includes it, each by the thread that made it (docs/decisions.md, "Speed").
  blocks.release(workers);
  table.release(workers);
  feasible.candidates.clear();
  out.stats.seconds = detail::since(t0);
  return out;
}

BracketResult solve_bracket(const Scenario& scenario, const SearchOptions& options) {
  if (scenario.space != Space::Spatial)
    throw std::invalid_argument("scenario.space: a bracket is for spatial scenarios (planar cones are exact)");
  Scenario s = scenario;
  BracketResult b;
  s.cones.approximation = ConeApproximation::Inscribed;
  b.inscribed = solve(s, options);
  s.cones.approximation = ConeApproximation::Circumscribed;
  b.circumscribed = solve(s, options);
  return b;
}

}  // namespace graspopt
