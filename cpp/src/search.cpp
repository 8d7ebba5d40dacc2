#include "graspopt/search.hpp"

#include "graspopt/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>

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

// Step 1 over a list of candidates: the finger tracks they need (each
// computed once), the bases' clearance, and each candidate's verdict.
struct Step1 {
  std::vector<std::unique_ptr<FingerTrack>> tracks;  // [(base · F + finger) · P + point]
  std::vector<signed char> base_ok;                  // per base: -1 unknown, 0 no, 1 yes
  std::vector<Rejection> verdict;                    // per listed candidate
  int fingers = 0, points = 0;
  const FingerTrack* track(int base, int finger, int point) const {
    return tracks[(static_cast<size_t>(base) * fingers + finger) * points + point].get();
  }
};

Step1 run_step1(const Scenario& s, const std::vector<long>& list, int threads) {
  Step1 st;
  st.fingers = static_cast<int>(s.hand.fingers.size());
  st.points = static_cast<int>(s.object.candidates.size());
  const long per_base = tuples_per_base(s);
  const size_t bases = s.search.bases.size();
  st.tracks.resize(bases * st.fingers * st.points);
  st.base_ok.assign(bases, -1);
  std::vector<char> needed(st.tracks.size(), 0);
  for (long c : list) {
    const long b = c / per_base;
    st.base_ok[b] = 0;
    const auto pts = point_tuple(st.points, st.fingers, c % per_base);
    for (int i = 0; i < st.fingers; ++i) needed[(static_cast<size_t>(b) * st.fingers + i) * st.points + pts[i]] = 1;
  }
  const Step1Context context(s);
  std::vector<long> base_list;
  for (size_t b = 0; b < bases; ++b)
    if (st.base_ok[b] == 0) base_list.push_back(static_cast<long>(b));
  parallel_for(static_cast<long>(base_list.size()), threads, [&](long i, int) {
    const long b = base_list[i];
    st.base_ok[b] = base_clear(s, context, s.search.bases[b]) ? 1 : 0;
  }, 8);

  std::vector<long> track_list;
  for (size_t t = 0; t < needed.size(); ++t)
    if (needed[t] && st.base_ok[t / (st.fingers * st.points)] == 1) track_list.push_back(static_cast<long>(t));
  // One workspace per thread per finger: KDL solvers keep scratch memory.
  std::vector<std::vector<FingerWorkspace>> ws(static_cast<size_t>(threads));
  for (auto& w : ws)
    for (const Finger& f : s.hand.fingers) w.emplace_back(f);
  parallel_for(static_cast<long>(track_list.size()), threads, [&](long i, int thread) {
    const long t = track_list[i];
    const int point = static_cast<int>(t % st.points);
    const int finger = static_cast<int>((t / st.points) % st.fingers);
    const long base = t / (static_cast<long>(st.points) * st.fingers);
    st.tracks[t] = std::make_unique<FingerTrack>(
        track_finger(s, context, finger, s.search.bases[base], point, ws[thread][finger]));
  }, 16);

  st.verdict.assign(list.size(), Rejection::None);
  parallel_for(static_cast<long>(list.size()), threads, [&](long i, int) {
    const long c = list[i];
    const long b = c / per_base;
    if (st.base_ok[b] != 1) {
      st.verdict[i] = Rejection::BaseObject;
      return;
    }
    const auto pts = point_tuple(st.points, st.fingers, c % per_base);
    std::vector<const FingerTrack*> f(st.fingers);
    for (int k = 0; k < st.fingers; ++k) f[k] = st.track(static_cast<int>(b), k, pts[k]);
    st.verdict[i] = check_candidate(s, true, f);
  }, 256);
  return st;
}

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

