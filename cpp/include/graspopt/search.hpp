// graspopt: the answer to eq. (13): which candidate grasp, and how good,
// proved optimal over the candidate set by the paper's branch and bound
// (§4.1, steps 1-7), or by exhaustive search; and the evaluation of one
// candidate (Subproblem 1 with the value of every pose × vertex).
#pragma once

#include "graspopt/candidates.hpp"
#include "graspopt/scenario.hpp"
#include "graspopt/subproblem1.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace graspopt {

/// \brief Where a solve stands, for progress bars.
struct Progress {
  long done = 0;                    ///< of `total`, in this phase
  long total = 0;
  double incumbent = lp::kInfinity;  ///< ρ̂, the best value proved so far
  /// "step 1" (done: finger tracks and bases worked out), "probe" (done:
  /// feasible candidates given their first bound) or "search" (done:
  /// feasible candidates settled, solved or eliminated).
  const char* phase = "search";
};

/// How a search ended.
enum class SearchStatus {
  Optimal,      ///< the optimum is proved
  Infeasible,   ///< no candidate is feasible (see SearchResult::reason)
  Interrupted,  ///< the progress callback stopped it first (the best found so far and lower_bound as for Stopped)
  Stopped,      ///< SearchOptions::time_limit was reached first: the best found so far and SearchResult::lower_bound
};
const char* to_string(SearchStatus status);

/// Which method proved the optimum.
enum class SearchMethod { BranchAndBound, Exhaustive };
const char* to_string(SearchMethod method);

struct SearchOptions {
  int threads = 0;         ///< 0: every core
  bool exhaustive = false;  ///< Subproblem 1 of every feasible candidate instead of branch and bound
  double epsilon = 1e-9;    ///< values within ε of the best are ties, broken by candidate index
  /// Prove the `top` best candidates (the k least ρ_C, ties by candidate
  /// index), not only the optimum: SearchResult::top. 1: the optimum alone.
  int top = 1;
  /// Keep every feasible candidate's value or the bound that ruled it out
  /// (SearchResult::values).
  bool keep_values = false;
  /// Also prove the best ρ_C of each base (SearchResult::base_best, for a
  /// base map): one branch and bound per base over the same step 1.
  bool per_base = false;
  long subsample = 0;       ///< > 0: search only this many candidates drawn at random
  std::uint64_t seed = 0;   ///< of the subsample
  /// > 0: stop once this many seconds (wall clock, from the start of the
  /// solve) have passed, checked after step 1 and between the steps of the
  /// search; the result is then SearchStatus::Stopped. 0 (or more than
  /// 10^9): no limit.
  double time_limit = 0.0;
  /// Called now and then from the calling thread; return false to stop
  /// (the result's status is then SearchStatus::Interrupted).
  std::function<bool(const Progress&)> progress;
};

struct SearchStats {
  long candidates = 0;   ///< in the search space (after the subsample)
  long feasible = 0;     ///< passing step 1 at every pose
  long enveloping = 0;   ///< feasible with an enveloping contact
  std::map<std::string, long> rejected;  ///< by step 1, per reason
  long lp_solves = 0;      ///< vertex LPs, those of the candidates evaluated in full included
  long eliminated = 0;     ///< feasible candidates ruled out by the bound
  long lp_infeasible = 0;  ///< feasible candidates with a vertex LP that has no solution
  double seconds = 0.0;
  double step1_seconds = 0.0;   ///< of `seconds`: step 1 (feasibility and finger mechanics)
  double search_seconds = 0.0;  ///< of `seconds`: the vertex LPs of the branch and bound (or exhaustive search)
  /// of `search_seconds`: the best-first refinement (steps 5-7), the
  /// sequential part of the branch and bound (0 for exhaustive search)
  double refine_seconds = 0.0;
  int threads = 1;
  SearchMethod method = SearchMethod::BranchAndBound;
};

