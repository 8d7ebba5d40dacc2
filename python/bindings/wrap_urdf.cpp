// Python bindings of URDF hands and the general inverse kinematics.
#include "graspopt/finger.hpp"
#include "graspopt/general_ik.hpp"
#include "graspopt/urdf_hand.hpp"
#include "pose_cast.hpp"

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>

namespace py = pybind11;
using namespace graspopt;

namespace graspopt_python {

void wrap_urdf(py::module_& m) {
  // Finger is bound in wrap_mechanics.cpp; what URDF brings is added to that class.
  auto finger = py::reinterpret_borrow<py::class_<Finger>>(py::type::of<Finger>());
  finger
      .def_property_readonly("effort_limits", &Finger::effort_limits,
                             "τ_max per joint (N m; N for a prismatic joint); inf where none.")
      .def_property_readonly("joint_names", &joint_names, "The URDF names of its independent joints, base first.");

  m.def("load_urdf_fingers", &load_urdf_fingers, py::arg("path"), py::arg("palm"), py::arg("tips"),
        "Fingers from a URDF file: one per tip link, each the chain from the palm link to it.");
  m.def("urdf_fingers_from_string", &urdf_fingers_from_string, py::arg("xml"), py::arg("palm"), py::arg("tips"),
        "The same from URDF text.");

  py::enum_<IkSolver>(m, "IkSolver").value("SLSQP", IkSolver::Slsqp).value("LMA", IkSolver::Lma);
  py::class_<IkOptions>(m, "IkOptions")
      .def(py::init([](IkSolver solver, int starts, int more_starts, double tolerance, int max_evaluations) {
             return IkOptions{solver, starts, more_starts, tolerance, max_evaluations};
           }),
           py::arg("solver") = IkSolver::Slsqp, py::arg("starts") = IkOptions{}.starts,
           py::arg("more_starts") = IkOptions{}.more_starts,
           py::arg("tolerance") = IkOptions{}.tolerance, py::arg("max_evaluations") = IkOptions{}.max_evaluations)
      .def_readwrite("solver", &IkOptions::solver)
      .def_readwrite("starts", &IkOptions::starts)
      .def_readwrite("more_starts", &IkOptions::more_starts)
      .def_readwrite("tolerance", &IkOptions::tolerance)
      .def_readwrite("max_evaluations", &IkOptions::max_evaluations);
  py::class_<GeneralIkResult>(m, "GeneralIkResult")
      .def_readonly("status", &GeneralIkResult::status)
      .def_readonly("q", &GeneralIkResult::q)
      .def_readonly("error", &GeneralIkResult::error)
      .def_readonly("start", &GeneralIkResult::start)
      .def_readonly("reason", &GeneralIkResult::reason)
      .def("__bool__", [](const GeneralIkResult& r) { return r.status == IkStatus::Ok; })
      .def("__repr__", [](const GeneralIkResult& r) {
        return std::string("GeneralIkResult(") + to_string(r.status) + (r.reason.empty() ? "" : ": " + r.reason) + ")";
      });
  py::class_<GeneralIk>(m, "GeneralIk", "Inverse kinematics of any finger (solver made once).")
      .def(py::init<const Finger&, IkOptions>(), py::arg("finger"), py::arg("options") = IkOptions{})
      .def(
          "solve",
          [](const GeneralIk& ik, const Eigen::Matrix4d& base, const Eigen::Vector3d& point,
             const Eigen::Vector3d& target, const std::optional<Eigen::VectorXd>& q_rest) {
            py::gil_scoped_release release;
            return ik.solve(to_pose(base), point, target, q_rest);
          },
          py::arg("base_pose"), py::arg("point_in_tip_link"), py::arg("target"), py::arg("q_rest") = py::none())
      .def_property_readonly("redundancy", &GeneralIk::redundancy);
  m.def(
      "inverse_kinematics",
      [](const Finger& f, const Eigen::Matrix4d& base, const Eigen::Vector3d& point, const Eigen::Vector3d& target,
         const std::optional<Eigen::VectorXd>& q_rest, const IkOptions& options) {
        return inverse_kinematics(f, to_pose(base), point, target, q_rest, options);
      },
      py::arg("finger"), py::arg("base_pose"), py::arg("point_in_tip_link"), py::arg("target"),
      py::arg("q_rest") = py::none(), py::arg("options") = IkOptions{},
      "Joint angles within limits putting a point fixed in the tip link at target (hand frame).");

  // For bench/bench_hands.py: FK of the tip frame + the point Jacobian of its
  // origin per configuration, timed inside C++ (no Python per call).
  m.def(
      "_time_fk_jacobian",
      [](const Finger& f, const std::vector<Eigen::VectorXd>& qs) {
        FingerWorkspace ws(f);
        Eigen::Matrix3Xd pts(3, f.segments() + 1);
        double sink = 0.0;
        const auto t0 = std::chrono::steady_clock::now();
        for (const auto& q : qs) {
          link_points(f, ws, Pose::Identity(), q, pts);
          sink += point_jacobian(f, ws, Pose::Identity(), q, f.segments() - 1, pts.col(f.segments())).sum();
        }
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return py::make_tuple(s / static_cast<double>(qs.size()), sink);
      },
      py::arg("finger"), py::arg("qs"));
}

}  // namespace graspopt_python
