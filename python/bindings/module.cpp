// The module file holds only PYBIND11_MODULE; each idea is wrapped in its own file.
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace graspopt_python {
void wrap_mechanics(py::module_& m);
void wrap_lp(py::module_& m);
void wrap_subproblem2(py::module_& m);
void wrap_search(py::module_& m);
void wrap_scenario_file(py::module_& m);
void wrap_quality(py::module_& m);
void wrap_urdf(py::module_& m);
void wrap_solid(py::module_& m);
void wrap_hand(py::module_& m);
void wrap_refine(py::module_& m);
}  // namespace graspopt_python

PYBIND11_MODULE(_core, m) {
  m.doc() = "graspopt's C++ core";
  m.attr("__version__") = GRASPOPT_VERSION;
  graspopt_python::wrap_mechanics(m);
  graspopt_python::wrap_lp(m);
  graspopt_python::wrap_subproblem2(m);
  graspopt_python::wrap_search(m);
  graspopt_python::wrap_scenario_file(m);
  graspopt_python::wrap_quality(m);
  graspopt_python::wrap_urdf(m);
  graspopt_python::wrap_solid(m);
  graspopt_python::wrap_hand(m);
  graspopt_python::wrap_refine(m);
}
