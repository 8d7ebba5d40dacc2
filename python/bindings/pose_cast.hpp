// Poses cross into Python as 4×4 homogeneous matrices (numpy), as in
// Pinocchio's and manif's bindings of SE(3).
#pragma once

#include "graspopt/types.hpp"

#include <stdexcept>
#include <vector>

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

inline std::vector<graspopt::Pose> to_poses(const std::vector<Eigen::Matrix4d>& ms) {
  std::vector<graspopt::Pose> out;
  for (const auto& m : ms) out.push_back(to_pose(m));
  return out;
}

inline std::vector<Eigen::Matrix4d> from_poses(const std::vector<graspopt::Pose>& ps) {
  std::vector<Eigen::Matrix4d> out;
  for (const auto& p : ps) out.push_back(from_pose(p));
  return out;
}

}  // namespace graspopt_python
