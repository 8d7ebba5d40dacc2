// graspopt: Subproblem 1 of the paper (§4): one candidate's value, the
// largest Subproblem 2 over every pose × RAS vertex × REFS vertex. The worst
// case over a polytope is at a vertex because Subproblem 2's value is convex
// in its right-hand side.
#pragma once

#include "graspopt/step1.hpp"
#include "graspopt/parallel.hpp"
#include "graspopt/scenario.hpp"
#include "graspopt/subproblem2.hpp"

#include <vector>

namespace graspopt {

/// \brief One vertex of the combined set W_cB at one pose: x_{Ijξ}.
struct VertexRef {
  int pose = 0;
  int acceleration = 0;  ///< j: RAS vertex
  int wrench = 0;        ///< ξ: REFS vertex
  bool operator==(const VertexRef& o) const {
    return pose == o.pose && acceleration == o.acceleration && wrench == o.wrench;
  }
};

/// \brief Subproblem 2 of a candidate at one vertex, on the LP of its pose.
/// `lp` must have been prepared for that pose (Subproblem1Workspace::at).
VertexResult solve_at(const Scenario& scenario, VertexLp& lp, const VertexRef& vertex, double cutoff = lp::kInfinity,
                      VertexOutput output = VertexOutput::Full);

enum class Subproblem1Status { Optimal, Infeasible, CutOff };

/// \brief Subproblem 1's answer.
struct Subproblem1Result {
  Subproblem1Status status = Subproblem1Status::Infeasible;
  double rho = lp::kInfinity;   ///< max over vertices (a lower bound when CutOff)
  VertexRef worst;              ///< where rho is attained (where it failed when Infeasible)
  VertexStatus failure = VertexStatus::Optimal;  ///< why the vertex `worst` failed
  VertexResult at_worst;        ///< τ, f there
  long lp_solves = 0;
};

/// \brief Per-thread scratch of Subproblem 1: one vertex LP per pose, each
/// built once per candidate and warm-started across that pose's vertices.
/// It serves one scenario, unchanged while it is in use.
class Subproblem1Workspace {
 public:
  /// Start a new candidate: every pose's LP must be built again.
  void begin(const Scenario& scenario, const std::vector<const FingerTrack*>& fingers);
  /// The LP of pose `pose` for the current candidate, built on first use
  /// from its fingers' LP blocks (Step1::add_mechanics or add_lp_blocks_at
  /// must have run there).
  VertexLp& at(int pose);

 private:
  const Scenario* scenario_ = nullptr;
  const std::vector<const FingerTrack*>* fingers_ = nullptr;
  std::vector<VertexLp> lps_;
  std::vector<char> built_;
  std::vector<Eigen::MatrixXd> object_inertia_;  // M_B of the scenario at each pose (hand frame)
  Eigen::VectorXd torque_limits_;             // the objective's τ_max per joint (empty: max_k |τ_k|)
  std::vector<SharedActuator> shared_;        // the hand's actuators that drive two joints
  const Scenario* prepared_for_ = nullptr;     // the scenario both belong to
  std::vector<const FingerLpBlocks*> blocks_;  // scratch of at()
};

/// \brief Subproblem 1 of a candidate given its fingers' tracks.
/// \param[in] cutoff stop as soon as one vertex is proved above it (status CutOff).
/// \param[out] values when given, filled with φ of every [pose][j][ξ]
///   flattened (NaN where infeasible or not solved).
/// `worst` is the first vertex in (pose, j, ξ) order that attains the value.
/// \param[in] threads sweep the poses on this many threads (same result).
Subproblem1Result solve_subproblem1(const Scenario& scenario, const std::vector<const FingerTrack*>& fingers,
                                    Subproblem1Workspace& ws, double cutoff = lp::kInfinity,
                                    std::vector<double>* values = nullptr, int threads = 1);
/// \brief The same, the poses swept on a team of threads kept by the caller.
Subproblem1Result solve_subproblem1(const Scenario& scenario, const std::vector<const FingerTrack*>& fingers,
                                    Subproblem1Workspace& ws, double cutoff, std::vector<double>* values,
                                    Workers& workers);

/// Number of vertices of W_cB at a pose: l_a · l_e.
int vertices_at(const Scenario& scenario, int pose);
/// Where each pose's vertices start when every vertex over S_B is listed in
/// (pose, j, ξ) order (poses + 1 entries; the last is the total).
std::vector<size_t> vertex_offsets(const Scenario& scenario);

}  // namespace graspopt
