// The small Case I (small_case1.hpp) embedded in 3-D: the same z-axis
// fingers and bases, the rectangle given a depth as a box (its face points at
// z = 0, inertia with the lamina's I_zz), the required sets as 6-D vectors
// with zero out-of-plane rows, and the aligned 4-sided inscribed pyramid,
// which for in-plane normals holds exactly the planar cone's in-plane forces.
#pragma once

#include "small_case1.hpp"

#include <graspopt/solid.hpp>

namespace graspopt_test_scenarios {

inline Eigen::VectorXd lifted(const Eigen::VectorXd& planar) {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(6);
  v << planar(0), planar(1), 0.0, 0.0, 0.0, planar(2);
  return v;
}

/// `planar` in 3-D, the box `depth` deep in z.
inline graspopt::Scenario embedded_in_3d(const graspopt::Scenario& planar, double depth) {
  using namespace graspopt;
  Scenario s = planar;
  s.name = planar.name + "-3d";
  s.space = Space::Spatial;
  const Box box{Eigen::Vector3d(0.025, 0.05, depth / 2)};
  s.object.surface = surface_mesh(box);
  s.object.inertia = with_mass(mass_properties(box, 1.0), planar.object.mass).inertia;
  for (auto& pose : s.sets.accelerations)
    for (auto& a : pose) a = lifted(a);
  for (auto& pose : s.sets.wrenches)
    for (auto& w : pose) w.wrench = lifted(w.wrench);
  s.cones = ConeModel{4, ConeApproximation::Inscribed};
  validate(s);
  return s;
}

inline graspopt::Scenario spatial_case1() { return embedded_in_3d(small_case1(), 0.03); }

}  // namespace graspopt_test_scenarios

namespace graspopt_test_scenarios {

/// The whole of a spatial scenario turned by the rotation R: bases, palms,
/// object poses, required sets and gravity (the hand and object unchanged in
/// their own frames). A rotation that keeps the z = 0 plane (about z, or a
/// half turn about an in-plane axis) keeps in-plane normals' 4-sided
/// pyramids aligned, so the answer is the same.
inline graspopt::Scenario turned(const graspopt::Scenario& spatial, const Eigen::Matrix3d& R) {
  using namespace graspopt;
  Scenario s = spatial;
  Pose turn = Pose::Identity();
  turn.linear() = R;
  s.reference_pose = turn * s.reference_pose;
  for (Pose& p : s.poses) p = turn * p;
  auto turn6 = [&](Eigen::VectorXd v) {
    v.head<3>() = R * v.head<3>();
    v.tail<3>() = R * v.tail<3>();
    return v;
  };
  for (auto& pose : s.sets.accelerations)
    for (auto& a : pose) a = turn6(a);
  for (auto& pose : s.sets.wrenches)
    for (auto& w : pose) {
      w.wrench = turn6(w.wrench);
      w.gravity = R * w.gravity;
    }
  s.search.rotations.assign(s.search.bases.size(), R);
  for (Eigen::Vector3d& b : s.search.bases) b = R * b;
  validate(s);
  return s;
}

}  // namespace graspopt_test_scenarios
