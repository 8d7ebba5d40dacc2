// graspopt: continuous refinement of the grid optimum (issue 16). The
// branch and bound proves the best grasp over a grid of candidates; this
// moves that grasp off the grid: the base position and each contact point
// along its side become continuous parameters, and NLopt minimises the
// largest vertex value max_v V_v(θ) in epigraph form (min t s.t. V_v(θ) ≤ t)
// with the contact structure held fixed (docs/decisions.md, "Continuous
// refinement").
//
// V_v(θ) is the vertex LP's optimum; its gradient comes from the same LP:
// dV_v/dθ = yᵀ(∂b/∂θ − ∂A/∂θ z*), y the LP's duals and z* its primal, with
// ∂A, ∂b central differences of the LP's matrices (step 1 and the LP
// blocks at θ ± h: no LP is solved for them).
//
// The answer is never the optimiser's number: the refined grasp is
// evaluated again by step 1 at every pose and a full Subproblem 1
// (evaluate()); when that fails or is no better, the grid optimum stands.
//
// Each contact moves in a chart of the surface it lies on: planar, the
// arc length along its polygon side; spatial, two coordinates in the plane
// of its face (the coplanar triangles of Object::surface around it), the
// face's inward normal held. One optimiser for both (docs/decisions.md,
// "Spatial refinement").
#pragma once

#include "graspopt/scenario.hpp"
#include "graspopt/search.hpp"

#include <functional>
#include <string>
#include <vector>

namespace graspopt {

/// Which NLopt algorithm minimises the epigraph problem.
enum class RefineAlgorithm {
  Slsqp,   ///< LD_SLSQP: gradient-based SQP (the default)
  Mma,     ///< LD_MMA: gradient-based, a cross-check
  Cobyla,  ///< LN_COBYLA: derivative-free, a cross-check of the gradients' worth
};
const char* to_string(RefineAlgorithm algorithm);

struct RefineOptions {
  RefineAlgorithm algorithm = RefineAlgorithm::Slsqp;
  /// Half-width (m) of the box the base moves in, per axis, around the grid
  /// optimum's base; negative: one grid step of the search space on that
  /// axis (where the search space has a single value on it: planar, the
  /// axis is fixed; spatial, the finest step of the other axes, and fixed
  /// only when there is none: a one-base scenario).
  double base_box = -1.0;
  /// Spatial only: half-width (rad) of the box the palm's rotation vector
  /// ω moves in (R = exp(ω) R_grid, ω in the hand frame); 0: the
  /// orientation is held (the default, docs/decisions.md).
  double rotation_box = 0.0;
  /// A contact stays this fraction of its side's length (spatial: of its
  /// face's longest edge) away from the side's ends (the face's edges).
  double side_margin = 1e-3;
  int max_evaluations = 200;  ///< value (and gradient) evaluations, all runs together
  /// Further runs from the best point: after an infeasible point (in a
  /// box a quarter as wide) or while a run improves it.
  int restarts = 30;
  double xtol = 1e-9;         ///< stop when a step moves every parameter less (m; N m for t)
  double ftol = 1e-12;        ///< stop when t changes less (N m)
  double difference_step = 1e-6;  ///< h of the matrices' central differences (m)
  /// Asked before every evaluation: false stops the refinement at once, and
  /// the grid optimum stands (reason kRefineInterrupted). None: never stops.
  std::function<bool()> keep_going;
};

/// RefineResult::reason of a refinement that keep_going stopped.
inline constexpr const char* kRefineInterrupted = "interrupted: the grid optimum stands";

/// \brief A grasp off the grid: a base and one contact point per finger.
struct ContinuousGrasp {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< the palm's orientation (spatial)
  std::vector<CandidatePoint> contacts;  ///< per finger, object frame (point, inward normal)
  /// Per finger: the polygon side (vertex k → k+1) it lies on; spatial: the
  /// first (lowest) index of the surface triangles of its face.
  std::vector<int> sides;
  std::vector<double> arc;               ///< planar, per finger: distance from that side's first vertex (m)
};

/// \brief The vertex values (and their gradients) at one parameter point.
struct RefineValue {
  bool feasible = false;
  std::string reason;          ///< why not, when not feasible
  double rho = lp::kInfinity;  ///< max_v V_v
  std::vector<double> values;  ///< V_v of every vertex, (pose, j, ξ) order
  Eigen::MatrixXd gradient;    ///< vertices × parameters (empty when not asked)
  /// Parameters along which neither θ + h nor θ − h keeps step 1, the
  /// structure and every vertex LP feasible (the point is then reported
  /// infeasible): the feasible set is pinned there (Case I's base: its
  /// enveloping finger follows the rotation only with its first joint on the pivot).
  std::vector<int> pinned;
  long lp_solves = 0;
};

/// Throws std::invalid_argument when `grid` is feasible but not this scenario's
/// evaluation of its candidate (evaluate() here gives another ρ, or none): an
/// Evaluation or a SearchResult of another scenario is a caller's mistake, not a reason.
void check_grid_of(const Scenario& scenario, const Evaluation& grid);

/// \brief The continuous problem around one feasible grid grasp: its
/// parameters, bounds and values. Throws std::invalid_argument when a
/// contact does not lie on a side (planar) or a face (spatial) with its normal.
class RefineProblem {
 public:
  RefineProblem(const Scenario& scenario, const Evaluation& grid, const RefineOptions& options = {});

