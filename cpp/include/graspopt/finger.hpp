// graspopt: a finger is a serial chain of revolute and prismatic joints on
// the hand base, held as an Orocos KDL chain, some of them possibly coupled
// to others of the chain (URDF <mimic>): the finger's variables are its
// independent joints, q_full = C q + c0 (docs/decisions.md, "Prismatic and
// coupled joints"). Kinematics, point Jacobians, joint-space
// inertia and gravity torques of any chain (any number of links, planar or
// spatial) come from KDL's solvers.
//
// Model/Data split: `Finger` is an immutable description that owns its KDL
// chain (shared, so copies are cheap); `FingerWorkspace` owns a copy of the
// chain and the KDL solvers on it (solvers never outlive their chain), and
// must not be shared between threads.
#pragma once

#include "graspopt/types.hpp"

#include <Eigen/Dense>

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace KDL {
class Chain;
}

namespace graspopt {

/// What a joint moves: an angle (rad; its torque in N m) or a length (m; its "torque" a force in N).
enum class JointKind { Revolute, Prismatic };
/// "revolute" or "prismatic".
const char* to_string(JointKind kind);

/// \brief How one joint of a chain moves: on its own (leader −1), or as
/// q = multiplier · q_leader + offset, leader a segment index of an
/// independent joint of the same chain (URDF <mimic>).
struct JointCoupling {
  int leader = -1;
  double multiplier = 1.0;
  double offset = 0.0;
};

/// \brief A joint of one finger driven by a joint of another finger: a URDF
/// <mimic> across fingers, as a parallel-jaw gripper's two jaws on one
/// actuator (docs/decisions.md, "Prismatic and coupled joints"). Joints are
/// indices into each finger's independent joints (its variables):
/// q_follower = multiplier · q_leader + offset. Step 1 keeps only candidates
/// whose fingers satisfy it; the vertex LP bounds the actuator's torque
/// τ_leader + multiplier · τ_follower (virtual work) in place of the two.
struct FingerCoupling {
  int follower_finger = -1, follower_joint = -1;
  int leader_finger = -1, leader_joint = -1;
  double multiplier = 1.0;
  double offset = 0.0;
};
/// How far (joint units: rad or m) step 1 lets a follower's joint be from multiplier · q_leader + offset.
inline constexpr double kCouplingTolerance = 1e-6;

/// \brief One link of a finger and the revolute joint at its start.
/// Vectors are in the link frame: the frame of the link's parent end,
/// rotated by the joint angle about `axis`.
struct Link {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< joint axis (unit after construction)
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();    ///< from the joint to the link's end
  double mass = 0.0;                                ///< kg, > 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();    ///< centre of mass, from the joint
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the centre of mass
  double lower = -3.141592653589793;                ///< joint limit (rad)
  double upper = 3.141592653589793;                 ///< joint limit (rad), >= lower
  double radius = 0.0;  ///< link geometry: a capsule of this radius around joint→tip (0: a segment)
  /// τ_max of the joint (N m), > 0; +inf: none (Finger::effort_limits).
  double torque_limit = std::numeric_limits<double>::infinity();
};

/// \brief A uniform thin rod of `length` along the link's x axis, rotating
/// about z: the links of the paper's planar fingers.
Link rod_link(double length, double mass, double lower, double upper);

/// \brief A finger: links from the base outwards, mounted on the hand base.
class Finger {
 public:
  /// \param[in] links at least one; lengths and masses positive, limits ordered.
  /// \param[in] mount placement of the first joint relative to the hand base.
  /// \throws std::invalid_argument naming the link and field that is wrong.
  explicit Finger(std::vector<Link> links, const Pose& mount = Pose::Identity(), std::string name = "");
  /// \brief A finger from a ready KDL chain (e.g. a URDF's, see urdf_hand.hpp):
  /// one revolute or prismatic joint per segment, each at its segment's origin; segment k's
  /// inertia in its tip frame (KDL's convention). `links()` is then empty.
  /// \param[in] lower, upper joint limits (rad or m), one per segment; ±inf for an unbounded
  ///   revolute joint (a prismatic joint needs both finite).
  /// \param[in] effort_limits τ_max per segment (N m, or N), > 0; +inf where there is none; empty: none at all.
  /// \param[in] couplings one per segment (empty: all independent); a coupled joint's limits
  ///   become limits on its leader (intersected), the leader's effort limit is the actuator's.
  /// \throws std::invalid_argument naming the joint and what is wrong.
  Finger(const KDL::Chain& chain, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
         const Eigen::VectorXd& effort_limits, const Pose& mount = Pose::Identity(), std::string name = "",
         const std::vector<JointCoupling>& couplings = {});

