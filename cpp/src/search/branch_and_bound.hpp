// graspopt internals: the paper's branch and bound (§4.1, steps 2-7), its
// open choices made to solve few LPs (docs/decisions.md, "The branch and
// bound"): steps 2-4 become one probe of every candidate at a likely worst
// vertex x₀; steps 5-7 become best-first refinement: the candidate with the
// least lower bound ρ̂_C gets its next vertex solved, until its bound passes
// the next candidate's, or until it is solved at 1/kEvaluateAt of its
// vertices: then the rest are swept in full (as evaluate() does), and its
// value is known.
#pragma once

#include "lp_block_cache.hpp"
#include "refinement_helper.hpp"
#include "search_context.hpp"

#include <atomic>
#include <cstddef>
#include <utility>
#include <vector>

namespace graspopt {
namespace detail {

class BranchAndBound {
 public:
  explicit BranchAndBound(SearchContext& context);
  MethodResult run();

 private:
  // What the search knows of one vertex of one candidate.
  enum : char { kUnsolved = 0, kExact = 1, kBounded = 2 };  // kBounded: only "above the cut-off"

  // What the branch and bound knows of one feasible candidate.
  struct Node {
    double lower = -lp::kInfinity;  // ρ̂_C: the largest vertex value solved so far
    double rho = lp::kInfinity;     // ρ_C once fully solved
    bool solved = false;
    bool alive = true;
    bool infeasible = false;  // a vertex LP of it has no solution
    // Once it is refined, per vertex slot: kUnsolved, kExact or kBounded;
    // the slots the cut-off left inexact; how many are exact; its worst
    // vertex so far; and every (slot, φ) solved.
    std::vector<char> done;
    std::vector<size_t> bounded;
    long solved_count = 0;
    size_t worst_slot = 0;
    std::vector<std::pair<size_t, double>> solved_values;
  };

  // Within a stay a vertex once solved stays solved, so next_vertex's scans
  // resume where they last stopped (a long stay would rescan otherwise).
  struct StayScans {
    size_t cursor = 0;                             // in `order_`
    size_t swept_worst = static_cast<size_t>(-1);  // a worst vertex whose (j, ξ) is solved at every pose
    std::vector<size_t> pose_next;                 // per pose: no unsolved slot before this one
  };

  void drop(Node& n, bool infeasible);
  size_t slot_of(const VertexRef& v) const;
  bool find_seed();
  void order_from_seed();
  void probe();
  void refine();
  /// One stay of candidate c at the top of the heap (steps 5-6), below `stop`.
  void stay(size_t c, double stop);
  size_t next_vertex(size_t c, long& order_pos);
  void reorder_by_leader(size_t c);
  void publish_head();
  void start_helper();
  void evaluate_in_full(size_t c);
  void settle_pending();
  double incumbent_for(double value);
  bool heap_worse(size_t a, size_t b) const;

  SearchContext& ctx_;
  const Scenario& s_;
  const double eps_;
  std::vector<Node> nodes_;
  std::vector<VertexRef> all_;       // every vertex of W_cB over S_B, in (pose, j, ξ) order
  std::vector<size_t> slot_offset_;  // first slot of each pose
  std::vector<size_t> order_;        // the order in which a candidate's vertices are tried
  VertexRef seed_;
  bool seeded_ = false;
  size_t x0_ = 0;  // the probe's vertex slot
  std::vector<size_t> heap_;
  std::vector<size_t> queue_;  // the candidates in the order of their probe values
  long leader_count_ = 0;
  StayScans scans_;
  // A candidate to evaluate in full waits until a step of the refinement
  // needs its value (settle_pending).
  long pending_ = -1;
  double pending_lower_ = 0.0;
  std::map<long, Evaluation> evaluations_;
  // The helper, then what runs it: the Background is stopped before the
  // helper goes.
  RefinementHelper helper_;
  Background beside_;
};

}  // namespace detail
}  // namespace graspopt
