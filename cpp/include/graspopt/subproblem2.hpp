// graspopt: Subproblem 2 of the paper (§4): for one candidate grasp at one
// object pose and one pair of vertices (a required acceleration r̈_d and a
// required wrench w_d with its gravity g̃), the least φ = max_k |τ_k| subject
// to eq. (8)-(10) in the stationary state (h_B = h_r = 0).
//
// Held in the equivalent form without M_r⁻¹ (architecture.md): with
// q̈ = M_r⁻¹ (τ − Jᵀ f − g_r), eq. (8) is J q̈ = Gᵀ r̈_d and
// τ = M_r q̈ + g_r + Jᵀ f; the map (τ, f) ↔ (q̈, f) is one to one, so both
// forms have the same φ and the same feasibility (tests/test_subproblem2.py
// checks it against the paper's form solved by HiGHS). The LP is
//   min φ  over q̈ (free), λ ≥ 0 (f = E λ, E the cone generators), φ ≥ 0
//   J q̈ = Gᵀ r̈_d,   G E λ = M_B r̈_d + w_d,
//   ±(M_r q̈ + Jᵀ E λ) − φ ≤ ∓ g_r.
// With per-joint torque limits (the objective max_k |τ_k| / τ_max,k) the
// last rows read ±(…)_k − τ_max,k φ ≤ ∓ g_r,k: only φ's column changes.
// Only the right-hand side depends on the vertex, so all vertex LPs of one
// (candidate, pose) share one matrix and warm-start from each other. A
// finger whose J_i has full column rank (a fingertip-only planar finger, or
// an enveloping one) has q̈_i fixed by J_i q̈_i = G_iᵀ r̈_d: it is solved
// beforehand (incompatible: kinematically incompatible, exactly as the LP
// would find) and leaves the LP, which is then smaller.
#pragma once

#include "graspopt/contact.hpp"
#include "graspopt/finger.hpp"
#include "graspopt/lp.hpp"
#include "graspopt/object.hpp"

#include <vector>

