// graspopt: inverse kinematics of a planar two-link fingertip under joint limits
// (closed form; any other finger: general_ik.hpp).
#pragma once

#include "graspopt/finger.hpp"

#include <vector>

namespace graspopt {

/// Joint angles within this much of a limit count as within it (rad).
constexpr double kJointLimitTolerance = 1e-9;

/// NoConvergence: only from the general solver (general_ik.hpp), when its
/// starts neither reach the target nor settle where it is unreachable.
enum class IkStatus { Ok, Unreachable, OutsideLimits, NoConvergence };
const char* to_string(IkStatus status);

/// \brief What inverse kinematics found. Not an error when unreachable.
struct IkResult {
  IkStatus status = IkStatus::Unreachable;
  Eigen::VectorXd q;                      ///< the first solution within limits (Ok only)
  std::vector<Eigen::VectorXd> solutions;  ///< every solution within limits, elbow angle ascending
};

/// \brief Joint angles that put the fingertip of a planar two-link finger at
/// `target` (hand frame), within the joint limits.
/// \param[in] base placement of the hand base.
/// \throws std::invalid_argument if the finger is not planar with two links.
IkResult inverse_kinematics_planar(const Finger& finger, const Pose& base, const Eigen::Vector3d& target);

/// \brief The same solver with the finger's link lengths and angles worked
/// out once (step 1 solves it for every base, point and pose).
class PlanarTwoLinkIk {
 public:
  /// \throws std::invalid_argument if the finger is not planar with two links.
  explicit PlanarTwoLinkIk(const Finger& finger);
  /// Every solution within the limits, elbow angle ascending, in out[0 … count − 1].
  IkStatus solve(const Pose& base, const Eigen::Vector3d& target, Eigen::Vector2d (&out)[2], int& count) const;
  /// The first solution only, when Ok, in `q` (no allocation), for a target
  /// already in the finger's own frame, `finger_frame(base)` · target (step 1
  /// places each finger once per track).
  IkStatus solve_local(const Eigen::Vector3d& target, Eigen::Vector2d& q) const;
  /// Hand frame → the frame of the finger's first joint, for a base at `base`.
  Pose finger_frame(const Pose& base) const { return (base * mount_).inverse(); }

 private:
  IkStatus solve_in_frame(const Eigen::Vector3d& p, Eigen::Vector2d (&out)[2], int& count) const;
  Pose mount_;
  double l1_ = 0.0, l2_ = 0.0, beta1_ = 0.0, beta2_ = 0.0;
  double lower1_ = 0.0, upper1_ = 0.0, lower2_ = 0.0, upper2_ = 0.0;
};

}  // namespace graspopt
