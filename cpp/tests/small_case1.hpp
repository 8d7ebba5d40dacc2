// The small version of the paper's Case I that C++ tests build in code: the
// paper's hand and object, a 3 × 3 base grid around the enveloping optimum,
// with the core's generators (the same the scenario file reader uses).
#pragma once

#include <graspopt/generators.hpp>
#include <graspopt/search.hpp>

namespace graspopt_test_scenarios {

inline graspopt::Scenario small_case1() {
  constexpr double kPi = 3.141592653589793;
  using graspopt::rod_link;
  const double l = 0.05, m = 0.025, mass = 4.0 / 9.8;
  graspopt::Scenario s;
  s.name = "consumer-case1";
  const graspopt::SpacedBase base = graspopt::spaced_base(2, 0.03);
  s.hand.fingers.emplace_back(std::vector<graspopt::Link>{rod_link(l, m, kPi / 2, kPi), rod_link(l, m, -kPi, 0.0)},
                              base.mounts[0], "finger 1");
  s.hand.fingers.emplace_back(std::vector<graspopt::Link>{rod_link(l, m, 0.0, kPi / 2), rod_link(l, m, 0.0, kPi)},
                              base.mounts[1], "finger 2");
  s.hand.base_segments.push_back(base.segment);
  s.object = graspopt::rectangle_object(0.05, 0.10, mass, 0.5);
  s.object.candidates = graspopt::side_candidates(0.05, 0.10, 20, 0);
  const Eigen::Vector3d pivot(-0.005, -0.065, 0.0);
  s.poses = graspopt::rotation_workspace(pivot, {-0.2, -0.1, 0.0, 0.1, 0.2});
  s.sets.accelerations = graspopt::rotation_accelerations(s.poses, pivot, {0.5, -0.5});
  s.sets.wrenches.assign(s.poses.size(), graspopt::half_circle_wrenches(4.0, 33, mass));
  for (double bx : graspopt::range_values(0.005, 0.015, 0.005))
    for (double by : graspopt::range_values(-0.07, -0.06, 0.005)) s.search.bases.push_back({bx, by, 0.0});
  s.search.grid_nx = s.search.grid_ny = 3;
  graspopt::validate(s);
  return s;
}

}  // namespace graspopt_test_scenarios