namespace graspopt {

/// \brief One finger in one configuration: what Subproblem 2 needs of it.
struct FingerState {
  Eigen::VectorXd q;              ///< joint angles
  Eigen::MatrixXd inertia;        ///< M_r,i (M_i × M_i)
  Eigen::MatrixXd gravity_basis;  ///< g_r,i = B_i g̃ (M_i × 3)
  std::vector<Contact> contacts;  ///< this finger's contacts, fingertip first
  Eigen::MatrixXd jacobian;       ///< J_i (L_i d × M_i)
};

/// \brief The mechanics of `finger` at q with `contacts` (hand frame).
FingerState finger_state(Space space, const Finger& finger, FingerWorkspace& ws, const Pose& base,
                         const Eigen::VectorXd& q, const std::vector<Contact>& contacts);

/// \brief One actuator driving two joints of a grasp (a FingerCoupling,
/// joints numbered over the whole grasp, fingers in order): the LP bounds its
/// torque τ_leader + multiplier · τ_follower (virtual work) in place of the
/// two joints' own, and ties q̈_follower = multiplier · q̈_leader.
struct SharedActuator {
  int leader = -1, follower = -1;
  double multiplier = 1.0;
};
/// The couplings across fingers of a hand as SharedActuators of a grasp by all of `fingers`, in order.
std::vector<SharedActuator> shared_actuators(const std::vector<Finger>& fingers,
                                             const std::vector<FingerCoupling>& couplings);

/// \brief A grasp at one pose: the matrices of eq. (8)-(9).
struct GraspInstance {
  Space space = Space::Planar;
  std::vector<int> joints;          ///< M_i per finger
  std::vector<Contact> contacts;    ///< grouped by finger, in finger order
  Eigen::Vector3d object_origin = Eigen::Vector3d::Zero();
  Eigen::MatrixXd G;                ///< D × L d
  Eigen::MatrixXd J;                ///< L d × M, block diagonal
  Eigen::MatrixXd inertia;          ///< M_r, M × M, block diagonal
  Eigen::MatrixXd gravity_basis;    ///< g_r = B g̃, M × 3
  Eigen::MatrixXd object_inertia;   ///< M_B, D × D
  /// τ_max per joint (M) for the objective max_k |τ_k| / τ_max,k; empty: max_k |τ_k|.
  Eigen::VectorXd torque_limits;
  std::vector<SharedActuator> shared;  ///< actuators that drive two joints (none: one per joint)
  int total_joints() const { return static_cast<int>(inertia.rows()); }
};

/// \brief Assemble the grasp of `fingers` (their states, in finger order)
/// holding `object` at `object_pose`. Contact finger indices are set to the
/// position in `fingers`.
GraspInstance assemble_grasp(Space space, const std::vector<const FingerState*>& fingers, const Object& object,
                             const Pose& object_pose);

/// The most sides a friction pyramid may have: each side is a column of every
/// vertex LP per finger, and 1024 sides already approximate the cone to 5e-6.
inline constexpr int kMaxConeSides = 1024;

/// \brief How spatial friction cones are linearised (planar cones are exact).
struct ConeModel {
  int sides = 8;
  ConeApproximation approximation = ConeApproximation::Inscribed;
};

/// \brief What one finger contributes to the vertex LP of its grasp at one
/// pose, computed once per (finger track, pose) and copied into every LP
/// that uses it: the LP then needs no decomposition and no allocation.
/// The matrices are packed in one buffer (one allocation, one copy: a
/// search keeps thousands of these) and read through views.
class FingerLpBlocks {
 public:
  using View = Eigen::Map<const Eigen::MatrixXd>;
  enum Block {
    Inertia,              ///< M_r,i (M_i × M_i)
    GravityBasis,         ///< B_i (M_i × 3)
    Jacobian,             ///< J_i (L_i d × M_i)
    GraspTranspose,       ///< G_iᵀ (L_i d × D), about the object's origin at the pose
    Generators,           ///< E_i (L_i d × K_i), block diagonal over its contacts
    JacobianTGenerators,  ///< J_iᵀ E_i (M_i × K_i): the torque of λ
    GraspGenerators,      ///< G_i E_i (D × K_i): the wrench of λ
    PseudoInverse,        ///< J_i⁺ (M_i × L_i d), when determined (else 0 × 0)
    Residual,             ///< I − J_i J_i⁺, when determined and L_i d > M_i (else 0 × 0)
    kBlocks
  };
  FingerLpBlocks() = default;
  /// Zeroed storage for a finger of M_i = `joints`, L_i d = `rows`, K_i =
  /// `generators`, in a space of wrench dimension D = `wrench`, filled
  /// through block(). `determined`: J_i has full column rank, so q̈_i =
  /// J_i⁺ G_iᵀ r̈_d is fixed by the acceleration (when compatible) and leaves
  /// the LP; only then are J_i⁺ and (when L_i d > M_i) the residual stored.
  FingerLpBlocks(int joints, int rows, int generators, int wrench, bool determined);

  View operator[](Block b) const { return View(data_.data() + offset_[b], rows_[b], cols_[b]); }
  Eigen::Map<Eigen::MatrixXd> block(Block b) {
    return Eigen::Map<Eigen::MatrixXd>(data_.data() + offset_[b], rows_[b], cols_[b]);
  }
  int joints() const { return rows_[Inertia]; }                 ///< M_i
  int rows() const { return rows_[Jacobian]; }                  ///< L_i d
  int generator_count() const { return cols_[Generators]; }     ///< K_i
  bool determined() const { return determined_; }
  bool empty() const { return data_.size() == 0; }