  int parameters() const { return static_cast<int>(params_.size()); }
  /// Parameter names, for messages: "base x", "base y", "finger 1 contact"
  /// (spatial: "base z", "palm rotation x", "finger 1 contact u"/"v").
  std::vector<std::string> names() const;
  const Eigen::VectorXd& start() const { return start_; }  ///< the grid grasp
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  int vertices() const { return vertex_count_; }
  /// Linear constraints C θ ≤ d keeping spatial contacts inside their faces
  /// (beyond the bounds, which are each face's bounding box); none planar.
  void linear_constraints(Eigen::MatrixXd& C, Eigen::VectorXd& d) const;

  ContinuousGrasp grasp_at(const Eigen::VectorXd& theta) const;
  /// The scenario with the one palm of `theta` and candidate i = finger i's contact.
  Scenario scenario_at(const Eigen::VectorXd& theta) const;
  /// The candidate of scenario_at: its base, points 0..F−1.
  Candidate candidate_at(const Eigen::VectorXd& theta) const;
  /// V_v(θ) of every vertex; their gradients when `gradient` (no extra LP).
  /// Not feasible when step 1 fails at a pose, the contact structure differs
  /// from the grid grasp's, or a vertex LP has no solution.
  RefineValue value(const Eigen::VectorXd& theta, bool gradient) const;
  /// Hold parameter k at its start value: it is no parameter any more.
  void fix(int k);

 private:
  enum class Kind { Base, Rotation, Contact };
  struct Parameter {
    Kind kind = Kind::Base;
    int index = 0;       // base or rotation axis; the finger of a contact
    int coordinate = 0;  // a contact's chart coordinate
    int slot = 0;        // in held_
  };
  // A contact's chart: point = origin + Σ_c u_c axes.col(c), normal held.
  struct Chart {
    int index = 0;  // the side, or the face's first triangle
    int dims = 1;   // 1: along a side; 2: in a face's plane
    Eigen::Vector3d origin = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
    Eigen::Matrix<double, 3, 2> axes = Eigen::Matrix<double, 3, 2>::Zero();
    int slot = 0;  // u_0 in held_
    // The face's polygon in chart coordinates: rows a·u ≤ b (spatial).
    Eigen::Matrix<double, Eigen::Dynamic, 2> edge_normals;
    Eigen::VectorXd edge_offsets;
    Eigen::Vector2d box_lo = Eigen::Vector2d::Zero(), box_hi = Eigen::Vector2d::Zero();  // the polygon's (the side's) extent
    double margin = 0.0;
    CandidatePoint at(const Eigen::Vector2d& u) const;
  };
  Chart side_chart(int finger, const CandidatePoint& c, const RefineOptions& options) const;
  Chart face_chart(int finger, const CandidatePoint& c, const RefineOptions& options) const;
  Eigen::VectorXd full(const Eigen::VectorXd& theta) const;  // held_ with theta's parameters in their slots
  Pose palm_at(const Eigen::VectorXd& full) const;
  Eigen::Vector2d coordinates(const Eigen::VectorXd& full, int finger) const;

  Scenario scenario_;
  std::vector<Parameter> params_;
  std::vector<Chart> charts_;  // per finger
  std::vector<Eigen::VectorXi> structure_;  // per finger: enveloping vertex per link at B_r
  Eigen::Matrix3d grid_rotation_ = Eigen::Matrix3d::Identity();
  // Every parameter's value: base (3), rotation vector (3), then each
  // finger's chart coordinates; what is not a parameter is held here.
  Eigen::VectorXd held_;
  Eigen::VectorXd start_, lower_, upper_;
  double step_ = 1e-6;
  int vertex_count_ = 0;
};

/// \brief What a refinement found.
struct RefineResult {
  /// true: `grasp` is the verified refined grasp, its ρ at most the grid's;
  /// false: the grid optimum stands (`reason` says why) and `grasp` is it.
  bool refined = false;
  /// `rho` is evaluate()'s (step 1 at every pose and Subproblem 1), the
  /// refined grasp's or, when it stands, the grid optimum's.
  bool verified = false;
  std::string reason;      ///< why the grid optimum stands, when it does
  std::string stop_reason; ///< how the optimiser ended
  RefineAlgorithm algorithm = RefineAlgorithm::Slsqp;
  double grid_rho = lp::kInfinity;
  double rho = lp::kInfinity;  ///< of the reported grasp
  double improvement = 0.0;    ///< grid_rho − rho (≥ 0)
  ContinuousGrasp grid;        ///< the grid optimum as continuous parameters
  ContinuousGrasp grasp;       ///< the reported grasp
  Evaluation evaluation;       ///< evaluate() of `grasp` on RefineProblem::scenario_at (when refined)
  int evaluations = 0;         ///< value evaluations by the optimiser
  int runs = 0;                ///< optimiser runs (1 + restarts used)
  int infeasible_evaluations = 0;  ///< of those, at points step 1 or the structure rule refused
  std::vector<std::string> infeasible_reasons;  ///< the distinct reasons
  std::vector<std::string> fixed;  ///< parameters held at the grid value (RefineValue::pinned at the start)
  double seconds = 0.0;
};

/// \brief Refine a feasible grid grasp (normally the search's optimum).
/// Never throws for a grasp it cannot refine: `reason` says why.
RefineResult refine(const Scenario& scenario, const Evaluation& grid, const RefineOptions& options = {});
/// \brief Refine the search's optimum.
RefineResult refine(const Scenario& scenario, const SearchResult& result, const RefineOptions& options = {});

}  // namespace graspopt
