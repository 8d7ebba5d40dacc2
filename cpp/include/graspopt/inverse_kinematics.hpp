// graspopt: inverse kinematics of a planar two-link fingertip under joint limits.
#pragma once

#include "graspopt/finger.hpp"

#include <vector>

namespace graspopt {

/// Joint angles within this much of a limit count as within it (rad).
constexpr double kJointLimitTolerance = 1e-9;

enum class IkStatus { Ok, Unreachable, OutsideLimits };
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

/// \brief The same without allocating (step 1 calls it for every finger,
/// point and pose): the first solution, when Ok, in `q`.
IkStatus inverse_kinematics_planar(const Finger& finger, const Pose& base, const Eigen::Vector3d& target,
                                   Eigen::Vector2d& q);

}  // namespace graspopt
