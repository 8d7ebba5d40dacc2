// The small version of the paper's Case I that C++ tests build in code: the
// paper's hand and object, a 3 × 3 base grid around the enveloping optimum.
#pragma once

#include <graspopt/search.hpp>

#include <cmath>

namespace graspopt_test_scenarios {

inline graspopt::Scenario small_case1() {
  constexpr double kPi = 3.141592653589793;
  using graspopt::rod_link;
  const double l = 0.05, m = 0.025, mass = 4.0 / 9.8;
  graspopt::Scenario s;
  s.name = "consumer-case1";
  s.hand.fingers.emplace_back(std::vector<graspopt::Link>{rod_link(l, m, kPi / 2, kPi), rod_link(l, m, -kPi, 0.0)},
                              graspopt::planar_pose(-0.015, 0.0, 0.0), "finger 1");
  s.hand.fingers.emplace_back(std::vector<graspopt::Link>{rod_link(l, m, 0.0, kPi / 2), rod_link(l, m, 0.0, kPi)},
                              graspopt::planar_pose(0.015, 0.0, 0.0), "finger 2");
  s.hand.base_segments.push_back({{-0.015, 0.0, 0.0}, {0.015, 0.0, 0.0}});
  s.object = graspopt::rectangle_object(0.05, 0.10, mass, 0.5);
  for (int side = 0; side < 2; ++side)
    for (int k = 0; k < 20; ++k)
      s.object.candidates.push_back({{side == 0 ? -0.025 : 0.025, -0.0475 + 0.005 * k, 0.0},
                                     {side == 0 ? 1.0 : -1.0, 0.0, 0.0}});
  const Eigen::Vector3d pivot(-0.005, -0.065, 0.0);
  for (double theta : {-0.2, -0.1, 0.0, 0.1, 0.2}) {
    graspopt::Pose pose = graspopt::planar_pose(0.0, 0.0, theta);
    pose.translation() = pivot - pose.linear() * pivot;  // rotation about the pivot
    s.poses.push_back(pose);
    const Eigen::Vector3d r = pose.translation() - pivot;
    std::vector<Eigen::VectorXd> ras;
    for (double alpha : {0.5, -0.5}) ras.push_back(Eigen::Vector3d(-alpha * r.y(), alpha * r.x(), alpha));
    s.sets.accelerations.push_back(ras);
    std::vector<graspopt::WrenchVertex> refs;
    for (int i = 0; i <= 32; ++i) {
      const Eigen::Vector3d w(4.0 * std::cos(i * kPi / 32), 4.0 * std::sin(i * kPi / 32), 0.0);
      refs.push_back({w, Eigen::Vector3d(-w.x() / mass, -w.y() / mass, 0.0)});
    }
    s.sets.wrenches.push_back(refs);
  }
  for (double bx : {0.005, 0.01, 0.015})
    for (double by : {-0.07, -0.065, -0.06}) s.search.bases.push_back({bx, by, 0.0});
  s.search.grid_nx = s.search.grid_ny = 3;
  graspopt::validate(s);
  return s;
}

}  // namespace graspopt_test_scenarios
