// Poses cross into Python as 4×4 homogeneous matrices (numpy), as in
// Pinocchio's and manif's bindings of SE(3).
#pragma once

#include "graspopt/types.hpp"

#include <stdexcept>

namespace graspopt_python {

inline graspopt::Pose to_pose(const Eigen::Matrix4d& m) {
  graspopt::check::finite(Eigen::MatrixXd(m), "pose");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-12)
    throw std::invalid_argument("pose: the last row of a 4x4 pose must be (0, 0, 0, 1)");
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-9 || R.determinant() < 0)
    throw std::invalid_argument("pose: the upper-left 3x3 block must be a rotation");
  graspopt::Pose p = graspopt::Pose::Identity();
  p.matrix() = m;
  return p;
}

inline Eigen::Matrix4d from_pose(const graspopt::Pose& p) { return p.matrix(); }

}  // namespace graspopt_python
