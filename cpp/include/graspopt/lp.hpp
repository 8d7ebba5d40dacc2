// graspopt: a dense simplex for the small LPs of Subproblem 2.
//
// Model/Data split (as in Pinocchio): `lp::Problem` describes an LP and is
// never changed by a solve; `lp::Workspace` holds the tableau and the last
// basis, so that a second solve of a problem with the same matrix and a new
// right-hand side starts where the last one ended (warm start).
#pragma once

#include <Eigen/Dense>

#include <limits>
#include <string>
#include <vector>

namespace graspopt {
namespace lp {

/// Infinite bound or cut-off.
constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// \brief min cᵀx  s.t.  A_eq x = b_eq,  A_ub x ≤ b_ub,  lower ≤ x ≤ upper.
/// Bounds may be ±kInfinity (free, one-sided or boxed variables).
struct Problem {
  Eigen::VectorXd c;
  Eigen::MatrixXd A_eq;
  Eigen::VectorXd b_eq;
  Eigen::MatrixXd A_ub;
  Eigen::VectorXd b_ub;
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;

  int variables() const { return static_cast<int>(c.size()); }
};

enum class Status {
  Optimal,
  Infeasible,
  Unbounded,
  CutOff,          ///< proved: the optimum exceeds Options::cutoff
  IterationLimit,  ///< gave up (should not happen on well-posed problems)
  /// the basis reached fails the final check even after a refactor: too
  /// ill-conditioned to certify a verdict (should not happen on well-posed problems)
  NumericalFailure,
};

const char* to_string(Status status);

/// \brief Options of one solve.
struct Options {
  /// Stop with Status::CutOff as soon as the optimum is proved to exceed it.
  double cutoff = kInfinity;
  /// Start from the basis stored in the workspace, when it fits the problem.
  bool warm_start = true;
  int max_iterations = 5000;
  /// The caller's promise that c, the matrices and the bounds are those of
  /// the last solve on this workspace and only b_eq, b_ub changed: the
  /// matrix is then neither checked nor compared again.
  bool rhs_only = false;
  /// Also return the duals (Solution::duals) when Optimal.
  bool duals = false;
};

/// \brief A basis, opaque to callers: enough to warm-start a solve.
struct Basis {
  std::vector<int> basic;        ///< column index of the basic variable in each row
  std::vector<signed char> at;   ///< per column: 0 basic, -1 at lower, +1 at upper, 2 free nonbasic at 0
  int rows = 0;
  int columns = 0;
  bool empty() const { return basic.empty(); }
};

/// \brief What a solve found.
struct Solution {
  Status status = Status::Infeasible;
  double objective = kInfinity;  ///< cᵀx when Optimal; a proven lower bound when CutOff
  Eigen::VectorXd x;             ///< primal solution when Optimal
  /// With Options::duals, when Optimal: y = B⁻ᵀ c_B, the rows of A_eq then
  /// those of A_ub, in the problem's own (unscaled) units; y_i = ∂objective
  /// / ∂b_i, so a change of the data moves the optimum by yᵀ(db − dA x).
  Eigen::VectorXd duals;
  int iterations = 0;            ///< simplex pivots in this solve
  bool warm_started = false;     ///< this solve started from the workspace's basis
};

/// \brief Per-thread scratch memory of the solver and the last optimal basis.
/// Keep one per thread; a workspace must not be shared between threads.
class Workspace {
 public:
  Workspace();
  ~Workspace();
  Workspace(Workspace&&) noexcept;
  Workspace& operator=(Workspace&&) noexcept;
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  /// The basis of the last optimal solve (empty if none).
  const Basis& basis() const;
  /// Forget the stored basis: the next solve starts cold.
  void clear();


 private:
  struct Impl;
  friend Solution solve(const Problem&, Workspace&, const Options&);
  Impl* impl_;
};

/// \brief Solve `problem`. Never throws on infeasible or unbounded problems;
/// throws std::invalid_argument when the sizes do not agree or a number is NaN.
/// \param[in] problem the LP.
/// \param[in,out] workspace scratch memory; holds the basis for warm starts.
/// \param[in] options cut-off and warm-start switch.
/// \return status, objective, x and the pivot count.
Solution solve(const Problem& problem, Workspace& workspace, const Options& options = {});

/// \brief Convenience: solve with a fresh workspace (cold start).
Solution solve(const Problem& problem, const Options& options = {});

}  // namespace lp
}  // namespace graspopt