Evaluation evaluate(const Scenario& s, const Candidate& candidate) {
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
  }
  std::vector<const FingerTrack*> f;
  for (const FingerTrack& t : e.fingers) f.push_back(&t);
  e.rejection = check_candidate(s, base_ok, f);
  if (e.rejection != Rejection::None) {
    e.reason = std::string("step 1: ") + to_string(e.rejection);
    return e;
  }
  VertexLp lp;
  e.result = solve_subproblem1(s, f, lp, lp::kInfinity, &e.values);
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
  SearchResult out;
  out.stats.threads = threads;
  out.stats.method = options.exhaustive ? "exhaustive" : "branch-and-bound";

  const long total = count_candidates(s);
  std::vector<long> list;
  if (options.subsample > 0) {
    list = subsample(total, options.subsample, options.seed);
  } else {
    list.resize(static_cast<size_t>(total));
    std::iota(list.begin(), list.end(), 0L);
  }
  out.stats.candidates = static_cast<long>(list.size());

  // Step 1: the LIST of feasible candidates, in index order.
  const Step1 st = run_step1(s, list, threads);
  std::vector<Node> nodes;
  const long per_base = tuples_per_base(s);
  for (size_t i = 0; i < list.size(); ++i) {
    if (st.verdict[i] != Rejection::None) {
      ++out.stats.rejected[to_string(st.verdict[i])];
      continue;
    }
    Node n;
    n.index = list[i];
    const auto pts = point_tuple(st.points, st.fingers, n.index % per_base);
    for (int k = 0; k < st.fingers; ++k) n.fingers.push_back(st.track(static_cast<int>(n.index / per_base), k, pts[k]));
    bool env = false;
    for (const FingerTrack* t : n.fingers) env = env || t->enveloping();
    out.stats.enveloping += env ? 1 : 0;
    nodes.push_back(std::move(n));
  }
  out.stats.feasible = static_cast<long>(nodes.size());
  out.stats.step1_seconds = since(t0);

  const double eps = options.epsilon;
  std::vector<VertexLp> lps(static_cast<size_t>(threads));
  std::vector<long> solves(static_cast<size_t>(threads), 0);
  bool interrupted = false;
  long settled = 0;
  double incumbent = lp::kInfinity;
  auto report = [&]() {
    if (options.progress && !interrupted)
      interrupted = !options.progress(Progress{settled, static_cast<long>(nodes.size()), incumbent});
    return !interrupted;
  };
  auto full_solve = [&](Node& n, double cutoff, int thread) {
    const Subproblem1Result r = solve_subproblem1(s, n.fingers, lps[thread], cutoff);
    solves[thread] += r.lp_solves;
    return r;
  };

  if (options.exhaustive) {
    std::vector<Subproblem1Result> results(nodes.size());
    std::atomic<long> done{0};
    const long block = 256;
    for (long begin = 0; begin < static_cast<long>(nodes.size()) && report(); begin += block) {
      const long end = std::min<long>(begin + block, static_cast<long>(nodes.size()));
      parallel_for(end - begin, threads, [&](long i, int thread) {
        results[begin + i] = full_solve(nodes[begin + i], lp::kInfinity, thread);
        ++done;
      }, 1);
      settled = done.load();
    }
    for (size_t i = 0; i < nodes.size(); ++i) {
      if (i < results.size() && results[i].status == Subproblem1Status::Optimal) {
        nodes[i].solved = true;
        nodes[i].rho = results[i].rho;
      } else {
        nodes[i].alive = false;
        if (!interrupted) ++out.stats.lp_infeasible;
      }
    }
  } else {
    // Step 2: the first candidate (in index order) whose Subproblem 1 is
    // solvable gives the incumbent ρ̂ and the vertex x̂ that attains it.
    VertexRef probe;
    size_t first = 0;
    for (; first < nodes.size(); ++first) {
      const Subproblem1Result r = full_solve(nodes[first], lp::kInfinity, 0);
      ++settled;
      if (r.status == Subproblem1Status::Optimal) {
        nodes[first].solved = true;
        nodes[first].rho = nodes[first].lower = incumbent = r.rho;
        probe = r.worst;
        break;
      }
      nodes[first].alive = false;
      ++out.stats.lp_infeasible;
      if (!report()) break;
    }
    std::vector<VertexRef> probed;
    while (first < nodes.size() && !interrupted) {
      // Step 4: Subproblem 2 at x̂ for every candidate still in the LIST,
      // stopping each LP as soon as it is proved above ρ̂ + ε.
      if (std::find(probed.begin(), probed.end(), probe) == probed.end()) {
        probed.push_back(probe);
        const double cutoff = incumbent + eps;
        std::vector<signed char> outcome(nodes.size(), 0);  // 1: bound, 2: infeasible
        parallel_for(static_cast<long>(nodes.size()), threads, [&](long i, int thread) {
          Node& n = nodes[i];
          if (!n.alive || n.solved) return;
          VertexLp& lp = lps[thread];
          lp.prepare(grasp_at_pose(s, n.fingers, probe.pose), s.cones);
          const VertexResult v = solve_at(s, lp, probe, cutoff);
          ++solves[thread];
          if (!v.feasible()) {
            outcome[i] = 2;
          } else {
            n.lower = std::max(n.lower, v.phi);
            if (v.status == VertexStatus::CutOff || n.lower > cutoff) outcome[i] = 1;
          }
        }, 32);
        for (size_t i = 0; i < nodes.size(); ++i) {
          if (outcome[i] == 0) continue;
          nodes[i].alive = false;
          ++settled;
          ++(outcome[i] == 1 ? out.stats.eliminated : out.stats.lp_infeasible);
        }
        if (!report()) break;
      }
      // Steps 5-6: fully solve the unsolved candidate with the least bound
      // (ties: lowest index), until one holds its own against ρ̂.
      bool advanced = false;
      for (;;) {
        long pick = -1;
        for (size_t i = 0; i < nodes.size(); ++i) {
          const Node& n = nodes[i];
          if (n.alive && !n.solved && (pick < 0 || n.lower < nodes[pick].lower)) pick = static_cast<long>(i);
        }
        if (pick < 0) break;  // Step 7: every candidate left is solved
        Node& n = nodes[pick];
        const Subproblem1Result r = full_solve(n, incumbent + eps, 0);
        ++settled;
        if (r.status != Subproblem1Status::Optimal || r.rho > incumbent + eps) {
          n.alive = false;
          ++(r.status == Subproblem1Status::Infeasible ? out.stats.lp_infeasible : out.stats.eliminated);
          if (!report()) break;
          continue;
        }
        n.solved = true;
        n.rho = n.lower = r.rho;
        if (r.rho < incumbent) {
          incumbent = r.rho;
          probe = r.worst;
        }
        advanced = true;
        break;
      }
      if (!advanced || interrupted) break;
      // Candidates solved earlier may now be beyond the new incumbent.
      for (Node& n : nodes) {
        if (n.alive && n.solved && n.rho > incumbent + eps) {
          n.alive = false;
          ++out.stats.eliminated;
        }
      }
    }
  }

  for (long v : solves) out.stats.lp_solves += v;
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
    out.status = "interrupted";
    out.reason = "stopped before the optimum was proved";
  } else if (!chosen) {
    out.status = "infeasible";
    out.reason = nodes.empty() ? "no candidate passes step 1 (reachability, joint limits, interference, contacts)"
                               : "every candidate that passes step 1 has a vertex LP with no solution";
  } else {
    out.status = "optimal";
    out.optimum_index = chosen->index;
    out.optimum = evaluate(s, candidate_at(s, chosen->index));
    out.rho = out.optimum.result.rho;
  }
  out.stats.seconds = since(t0);
  return out;
}

}  // namespace graspopt
