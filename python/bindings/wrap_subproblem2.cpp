// Python bindings of Subproblem 2: finger states, grasp instances and the vertex LP.
#include "graspopt/subproblem2.hpp"
#include "pose_cast.hpp"

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;
using namespace graspopt;

namespace graspopt_python {

void wrap_subproblem2(py::module_& m) {
  py::class_<FingerState>(m, "FingerState", "One finger in one configuration: M_r,i, B_i, contacts, J_i.")
      .def_readonly("q", &FingerState::q)
      .def_readonly("inertia", &FingerState::inertia)
      .def_readonly("gravity_basis", &FingerState::gravity_basis)
      .def_readonly("contacts", &FingerState::contacts)
      .def_readonly("jacobian", &FingerState::jacobian);
  m.def(
      "finger_state",
      [](Space s, const Finger& f, const Eigen::VectorXd& q, const std::vector<Contact>& contacts,
         const Eigen::Matrix4d& base) {
        FingerWorkspace ws(f);
        return finger_state(s, f, ws, to_pose(base), q, contacts);
      },
      py::arg("space"), py::arg("finger"), py::arg("q"), py::arg("contacts"),
      py::arg("base") = Eigen::Matrix4d::Identity());

  py::class_<GraspInstance>(m, "GraspInstance", "A grasp at one pose: the matrices of eq. (8)-(9).")
      .def_readonly("space", &GraspInstance::space)
      .def_readonly("joints", &GraspInstance::joints)
      .def_readonly("contacts", &GraspInstance::contacts)
      .def_readonly("object_origin", &GraspInstance::object_origin)
      .def_readonly("G", &GraspInstance::G)
      .def_readonly("J", &GraspInstance::J)
      .def_readonly("inertia", &GraspInstance::inertia)
      .def_readonly("gravity_basis", &GraspInstance::gravity_basis)
      .def_readonly("object_inertia", &GraspInstance::object_inertia)
      .def_readwrite("torque_limits", &GraspInstance::torque_limits,
                     "τ_max per joint for the objective max_k |τ_k| / τ_max,k; empty: max_k |τ_k|")
      .def_property(
          "shared",
          [](const GraspInstance& g) {
            std::vector<std::tuple<int, int, double>> out;
            for (const SharedActuator& a : g.shared) out.emplace_back(a.leader, a.follower, a.multiplier);
            return out;
          },
          [](GraspInstance& g, const std::vector<std::tuple<int, int, double>>& shared) {
            g.shared.clear();
            for (const auto& [leader, follower, multiplier] : shared) g.shared.push_back({leader, follower, multiplier});
          },
          "Actuators that drive two joints of the grasp, (leader, follower, multiplier) by joint index: the LP "
          "bounds τ_leader + multiplier τ_follower in place of the two and ties q̈_follower = multiplier q̈_leader.");
  m.def(
      "assemble_grasp",
      [](Space s, const std::vector<FingerState>& fingers, const Object& object, const Eigen::Matrix4d& pose) {
        std::vector<const FingerState*> ptrs;
        for (const auto& f : fingers) ptrs.push_back(&f);
        return assemble_grasp(s, ptrs, object, to_pose(pose));
      },
      py::arg("space"), py::arg("fingers"), py::arg("object"), py::arg("object_pose"));

  py::class_<ConeModel>(m, "ConeModel")
      .def(py::init([](int sides, ConeApproximation a) { return ConeModel{sides, a}; }), py::arg("sides") = 8,
           py::arg("approximation") = ConeApproximation::Inscribed)
      .def_readwrite("sides", &ConeModel::sides)
      .def_readwrite("approximation", &ConeModel::approximation);

  py::enum_<VertexStatus>(m, "VertexStatus")
      .value("OPTIMAL", VertexStatus::Optimal)
      .value("KINEMATICALLY_INCOMPATIBLE", VertexStatus::KinematicallyIncompatible)
      .value("NO_EQUILIBRIUM", VertexStatus::NoEquilibrium)
      .value("CUTOFF", VertexStatus::CutOff);
  py::class_<VertexResult>(m, "VertexResult", "Subproblem 2's answer at one vertex.")
      .def_readonly("status", &VertexResult::status)
      .def_readonly("phi", &VertexResult::phi)
      .def_readonly("tau", &VertexResult::tau)
      .def_readonly("force", &VertexResult::force)
      .def_readonly("qdd", &VertexResult::qdd)
      .def_readonly("iterations", &VertexResult::iterations)
      .def_property_readonly("feasible", &VertexResult::feasible)
      .def("__repr__", [](const VertexResult& r) {
        return std::string("VertexResult(") + to_string(r.status) + ", phi=" + std::to_string(r.phi) + ")";
      });

  py::class_<VertexLp>(m, "VertexLp", "The LP of one grasp instance; vertices change only its right-hand side.")
      .def(py::init<>())
      .def("prepare", py::overload_cast<const GraspInstance&, const ConeModel&>(&VertexLp::prepare),
           py::arg("instance"), py::arg("cones") = ConeModel{})
      .def(
          "solve",
          [](VertexLp& lp, const Eigen::VectorXd& acceleration, const Eigen::VectorXd& wrench,
             const Eigen::VectorXd& gravity, double cutoff) { return lp.solve(acceleration, wrench, gravity, cutoff); },
          py::arg("acceleration"), py::arg("wrench"), py::arg("gravity"), py::arg("cutoff") = lp::kInfinity)
      .def_property_readonly(
          "problem",
          [](const VertexLp& v) {
            const lp::Problem& p = v.problem();
            py::dict d;
            d["c"] = p.c;
            d["A_eq"] = p.A_eq;
            d["b_eq"] = p.b_eq;
            d["A_ub"] = p.A_ub;
            d["b_ub"] = p.b_ub;
            d["lower"] = p.lower;
            d["upper"] = p.upper;
            return d;
          },
          "The LP as last solved (its right-hand side is the last vertex's), as numpy arrays.");
  m.def("solve_vertex", &solve_vertex, py::arg("instance"), py::arg("acceleration"), py::arg("wrench"),
        py::arg("gravity"), py::arg("cones") = ConeModel{}, py::arg("cutoff") = lp::kInfinity,
        "Subproblem 2 of one grasp instance at one vertex (cold).");
}

}  // namespace graspopt_python