  /// The number of the finger's variables: its independent joints (q's size).
  int joints() const { return joints_; }
  /// The number of the chain's segments (links, each with its joint): link_points has segments() + 1.
  int segments() const { return segments_; }
  /// Per independent joint, what it moves.
  const std::vector<JointKind>& joint_kinds() const { return joint_kinds_; }
  /// Per segment, what its joint moves.
  const std::vector<JointKind>& segment_kinds() const { return segment_kinds_; }
  /// The segment of each independent joint (its leader), base first.
  const std::vector<int>& joint_segments() const { return joint_segments_; }
  /// True when some joint mimics another (then segments() > joints()).
  bool coupled() const { return coupled_; }
  /// C (segments × joints) and c0 of q_full = C q + c0; the identity and 0 when not coupled.
  const Eigen::MatrixXd& coupling() const { return coupling_; }
  const Eigen::VectorXd& coupling_offset() const { return coupling_offset_; }
  /// Every segment's joint value for the independent joints q.
  Eigen::VectorXd full_configuration(const Eigen::VectorXd& q) const;
  /// True when independent joint k is a revolute joint alone (no joint mimics it): a turn
  /// of 2π leaves the finger as it was, so the search may wrap its angle.
  bool periodic(int k) const { return periodic_[static_cast<size_t>(k)]; }
  /// The links it was built from; empty for a finger built from a KDL chain.
  const std::vector<Link>& links() const { return links_; }
  const Pose& mount() const { return mount_; }
  const std::string& name() const { return name_; }
  /// The same finger under another name (a URDF finger is named after its tip link unless the file names it).
  Finger renamed(std::string name) const;
  const Eigen::VectorXd& lower_limits() const { return lower_; }
  const Eigen::VectorXd& upper_limits() const { return upper_; }
  /// Per-joint torque limits τ_max (N m; N for a prismatic joint); +inf where the model gives none.
  const Eigen::VectorXd& effort_limits() const { return effort_; }
  /// All joint values within their limits, up to `tolerance` (rad or m).
  bool within_limits(const Eigen::VectorXd& q, double tolerance) const;
  /// True when every joint is revolute and independent, every axis z and every link in the x-y plane.
  bool planar() const { return planar_; }
  /// The KDL chain. Not for evaluation from several threads: KDL joints
  /// cache their last pose; each FingerWorkspace evaluates a copy of its own.
  const KDL::Chain& chain() const { return *chain_; }

 private:
  std::vector<Link> links_;
  int joints_ = 0, segments_ = 0;
  std::vector<JointKind> joint_kinds_, segment_kinds_;
  std::vector<int> joint_segments_;
  std::vector<bool> periodic_;
  bool coupled_ = false;
  Eigen::MatrixXd coupling_;
  Eigen::VectorXd coupling_offset_;
  Pose mount_;
  std::string name_;
  // The one home of the joint limits (a Link-built finger copies them from its links).
  Eigen::VectorXd lower_, upper_, effort_;
  bool planar_ = false;
  std::shared_ptr<const KDL::Chain> chain_;

  void set_independent(int n);
  void reduce(const std::vector<JointCoupling>& couplings, const std::vector<std::string>& what);
};

namespace detail {
struct FingerWorkspaceAccess;
}

/// \brief KDL solvers for one finger; one per thread.
class FingerWorkspace {
 public:
  explicit FingerWorkspace(const Finger& finger);
  ~FingerWorkspace();
  FingerWorkspace(FingerWorkspace&&) noexcept;
  FingerWorkspace& operator=(FingerWorkspace&&) noexcept;
  FingerWorkspace(const FingerWorkspace&) = delete;
  FingerWorkspace& operator=(const FingerWorkspace&) = delete;


 private:
  struct Impl;
  friend struct detail::FingerWorkspaceAccess;  // finger.cpp's functions reach the solvers through it
  std::unique_ptr<Impl> impl_;
};

/// \brief How far the chain's last tip frame can be from the first joint (m): its segments' lengths
/// end to end plus each prismatic joint's largest travel |q_s| within the limits (+inf when unbounded).
double reach(const Finger& finger);

/// \brief Joint origins and the fingertip, in the hand frame of a base at `base`.
/// \return segments() + 1 points: point k is link k's joint; the last is the fingertip.
std::vector<Eigen::Vector3d> link_points(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                                         const Eigen::VectorXd& q);
/// The same as the columns of `points` (3 × (segments() + 1), sized by the caller).
void link_points(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                 const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::Matrix3Xd> points);

/// \brief Linear-velocity Jacobian (3 × joints) of the point `point` (hand
/// frame) attached to link `link` (a segment, 0 = the link at the base): ṗ = J q̇,
/// J = J_full C. Columns of joints that move only links after `link` are zero.
Eigen::MatrixXd point_jacobian(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                               const Eigen::VectorXd& q, int link, const Eigen::Vector3d& point);

/// \brief Joint-space inertia M_r(q) = Cᵀ M_full C (joints × joints), symmetric positive definite.
Eigen::MatrixXd joint_inertia(const Finger& finger, FingerWorkspace& ws, const Eigen::VectorXd& q);

/// \brief Gravity torques are linear in the gravity vector: g_r(q, g) = B(q) g.
/// \return B(q) = Cᵀ B_full(q) (joints × 3), g in the hand frame of a base at `base`.
Eigen::MatrixXd gravity_basis(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                              const Eigen::VectorXd& q);

/// \brief g_r(q, g): the torques that hold the finger still against gravity g
/// (m/s², hand frame), the g_r of eq. (7).
Eigen::VectorXd gravity_torques(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                                const Eigen::VectorXd& q, const Eigen::Vector3d& gravity);

}  // namespace graspopt
