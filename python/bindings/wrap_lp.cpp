// Python bindings of the dense simplex: lp_solve(...) and LpWorkspace.
#include "graspopt/lp.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace py = pybind11;

namespace graspopt_python {
namespace {

using graspopt::lp::kInfinity;

Eigen::VectorXd as_vector(const py::object& value, const char* name) {
  auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array) throw std::invalid_argument(std::string(name) + ": expected an array of numbers");
  if (array.ndim() > 1) throw std::invalid_argument(std::string(name) + ": expected a 1-D array");
  Eigen::VectorXd out(array.size());
  const double* data = array.data();
  for (py::ssize_t i = 0; i < array.size(); ++i) out[i] = data[i];
  return out;
}

/// None or an empty array: no rows. Otherwise a 2-D array with n columns.
Eigen::MatrixXd as_matrix(const py::object& value, Eigen::Index n, const char* name) {
  if (value.is_none()) return Eigen::MatrixXd(0, n);
  auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array) throw std::invalid_argument(std::string(name) + ": expected an array of numbers");
  if (array.size() == 0 && array.ndim() <= 1) return Eigen::MatrixXd(0, n);
  if (array.ndim() != 2) throw std::invalid_argument(std::string(name) + ": expected a 2-D array");
  const auto rows = array.shape(0), cols = array.shape(1);
  Eigen::MatrixXd out(rows, cols);
  const double* data = array.data();
  for (py::ssize_t i = 0; i < rows; ++i)
    for (py::ssize_t j = 0; j < cols; ++j) out(i, j) = data[i * cols + j];
  return out;
}

Eigen::VectorXd as_rhs(const py::object& value, const char* name) {
  if (value.is_none()) return Eigen::VectorXd(0);
  return as_vector(value, name);
}

Eigen::VectorXd as_bound(const py::object& value, Eigen::Index n, double fallback, const char* name) {
  if (value.is_none()) return Eigen::VectorXd::Constant(n, fallback);
  auto array = py::array_t<double, py::array::forcecast>::ensure(value);
  if (array && array.ndim() == 0) return Eigen::VectorXd::Constant(n, array.at());
  return as_vector(value, name);
}

graspopt::lp::Problem make_problem(const py::object& c, const py::object& A_eq, const py::object& b_eq,
                                   const py::object& A_ub, const py::object& b_ub, const py::object& lower,
                                   const py::object& upper) {
  graspopt::lp::Problem p;
  p.c = as_vector(c, "lp::Problem.c");
  const Eigen::Index n = p.c.size();
  p.A_eq = as_matrix(A_eq, n, "lp::Problem.A_eq");
  p.b_eq = as_rhs(b_eq, "lp::Problem.b_eq");
  p.A_ub = as_matrix(A_ub, n, "lp::Problem.A_ub");
  p.b_ub = as_rhs(b_ub, "lp::Problem.b_ub");
  p.lower = as_bound(lower, n, 0.0, "lp::Problem.lower");
  p.upper = as_bound(upper, n, kInfinity, "lp::Problem.upper");
  return p;
}

py::dict to_dict(const graspopt::lp::Solution& s) {
  py::dict out;
  out["status"] = graspopt::lp::to_string(s.status);
  out["objective"] = s.objective;
  out["x"] = Eigen::VectorXd(s.x);
  out["iterations"] = s.iterations;
  out["warm_started"] = s.warm_started;
  return out;
}

constexpr const char* kArgsDoc = R"doc(
min c.x  s.t.  A_eq x = b_eq,  A_ub x <= b_ub,  lower <= x <= upper.

A_eq/A_ub: 2-D arrays with len(c) columns, or None for no rows.
lower/upper: arrays, scalars, or None (lower None = 0, upper None = +inf, as in
scipy.optimize.linprog); -inf/+inf bounds are allowed.
cutoff: stop with status "cutoff" once the optimum is proved to exceed it; then
"objective" is the proven lower bound.
Returns a dict: status ("optimal", "infeasible", "unbounded", "cutoff",
"iteration_limit", "numerical_failure"), objective, x (empty unless optimal),
iterations (simplex pivots), warm_started.  Bad sizes or NaN raise ValueError.
)doc";

}  // namespace

