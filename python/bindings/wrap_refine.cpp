// Python bindings of the continuous refinement of the grid optimum (issue 16).
#include "graspopt/refine.hpp"

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>

namespace py = pybind11;
using namespace graspopt;

namespace graspopt_python {
namespace {

RefineOptions make_options(const std::string& algorithm, double base_box, int max_evaluations, double side_margin,
                           double rotation_box) {
  RefineOptions o;
  if (algorithm == "slsqp")
    o.algorithm = RefineAlgorithm::Slsqp;
  else if (algorithm == "mma")
    o.algorithm = RefineAlgorithm::Mma;
  else if (algorithm == "cobyla")
    o.algorithm = RefineAlgorithm::Cobyla;
  else
    throw py::value_error("algorithm: expected 'slsqp', 'mma' or 'cobyla', got '" + algorithm + "'");
  // NaN or inf is a caller's mistake (an exception), where an option out of range is a reason (refine's answer).
  if (!std::isfinite(base_box)) throw py::value_error("base_box: expected a finite number (negative: one grid step)");
  if (!std::isfinite(side_margin)) throw py::value_error("side_margin: expected a finite number");
  if (!std::isfinite(rotation_box)) throw py::value_error("rotation_box: expected a finite number (rad; 0: the palm not turned)");
  o.base_box = base_box;
  o.max_evaluations = max_evaluations;
  o.side_margin = side_margin;
  o.rotation_box = rotation_box;
  return o;
}

}  // namespace

void wrap_refine(py::module_& m) {
  py::class_<ContinuousGrasp>(m, "ContinuousGrasp", "A grasp off the grid: a base and one contact point per finger.")
      .def_readonly("base", &ContinuousGrasp::base)
      .def_readonly("rotation", &ContinuousGrasp::rotation, "the palm's orientation (spatial; identity planar)")
      .def_readonly("contacts", &ContinuousGrasp::contacts, "per finger: CandidatePoint (object frame)")
      .def_readonly("sides", &ContinuousGrasp::sides,
                    "per finger: the polygon side (vertex k to k+1); spatial: the first surface triangle of its face")
      .def_readonly("arc", &ContinuousGrasp::arc, "planar, per finger: distance along that side from its first vertex (m)");

  py::class_<RefineResult>(m, "RefineResult", "What a continuous refinement found (grid optimum kept when not refined).")
      .def_readonly("refined", &RefineResult::refined)
      .def_readonly("verified", &RefineResult::verified)
      .def_readonly("reason", &RefineResult::reason)
      .def_readonly("stop_reason", &RefineResult::stop_reason)
      .def_property_readonly("algorithm", [](const RefineResult& r) { return to_string(r.algorithm); })
      .def_readonly("grid_rho", &RefineResult::grid_rho)
      .def_readonly("rho", &RefineResult::rho)
      .def_readonly("improvement", &RefineResult::improvement)
      .def_readonly("grid", &RefineResult::grid)
      .def_readonly("grasp", &RefineResult::grasp)
      .def_readonly("evaluation", &RefineResult::evaluation)
      .def_readonly("evaluations", &RefineResult::evaluations)
      .def_readonly("infeasible_evaluations", &RefineResult::infeasible_evaluations)
      .def_readonly("infeasible_reasons", &RefineResult::infeasible_reasons)
      .def_readonly("fixed", &RefineResult::fixed, "parameters held at the grid value (no feasible neighbour)")
      .def_readonly("seconds", &RefineResult::seconds)
      .def("__repr__", [](const RefineResult& r) {
        return "<RefineResult refined=" + std::string(r.refined ? "True" : "False") + " grid_rho=" +
               std::to_string(r.grid_rho) + " rho=" + std::to_string(r.rho) + ">";
      });

  py::class_<RefineProblem>(m, "RefineProblem", "The continuous problem around a feasible grid grasp.")
      .def(py::init([](const Scenario& s, const Evaluation& e, const std::string& algorithm, double base_box,
                       double side_margin, double rotation_box) {
             const RefineOptions o = make_options(algorithm, base_box, 200, side_margin, rotation_box);
             check_grid_of(s, e);
             return RefineProblem(s, e, o);
           }),
           py::arg("scenario"), py::arg("grid"), py::arg("algorithm") = "slsqp", py::arg("base_box") = -1.0,
           py::arg("side_margin") = 1e-3, py::arg("rotation_box") = 0.0, py::keep_alive<1, 2>())
      .def_property_readonly("names", &RefineProblem::names)
      .def_property_readonly("start", &RefineProblem::start)
      .def_property_readonly("lower", &RefineProblem::lower)
      .def_property_readonly("upper", &RefineProblem::upper)
      .def("grasp_at", &RefineProblem::grasp_at, py::arg("theta"))
      .def("fix", &RefineProblem::fix, py::arg("k"), "hold parameter k at its start value")
      .def_property_readonly(
          "linear_constraints",
          [](const RefineProblem& p) {
            Eigen::MatrixXd C;
            Eigen::VectorXd d;
            p.linear_constraints(C, d);
            return py::make_tuple(C, d);
          },
          "(C, d): C theta <= d keeps spatial contacts inside their faces")
      .def("scenario_at", &RefineProblem::scenario_at, py::arg("theta"))
      .def("candidate_at", &RefineProblem::candidate_at, py::arg("theta"))
      .def(
          "value",
          [](const RefineProblem& p, const Eigen::VectorXd& theta, bool gradient) {
            const RefineValue v = p.value(theta, gradient);
            py::dict d;
            d["feasible"] = v.feasible;
            d["reason"] = v.reason;
            d["rho"] = v.rho;
            d["values"] = v.values;
            d["gradient"] = v.gradient;
            d["lp_solves"] = v.lp_solves;
            d["pinned"] = v.pinned;
            return d;
          },
          py::arg("theta"), py::arg("gradient") = false,
          "V_v(θ) of every vertex (and their gradients, vertices × parameters) as a dict.");

  const char* doc =
      "Refine a feasible grid grasp (a SearchResult's optimum or an Evaluation) continuously: base within\n"
      "base_box (negative: one grid step), the palm's rotation vector within rotation_box (spatial; 0: held)\n"
      "and each contact along its side (spatial: in its face), contact structure fixed. The\n"
      "answer's rho is evaluate()'s, never the optimiser's; when not refined the grid grasp stands.\n"
      "keep_going: called before each evaluation; False (or Ctrl-C) stops at once, the grid grasp standing.";
  // The refinement of a SearchResult's optimum or of an Evaluation, without the GIL. Before each evaluation it
  // asks Python: Ctrl-C (a pending KeyboardInterrupt) or keep_going() false stop it, the grid optimum standing;
  // the KeyboardInterrupt is raised once it returned.
  const auto refine_stoppable = [](const Scenario& s, const auto& grid, const std::string& algorithm, double base_box,
                                   int max_evaluations, double side_margin, double rotation_box,
                                   const std::optional<py::function>& keep_going) {
    RefineOptions o = make_options(algorithm, base_box, max_evaluations, side_margin, rotation_box);
    bool python_error = false;
    o.keep_going = [&]() {
      py::gil_scoped_acquire gil;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        return !keep_going || py::bool_((*keep_going)()).cast<bool>();
      } catch (py::error_already_set& e) {
        python_error = true;
        e.restore();
        return false;
      }
    };
    RefineResult out;
    {
      py::gil_scoped_release release;
      out = refine(s, grid, o);
    }
    if (python_error) throw py::error_already_set();
    return out;
  };
  m.def(
      "refine",
      [refine_stoppable](const Scenario& s, const SearchResult& r, const std::string& algorithm, double base_box,
                         int max_evaluations, double side_margin, double rotation_box,
                         std::optional<py::function> keep_going) {
        return refine_stoppable(s, r, algorithm, base_box, max_evaluations, side_margin, rotation_box, keep_going);
      },
      py::arg("scenario"), py::arg("result"), py::arg("algorithm") = "slsqp", py::arg("base_box") = -1.0,
      py::arg("max_evaluations") = 200, py::arg("side_margin") = 1e-3, py::arg("rotation_box") = 0.0,
      py::arg("keep_going") = std::nullopt, doc);
  m.def(
      "refine",
      [refine_stoppable](const Scenario& s, const Evaluation& e, const std::string& algorithm, double base_box,
                         int max_evaluations, double side_margin, double rotation_box,
                         std::optional<py::function> keep_going) {
        return refine_stoppable(s, e, algorithm, base_box, max_evaluations, side_margin, rotation_box, keep_going);
      },
      py::arg("scenario"), py::arg("result"), py::arg("algorithm") = "slsqp", py::arg("base_box") = -1.0,
      py::arg("max_evaluations") = 200, py::arg("side_margin") = 1e-3, py::arg("rotation_box") = 0.0,
      py::arg("keep_going") = std::nullopt, doc);
}

}  // namespace graspopt_python