 private:
  Eigen::VectorXd data_;
  int offset_[kBlocks] = {}, rows_[kBlocks] = {}, cols_[kBlocks] = {};
  bool determined_ = false;
};

/// \brief The LP blocks of one finger: its mechanics (M_r,i, B_i, J_i), its
/// columns G_i of the grasp matrix and its contacts (for the friction cones).
FingerLpBlocks finger_lp_blocks(Space space, const Eigen::MatrixXd& inertia, const Eigen::MatrixXd& gravity_basis,
                                const Eigen::MatrixXd& jacobian, const Eigen::MatrixXd& grasp,
                                const std::vector<Contact>& contacts, const ConeModel& cones);
/// The same from a FingerState, G_i taken about the object's origin at the pose.
FingerLpBlocks finger_lp_blocks(Space space, const FingerState& finger, const Eigen::Vector3d& object_origin,
                                const ConeModel& cones);

enum class VertexStatus {
  Optimal,
  KinematicallyIncompatible,  ///< no q̈ with J q̈ = Gᵀ r̈_d: the fingers cannot follow the acceleration
  NoEquilibrium,              ///< no forces in the friction cones give M_B r̈_d + w_d
  CutOff,                     ///< φ proved larger than the cut-off; phi is a lower bound
};
const char* to_string(VertexStatus status);

/// \brief Subproblem 2's answer at one vertex.
struct VertexResult {
  VertexStatus status = VertexStatus::NoEquilibrium;
  double phi = lp::kInfinity;  ///< max_k |τ_k| (N m)
  Eigen::VectorXd tau;         ///< joint torques, fingers in order (Optimal only)
  Eigen::VectorXd force;       ///< contact forces f (L d), hand frame (Optimal only)
  Eigen::VectorXd qdd;         ///< joint accelerations q̈ (Optimal only)
  int iterations = 0;          ///< simplex pivots
  bool feasible() const { return status == VertexStatus::Optimal || status == VertexStatus::CutOff; }
};

/// What a vertex solve reports: everything, or only status and φ (the
/// search's case: it saves forming τ, f and q̈).
enum class VertexOutput { Full, ValueOnly };

/// \brief The LP of one grasp instance, built once; per-thread.
class VertexLp {
 public:
  VertexLp() = default;
  /// Build the constraint matrix of `instance` (keeps a copy of what it needs).
  void prepare(const GraspInstance& instance, const ConeModel& cones = {});
  /// \brief Build it from its fingers' blocks (in finger order; copied into
  /// storage kept from the last prepare, so a search reuses it) and M_B.
  /// \param[in] torque_limits τ_max per joint (all fingers, in order) to
  ///   minimise max_k |τ_k| / τ_max,k; empty (the default): max_k |τ_k|.
  /// \param[in] shared actuators that drive two joints: their torque bounded (with the leader's
  ///   limit) in place of the two joints' own.
  void prepare(Space space, const std::vector<const FingerLpBlocks*>& fingers, const Eigen::MatrixXd& object_inertia,
               const Eigen::VectorXd& torque_limits = Eigen::VectorXd(),
               const std::vector<SharedActuator>& shared = {});
  /// \brief Solve at one vertex. Warm-starts from the previous solve.
  /// \param[in] acceleration r̈_d (D)
  /// \param[in] wrench w_d (D)
  /// \param[in] gravity g̃ acting on the fingers (d or 3 components, hand frame)
  /// \param[in] cutoff stop as soon as φ is proved above it
  /// \param[in] output whether τ, f and q̈ are formed (Optimal only)
  VertexResult solve(const Eigen::VectorXd& acceleration, const Eigen::VectorXd& wrench,
                     const Eigen::VectorXd& gravity, double cutoff = lp::kInfinity,
                     VertexOutput output = VertexOutput::Full);
  /// \brief τ, f and q̈ of the last solve, when it was Optimal: the numbers
  /// VertexOutput::Full forms, formed later (a sweep solves value-only and
  /// forms them only where φ is a new maximum).
  void complete(VertexResult& r) const;
  /// \brief Of the last solve's optimal solutions (φ = r.phi), the one whose
  /// torques are least in Σ_k |τ_k| / τ_max,k (Σ |τ_k| without limits): a
  /// second LP, so that the torques reported are the same whichever optimal
  /// vertex a solver lands on (docs/decisions.md, "Canonical torques"). r's
  /// τ, f and q̈ become that solution's; r is left as it was if the second LP
  /// does not end optimal. The last solve must have been Optimal.
  void canonicalize(VertexResult& r);
  bool prepared() const { return prepared_; }
  const lp::Problem& problem() const { return problem_; }