/// \brief One candidate, evaluated: step 1 and Subproblem 1.
struct Evaluation {
  Candidate candidate;
  bool feasible = false;
  std::string reason;                   ///< why not, when not feasible
  Rejection rejection = Rejection::None;  ///< step 1's verdict
  Subproblem1Result result;              ///< ρ_C, the worst vertex, τ and f there
  std::vector<double> values;            ///< φ of every [pose][j][ξ], flattened (NaN: infeasible)
  std::vector<FingerTrack> fingers;      ///< configuration and contacts at B_r and every pose
  bool enveloping() const;
  /// ρ_C (as Python's Evaluation.rho); infinite when not feasible.
  double rho() const { return feasible ? result.rho : lp::kInfinity; }
};

/// \brief What the search proved of one feasible candidate.
struct CandidateValue {
  enum class Kind {
    Exact,       ///< `value` is ρ_C
    LowerBound,  ///< ρ_C ≥ `value`: enough to rule it out
    Infeasible,  ///< a vertex LP of it has no solution (`value` NaN)
    Unknown,     ///< nothing proved before the search stopped (`value` NaN)
  };
  long index = 0;  ///< candidate index
  double value = 0.0;
  Kind kind = Kind::Unknown;
};
const char* to_string(CandidateValue::Kind kind);

/// \brief The search's answer.
struct SearchResult {
  SearchStatus status = SearchStatus::Infeasible;
  std::string reason;  ///< why, when not optimal
  /// ρ of `optimum`; when stopped (or interrupted), of the best candidate solved so far (infinite: none).
  double rho = lp::kInfinity;
  /// When stopped (or interrupted): a proven lower bound on the optimum ρ
  /// (the least bound of the candidates not ruled out, docs/decisions.md,
  /// "Stopping early"); NaN when some candidate has none yet. ρ itself when optimal.
  double lower_bound = std::numeric_limits<double>::quiet_NaN();
  long optimum_index = -1;  ///< in the fixed candidate order (candidates.hpp); when stopped, the best so far (-1: none)
  Evaluation optimum;       ///< the optimal candidate (when stopped, the best so far), evaluated
  /// The SearchOptions::top best candidates, best first (top[0] is the
  /// optimum), each evaluated; fewer when fewer are feasible.
  std::vector<Evaluation> top;
  std::vector<long> top_index;  ///< their candidate indices
  /// With SearchOptions::keep_values: every feasible candidate, in index order.
  std::vector<CandidateValue> values;
  /// With SearchOptions::per_base: per base of the search space, the least
  /// ρ_C of its candidates (NaN where none has a value).
  std::vector<double> base_best;
  SearchStats stats;
};

/// \brief The candidate with the given index in the search space's order.
Candidate candidate_at(const Scenario& scenario, long index);

/// \brief Its worst vertex's τ, f and q̈ made the canonical ones (VertexLp::canonicalize): of the
/// vertex LP's optimal solutions, least Σ|τ_k| (weighted by the torque limits under the ratio objective).
/// evaluate() and solve()'s reported grasps are canonical already.
void canonical_worst(const Scenario& scenario, Evaluation& evaluation);

/// \brief Step 1 and Subproblem 1 of one candidate (any base position).
/// \param[in] threads sweep the poses in parallel on this many threads (0: every core); same result.
Evaluation evaluate(const Scenario& scenario, const Candidate& candidate, int threads = 1);
/// \brief The same, on a team of threads kept by the caller (a planner that
/// evaluates many candidates saves starting threads for each).
Evaluation evaluate(const Scenario& scenario, const Candidate& candidate, Workers& workers);

/// \brief Solve eq. (13) over the scenario's search space.
SearchResult solve(const Scenario& scenario, const SearchOptions& options = {});

/// \brief A spatial scenario solved with its m-sided friction pyramids
/// (m = scenario.cones.sides) inscribed in the cones and circumscribed about
/// them: ρ_in ≥ ρ (the exact cones) ≥ ρ_out. The inscribed optimum is safe
/// for the real cones.
struct BracketResult {
  SearchResult inscribed;      ///< an upper bound on the exact ρ
  SearchResult circumscribed;  ///< a lower bound on the exact ρ
  double upper() const { return inscribed.rho; }
  double lower() const { return circumscribed.rho; }
};
/// \throws std::invalid_argument for a planar scenario (its cones are exact).
BracketResult solve_bracket(const Scenario& scenario, const SearchOptions& options = {});

}  // namespace graspopt
