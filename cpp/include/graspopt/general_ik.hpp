// graspopt: inverse kinematics of any finger (any number of revolute joints,
// planar or spatial): a point fixed in the tip link onto a target, within the
// joint limits. Numerical (NLopt SLSQP on ½‖p(q) − target‖² with KDL's point
// Jacobian) from fixed deterministic starts; docs/decisions.md, "Hands from
// URDF, and inverse kinematics", gives every choice and the measurements.
#pragma once

#include "graspopt/detail/step1_storage.hpp"
#include "graspopt/inverse_kinematics.hpp"

#include <memory>
#include <optional>
#include <string>

namespace graspopt {

/// The local solver under the starts. Slsqp is graspopt's choice; Lma (KDL's
/// ChainIkSolverPos_LMA, limits enforced by clamping and re-solving) is kept
/// to measure against (bench/bench_hands.py) and has no second phase.
enum class IkSolver { Slsqp, Lma };
const char* to_string(IkSolver solver);

struct IkOptions {
  IkSolver solver = IkSolver::Slsqp;
  int starts = 8;             ///< the limits' midpoint, then a Halton sequence over the limits: all run
  int more_starts = 56;       ///< when none of those converges: the sequence goes on, up to the first that does
  double tolerance = 1e-10;   ///< m: converged when ‖p(q) − target‖ ≤ this
  int max_evaluations = 400;  ///< per start and phase
};

/// \brief What the general inverse kinematics found. Not an error when it fails.
struct GeneralIkResult {
  IkStatus status = IkStatus::NoConvergence;
  Eigen::VectorXd q;     ///< within limits (Ok only)
  double error = 0.0;    ///< ‖p(q) − target‖ of the answer (Ok), or the least any start reached (m)
  int start = -1;        ///< the start the answer came from (Ok only; -1: the rest posture, already on the target)
  /// OutsideLimits: of the solutions found without limits (each joint wrapped
  /// by 2π nearest its limits' middle), the one least outside them: its
  /// angles, the joint furthest outside, and by how much (rad, > 0).
  Eigen::VectorXd outside_q;
  int outside_joint = -1;
  double outside_by = 0.0;
  std::string reason;    ///< why, when not Ok
};

/// \brief The general solver for one finger. Immutable: `solve` may be
/// called from several threads at once (each call makes its own KDL solvers).
class GeneralIk {
 public:
  /// \throws std::invalid_argument if options are out of range.
  explicit GeneralIk(const Finger& finger, IkOptions options = {});
  ~GeneralIk();
  GeneralIk(const GeneralIk&);
  GeneralIk& operator=(const GeneralIk&);
  GeneralIk(GeneralIk&&) noexcept;
  GeneralIk& operator=(GeneralIk&&) noexcept;

  /// \brief Joint angles that put `point` (tip-link frame) at `target` (hand
  /// frame of a base at `base`). For a planar finger the target must lie in
  /// its plane (within 1e-9 m) and only x, y are solved for.
  /// \param[in] q_rest the rest posture of the redundancy rule; default the
  ///   limits' midpoint (0 for an unbounded joint).
  GeneralIkResult solve(const Pose& base, const Eigen::Vector3d& point, const Eigen::Vector3d& target,
                        const std::optional<Eigen::VectorXd>& q_rest = std::nullopt) const;
  /// The same for a target already in the finger's frame, `finger_frame(base)` · target.
  GeneralIkResult solve_local(const Eigen::Vector3d& point, const Eigen::Vector3d& target,
                              const std::optional<Eigen::VectorXd>& q_rest = std::nullopt) const;
  /// Hand frame → the frame of the finger's chain base, for a base at `base`.
  Pose finger_frame(const Pose& base) const;
  /// Joints beyond the constrained coordinates (3, or 2 for a planar finger); 0 or less: not redundant.
  int redundancy() const;
  const IkOptions& options() const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

/// \brief One call of GeneralIk (makes the solver each time).
GeneralIkResult inverse_kinematics(const Finger& finger, const Pose& base, const Eigen::Vector3d& point,
                                   const Eigen::Vector3d& target,
                                   const std::optional<Eigen::VectorXd>& q_rest = std::nullopt,
                                   const IkOptions& options = {});

/// \brief Step 1's inverse kinematics of the fingertip of a planar finger:
/// the closed form for two links, the general solver (fingertip = the tip
/// frame's origin) for one, three or more.
class PlanarFingerIk {
 public:
  using StepQ = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, detail::kMaxStepLinks, 1>;
  /// \throws std::invalid_argument if the finger is not planar.
  explicit PlanarFingerIk(const Finger& finger);
  Pose finger_frame(const Pose& base) const { return (base * mount_).inverse(); }
  /// For a target in the finger's frame; `q` set when Ok.
  IkStatus solve_local(const Eigen::Vector3d& target, StepQ& q) const;

 private:
  Pose mount_;
  std::optional<PlanarTwoLinkIk> two_link_;
  std::optional<GeneralIk> general_;
};

}  // namespace graspopt