  // For sensitivities (refine.hpp): the LP of a vertex without solving it,
  // and the primal and dual solution of the last Optimal solve.
  /// \brief Put vertex (r̈_d, w_d, g̃)'s right-hand side into problem(),
  /// solving nothing. Returns KinematicallyIncompatible when a determined
  /// finger cannot follow r̈_d (problem() is then incomplete), else Optimal.
  VertexStatus load_rhs(const Eigen::VectorXd& acceleration, const Eigen::VectorXd& wrench,
                        const Eigen::VectorXd& gravity);
  /// Have each later solve also keep the LP's duals (last_duals()).
  void keep_duals(bool on) { keep_duals_ = on; }
  /// z* of the last solve's LP (problem()'s variables), valid when it was Optimal.
  const Eigen::VectorXd& last_solution() const { return x_; }
  /// y of the last Optimal solve with keep_duals (rows of A_eq, then A_ub).
  const Eigen::VectorXd& last_duals() const { return duals_; }

 private:
  void form_output(VertexResult& r) const;  // τ, f, q̈ from x_ and this solve's scratch
  VertexStatus load_shared_rhs();           // load_rhs's part for the shared actuators
  // Where finger i's pieces sit: its joints and rows in the full q̈ and
  // J q̈ = Gᵀ r̈_d, its λ among the generators, and (when not determined)
  // its q̈ columns and rows in the LP.
  struct Place {
    int joint = 0, row = 0, generator = 0, free_joint = -1, free_row = -1;
  };
  bool prepared_ = false;
  bool matrix_solved_ = false;  // the LP workspace already holds this matrix
  Space space_ = Space::Planar;
  int joints_ = 0, rows_kin_ = 0, wrench_ = 0, generators_ = 0;
  int free_joints_ = 0, free_rows_ = 0;  // the q̈ and rows the LP keeps
  int finger_count_ = 0;                 // fingers_ may hold more, kept for their storage
  std::vector<FingerLpBlocks> fingers_;
  std::vector<Place> place_;
  std::vector<SharedActuator> shared_;
  std::vector<int> tie_rows_;  // per shared actuator: its q̈ row in A_eq, or −1 when both joints are determined
  Eigen::MatrixXd object_inertia_;  // M_B
  // Scratch of one solve.
  Eigen::VectorXd kinematic_, gravity_torque_, qdd_, held_;
  Eigen::VectorXd x_;             // the last solve's LP solution
  bool last_optimal_ = false;     // the last solve was Optimal (x_ is its solution)
  bool keep_duals_ = false;
  Eigen::VectorXd duals_;         // the last solve's duals, with keep_duals_
  // The whole J, decomposed only to name why an LP is infeasible.
  Eigen::MatrixXd J_;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> J_cod_;
  bool J_decomposed_ = false;
  lp::Problem problem_;
  lp::Workspace workspace_;
};

/// \brief Convenience: Subproblem 2 of `instance` at one vertex, cold.
VertexResult solve_vertex(const GraspInstance& instance, const Eigen::VectorXd& acceleration,
                          const Eigen::VectorXd& wrench, const Eigen::VectorXd& gravity, const ConeModel& cones = {},
                          double cutoff = lp::kInfinity);

}  // namespace graspopt
