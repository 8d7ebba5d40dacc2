// Python bindings of the Ferrari–Canny ε (grasp_quality.hpp). Numpy arrays in and out.
#include "graspopt/grasp_quality.hpp"

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;
using namespace graspopt;

namespace graspopt_python {

void wrap_quality(py::module_& m) {
  m.def(
      "primitive_wrenches",
      [](Space s, const std::vector<Contact>& contacts, const Eigen::VectorXd& reference, double torque_scale,
         int sides) { return primitive_wrenches(s, contacts, lift_point(reference, "reference"), torque_scale, sides); },
      py::arg("space"), py::arg("contacts"), py::arg("reference"), py::arg("torque_scale"), py::arg("sides") = 8,
      "The cone edges of every contact with unit normal force, as wrenches about `reference` with the torque "
      "rows divided by `torque_scale` (D × K).");
  m.def("ball_in_hull_radius", &ball_in_hull_radius, py::arg("wrenches"), py::arg("max_subsets") = 5e6,
        "The radius of the largest origin-centred ball inside the convex hull of the columns (D × K); 0 when the "
        "origin is not strictly inside. Exact, by every facet of the hull.");
  m.def(
      "epsilon_quality",
      [](Space s, const std::vector<Contact>& contacts, const Eigen::VectorXd& reference, double torque_scale,
         int sides) { return epsilon_quality(s, contacts, lift_point(reference, "reference"), torque_scale, sides); },
      py::arg("space"), py::arg("contacts"), py::arg("reference"), py::arg("torque_scale"), py::arg("sides") = 8,
      "Ferrari–Canny ε, L1 metric (GraspIt!'s \"epsilon\"); for reference only: the search optimises ρ.");
  m.def(
      "max_radius",
      [](const std::vector<Eigen::VectorXd>& vertices, const Eigen::VectorXd& reference) {
        std::vector<Eigen::Vector3d> v;
        for (const auto& x : vertices) v.push_back(lift_point(x, "vertices"));
        return max_radius(v, lift_point(reference, "reference"));
      },
      py::arg("vertices"), py::arg("reference"), "The distance from `reference` to the farthest vertex.");
}

}  // namespace graspopt_python