void wrap_lp(py::module_& m) {
  m.def(
      "lp_solve",
      [](const py::object& c, const py::object& A_eq, const py::object& b_eq, const py::object& A_ub,
         const py::object& b_ub, const py::object& lower, const py::object& upper, double cutoff,
         int max_iterations) {
        const graspopt::lp::Problem p = make_problem(c, A_eq, b_eq, A_ub, b_ub, lower, upper);
        graspopt::lp::Options o;
        o.cutoff = cutoff;
        o.max_iterations = max_iterations;
        graspopt::lp::Solution s;
        {
          py::gil_scoped_release release;
          s = graspopt::lp::solve(p, o);
        }
        return to_dict(s);
      },
      (std::string("Solve an LP with graspopt's dense simplex (cold start).\n") + kArgsDoc).c_str(), py::arg("c"),
      py::arg("A_eq") = py::none(), py::arg("b_eq") = py::none(), py::arg("A_ub") = py::none(),
      py::arg("b_ub") = py::none(), py::arg("lower") = py::none(), py::arg("upper") = py::none(),
      py::arg("cutoff") = kInfinity, py::arg("max_iterations") = 5000);

  py::class_<graspopt::lp::Workspace>(m, "LpWorkspace",
                                      "Scratch memory of the LP solver and the last basis, for warm starts.\n"
                                      "Not to be shared between threads.")
      .def(py::init<>())
      .def(
          "solve",
          [](graspopt::lp::Workspace& ws, const py::object& c, const py::object& A_eq, const py::object& b_eq,
             const py::object& A_ub, const py::object& b_ub, const py::object& lower, const py::object& upper,
             double cutoff, bool warm_start, int max_iterations) {
            const graspopt::lp::Problem p = make_problem(c, A_eq, b_eq, A_ub, b_ub, lower, upper);
            graspopt::lp::Options o;
            o.cutoff = cutoff;
            o.warm_start = warm_start;
            o.max_iterations = max_iterations;
            graspopt::lp::Solution s;
            {
              py::gil_scoped_release release;
              s = graspopt::lp::solve(p, ws, o);
            }
            return to_dict(s);
          },
          (std::string("Solve an LP, warm-starting from the last basis when warm_start and the shape fits.\n") +
           kArgsDoc)
              .c_str(),
          py::arg("c"), py::arg("A_eq") = py::none(), py::arg("b_eq") = py::none(), py::arg("A_ub") = py::none(),
          py::arg("b_ub") = py::none(), py::arg("lower") = py::none(), py::arg("upper") = py::none(),
          py::arg("cutoff") = kInfinity, py::arg("warm_start") = true, py::arg("max_iterations") = 5000)
      .def(
          "solve_batch",
          [](graspopt::lp::Workspace& ws, const py::object& c, const py::object& A_eq, const py::object& B_eq,
             const py::object& A_ub, const py::object& B_ub, const py::object& lower, const py::object& upper,
             double cutoff, bool warm_start, int max_iterations) {
            graspopt::lp::Problem p = make_problem(c, A_eq, py::none(), A_ub, py::none(), lower, upper);
            const Eigen::Index n = p.c.size();
            const Eigen::MatrixXd rhs_eq = as_matrix(B_eq, p.A_eq.rows(), "B_eq");
            const Eigen::MatrixXd rhs_ub = as_matrix(B_ub, p.A_ub.rows(), "B_ub");
            Eigen::Index k = std::max(rhs_eq.rows(), rhs_ub.rows());
            if (p.A_eq.rows() > 0 && rhs_eq.rows() != k)
              throw std::invalid_argument("B_eq: expected one row per right-hand side");
            if (p.A_ub.rows() > 0 && rhs_ub.rows() != k)
              throw std::invalid_argument("B_ub: expected one row per right-hand side");
            if (rhs_eq.cols() != p.A_eq.rows() && rhs_eq.rows() > 0)
              throw std::invalid_argument("B_eq: expected " + std::to_string(p.A_eq.rows()) + " columns");
            if (rhs_ub.cols() != p.A_ub.rows() && rhs_ub.rows() > 0)
              throw std::invalid_argument("B_ub: expected " + std::to_string(p.A_ub.rows()) + " columns");
            graspopt::lp::Options o;
            o.cutoff = cutoff;
            o.warm_start = warm_start;
            o.max_iterations = max_iterations;
            Eigen::VectorXd objective(k), seconds(k);
            Eigen::VectorXi iterations(k);
            Eigen::MatrixXd x = Eigen::MatrixXd::Constant(k, n, std::nan(""));
            std::vector<graspopt::lp::Status> status(static_cast<size_t>(k));
            p.b_eq.resize(p.A_eq.rows());
            p.b_ub.resize(p.A_ub.rows());
            {
              py::gil_scoped_release release;
              for (Eigen::Index i = 0; i < k; ++i) {
                if (p.A_eq.rows() > 0) p.b_eq = rhs_eq.row(i).transpose();
                if (p.A_ub.rows() > 0) p.b_ub = rhs_ub.row(i).transpose();
                const auto start = std::chrono::steady_clock::now();
                const graspopt::lp::Solution s = graspopt::lp::solve(p, ws, o);
                const auto stop = std::chrono::steady_clock::now();
                seconds[i] = std::chrono::duration<double>(stop - start).count();
                objective[i] = s.objective;
                iterations[i] = s.iterations;
                status[static_cast<size_t>(i)] = s.status;
                if (s.x.size() == n) x.row(i) = s.x.transpose();
              }
            }
            py::list names;
            for (auto st : status) names.append(graspopt::lp::to_string(st));
            py::dict out;
            out["status"] = names;
            out["objective"] = objective;
            out["x"] = x;
            out["iterations"] = iterations;
            out["seconds"] = seconds;
            return out;
          },
          "Solve one matrix for many right-hand sides (rows of B_eq, B_ub) in C++, timing each solve.\n"
          "Returns a dict of per-solve arrays: status (list), objective, x (k x n, NaN unless optimal),\n"
          "iterations, seconds. With warm_start each solve starts from the previous basis.",
          py::arg("c"), py::arg("A_eq") = py::none(), py::arg("B_eq") = py::none(), py::arg("A_ub") = py::none(),
          py::arg("B_ub") = py::none(), py::arg("lower") = py::none(), py::arg("upper") = py::none(),
          py::arg("cutoff") = kInfinity, py::arg("warm_start") = true, py::arg("max_iterations") = 5000)
      .def("clear", &graspopt::lp::Workspace::clear, "Forget the stored basis: the next solve starts cold.")
      .def_property_readonly(
          "has_basis", [](const graspopt::lp::Workspace& ws) { return !ws.basis().empty(); },
          "True after an optimal solve (a basis is stored).");
}

}  // namespace graspopt_python
