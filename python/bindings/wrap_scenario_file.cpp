// Scenario files and the generators of scenarios in code. The reader is the
// core's (graspopt/scenario_file.hpp); a Python description dict becomes a
// TOML table here, and a core ScenarioError becomes graspopt.ScenarioError
// (a ValueError carrying source, field and detail as attributes).
#include "graspopt/generators.hpp"
#include "graspopt/scenario_file.hpp"
#include "pose_cast.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

namespace py = pybind11;

namespace graspopt_python {
namespace {

using graspopt::ScenarioError;

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

/// The walk through a description: its name in messages, and the dicts and
/// lists open on the way to the current value. The C++ conversion recurses per
/// level, so a dict nested 30,000 deep, or one that holds itself
/// (d["x"] = d), overflowed the stack (SIGSEGV, issue 24): both are refused
/// before the next level is entered, naming the field.
struct Walk {
  const std::string& source;
  std::vector<PyObject*> open;
};

/// One open dict or list of the walk, for as long as it is converted.
class Level {
 public:
  Level(py::handle container, const std::string& path, Walk& walk) : walk_(walk) {
    if (std::find(walk.open.begin(), walk.open.end(), container.ptr()) != walk.open.end())
      throw ScenarioError(walk.source, path, "the description holds itself here (a table or list inside itself)");
    if (walk.open.size() >= static_cast<size_t>(graspopt::kMaxDescriptionDepth))
      throw ScenarioError(walk.source, path,
                          "tables and lists nested deeper than " + std::to_string(graspopt::kMaxDescriptionDepth));
    walk.open.push_back(container.ptr());
  }
  ~Level() { walk_.open.pop_back(); }
  Level(const Level&) = delete;
  Level& operator=(const Level&) = delete;

 private:
  Walk& walk_;
};

/// A description value as a TOML value, handed to `put`; numpy arrays and
/// scalars count as the lists and numbers they hold.
template <class Put>
void convert(py::handle v, const std::string& path, Walk& walk, Put&& put);

toml::table to_table(py::handle d, const std::string& path, Walk& walk) {
  const Level level(d, path, walk);
  toml::table t;
  uint32_t order = 0;
  for (auto item : py::reinterpret_borrow<py::dict>(d)) {
    if (!PyUnicode_Check(item.first.ptr()))
      throw ScenarioError(walk.source, path,
                          "expected a table with string keys, got the key " + py::repr(item.first).cast<std::string>());
    const std::string k = item.first.cast<std::string>();
    // the dict's order stands in for a file's: unknown keys are reported first-listed first
    toml::source_region where;
    where.begin = where.end = toml::source_position{++order, 1};
    const toml::key key(k, where);
    convert(item.second, join(path, k), walk, [&](auto&& x) { t.insert_or_assign(key, std::move(x)); });
  }
  return t;
}

toml::array to_array(py::handle seq, const std::string& path, Walk& walk) {
  const Level level(seq, path, walk);
  toml::array a;
  size_t i = 0;
  for (auto x : py::reinterpret_borrow<py::iterable>(seq)) {
    convert(x, path + "[" + std::to_string(i++) + "]", walk, [&](auto&& y) { a.push_back(std::move(y)); });
  }
  return a;
}

template <class Put>
void convert(py::handle v, const std::string& path, Walk& walk, Put&& put) {
  const std::string& source = walk.source;
  PyObject* o = v.ptr();
  if (PyBool_Check(o)) {
    put(o == Py_True);
  } else if (PyLong_Check(o)) {
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(o, &overflow);
    if (overflow) throw ScenarioError(source, path, "expected an integer of at most 64 bits, got " + py::str(v).cast<std::string>());
    put(static_cast<int64_t>(x));
  } else if (PyFloat_Check(o)) {
    put(PyFloat_AsDouble(o));
  } else if (PyUnicode_Check(o)) {
    put(v.cast<std::string>());
  } else if (PyDict_Check(o)) {
    put(to_table(v, path, walk));
  } else if (PyList_Check(o) || PyTuple_Check(o)) {
    put(to_array(v, path, walk));
  } else if (py::isinstance<py::array>(v) || py::isinstance(v, py::module_::import("numpy").attr("generic"))) {
    convert(v.attr("tolist")(), path, walk, std::forward<Put>(put));
  } else if (v.is_none()) {
    throw ScenarioError(source, path, "expected a value, got None");
  } else {
    throw ScenarioError(source, path, "expected a TOML value, got " + py::str(v.get_type().attr("__name__")).cast<std::string>());
  }
}

py::object to_python(const toml::node& n) {
  if (auto t = n.as_table()) {
    std::vector<std::pair<const toml::key*, const toml::node*>> items;
    for (auto&& [k, v] : *t) items.emplace_back(&k, &v);
    std::stable_sort(items.begin(), items.end(), [](const auto& a, const auto& b) {  // file order, as tomllib's dicts
      return std::make_pair(a.first->source().begin.line, a.first->source().begin.column) <
             std::make_pair(b.first->source().begin.line, b.first->source().begin.column);
    });
    py::dict d;
    for (const auto& [k, v] : items) d[py::str(std::string(k->str()))] = to_python(*v);
    return std::move(d);
  }
  if (auto a = n.as_array()) {
    py::list l;
    for (const auto& x : *a) l.append(to_python(x));
    return std::move(l);
  }
  if (auto b = n.as_boolean()) return py::bool_(b->get());
  if (auto i = n.as_integer()) return py::int_(i->get());
  if (auto f = n.as_floating_point()) return py::float_(f->get());
  if (auto s = n.as_string()) return py::str(s->get());
  std::ostringstream text;  // dates and times: their TOML text
  if (auto x = n.as_date()) text << *x;
  if (auto x = n.as_time()) text << *x;
  if (auto x = n.as_date_time()) text << *x;
  return py::str(text.str());
}

py::dict to_python(graspopt::LoadedScenario&& l, py::object description) {
  py::dict d;
  d["scenario"] = py::cast(std::move(l.scenario));
  py::dict solver;
  solver["threads"] = l.solver.threads;
  solver["epsilon"] = l.solver.epsilon;
  solver["exhaustive"] = l.solver.exhaustive;
  solver["subsample"] = l.solver.subsample;
  solver["seed"] = l.solver.seed;
  d["solver"] = solver;
  d["pivot"] = l.pivot ? py::cast(Eigen::Vector2d(l.pivot->head<2>())) : py::none();
  d["translation_grid"] = l.translation_grid;
  d["object_offset"] = l.object_offset;
  d["source"] = l.source;
  d["description"] = description.is_none() ? to_python(l.description) : description;
  return d;
}

std::vector<Eigen::Vector3d> rows(const Eigen::MatrixXd& m, const char* what) {
  std::vector<Eigen::Vector3d> out;
  for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(graspopt::lift_point(m.row(i).transpose(), what));
  return out;
}

std::vector<Eigen::Matrix4d> matrices(const std::vector<graspopt::Pose>& poses) {
  std::vector<Eigen::Matrix4d> out;
  for (const auto& p : poses) out.push_back(from_pose(p));
  return out;
}

}  // namespace

void wrap_scenario_file(py::module_& m) {
  // A core ScenarioError raises the Python class of graspopt.scenario_file, so
  // that it carries source, field and detail as attributes.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioError& e) {
      try {
        py::object cls = py::module_::import("graspopt.scenario_file").attr("ScenarioError");
        py::object err = cls(e.source(), e.field(), e.detail());
        PyErr_SetObject(cls.ptr(), err.ptr());
      } catch (py::error_already_set&) {
        PyErr_SetString(PyExc_ValueError, e.what());
      }
    }
  });

  m.def(
      "_load_scenario_file", [](const std::string& path) { return to_python(graspopt::load_scenario(path), py::none()); },
      py::arg("path"), "Read a scenario file: a dict of the scenario and what the file says beyond it.");
  m.def(
      "_parse_scenario",
      [](const std::string& text, const std::string& source, const std::string& default_name, const std::string& base_dir) {
        return to_python(graspopt::parse_scenario(text, source, default_name, base_dir), py::none());
      },
      py::arg("text"), py::arg("source") = "<string>", py::arg("default_name") = "scenario", py::arg("base_dir") = "");
  m.def(
      "_build_scenario",
      [](py::object description, const std::string& source, const std::string& default_name, const std::string& base_dir) {
        if (!PyDict_Check(description.ptr()))
          throw ScenarioError(source, "", "expected a table (a description dict), got " +
                                              py::str(description.get_type().attr("__name__")).cast<std::string>());
        Walk walk{source, {}};
        const toml::table table = to_table(description, "", walk);
        return to_python(graspopt::build_scenario(table, source, default_name, base_dir), description);
      },
      py::arg("description"), py::arg("source") = "<description>", py::arg("default_name") = "scenario",
      py::arg("base_dir") = "");

  // the generators (graspopt/generators.hpp)
  m.def("round_decimals", &graspopt::round_decimals, py::arg("x"), py::arg("decimals") = graspopt::kRoundDecimals,
        "Python's round(x, decimals), as the core rounds generated coordinates.");
  m.def("range_values", &graspopt::range_values, py::arg("min"), py::arg("max"), py::arg("step"),
        "min, min + step, ..., max, each rounded to 12 decimals.");
  m.def("side_candidates", &graspopt::side_candidates, py::arg("width"), py::arg("height"), py::arg("vertical") = 0,
        py::arg("horizontal") = 0, "Candidate points on a rectangle's vertical, then horizontal sides.");
  m.def(
      "per_edge_candidates",
      [](const Eigen::MatrixXd& vertices, int n) { return graspopt::per_edge_candidates(rows(vertices, "vertices"), n); },
      py::arg("vertices"), py::arg("per_edge"), "n candidate points on every edge of a polygon, inward normals.");
  m.def(
      "polygon_inertia",
      [](const Eigen::MatrixXd& vertices, double mass) { return graspopt::polygon_inertia(rows(vertices, "vertices"), mass); },
      py::arg("vertices"), py::arg("mass"), "A uniform lamina's inertia tensor about the object frame's origin.");
  m.def(
      "rotation_workspace",
      [](const Eigen::VectorXd& about, const std::vector<double>& angles) {
        return matrices(graspopt::rotation_workspace(graspopt::lift_point(about, "about"), angles));
      },
      py::arg("about"), py::arg("angles"), "The object rotated about a fixed point by each angle (4x4 poses).");
  m.def(
      "translation_workspace",
      [](const std::vector<double>& xs, const std::vector<double>& ys, double theta) {
        return matrices(graspopt::translation_workspace(xs, ys, theta));
      },
      py::arg("x"), py::arg("y"), py::arg("theta") = 0.0, "The object translated by every (dx, dy), dx outer (4x4 poses).");
  m.def(
      "rotation_accelerations",
      [](const std::vector<Eigen::Matrix4d>& poses, const Eigen::VectorXd& about, const std::vector<double>& alphas) {
        std::vector<graspopt::Pose> p;
        for (const auto& x : poses) p.push_back(to_pose(x));
        return graspopt::rotation_accelerations(p, graspopt::lift_point(about, "about"), alphas);
      },
      py::arg("poses"), py::arg("about"), py::arg("angular_accelerations"),
      "RAS vertices of rotations about a fixed point, per pose.");
  m.def(
      "half_circle_wrenches",
      [](double radius, int count, double mass, std::optional<Eigen::VectorXd> gravity) {
        std::optional<Eigen::Vector3d> g;
        if (gravity) g = graspopt::lift_point(*gravity, "gravity");
        return graspopt::half_circle_wrenches(radius, count, mass, g);
      },
      py::arg("radius"), py::arg("count"), py::arg("mass"), py::arg("gravity") = std::nullopt,
      "REFS vertices on the upward half circle, gravity -w/m by default.");
  m.def(
      "with_palm_accelerations",
      [](const std::vector<std::vector<graspopt::WrenchVertex>>& wrenches, const std::vector<Eigen::VectorXd>& accelerations,
         double mass, int wrench_dim) {
        std::vector<Eigen::Vector3d> a;
        for (size_t h = 0; h < accelerations.size(); ++h)
          a.push_back(graspopt::lift_point(accelerations[h], "accelerations[" + std::to_string(h) + "]"));
        return graspopt::with_palm_accelerations(wrenches, a, mass, wrench_dim);
      },
      py::arg("wrenches"), py::arg("accelerations"), py::arg("mass"), py::arg("wrench_dim"),
      "The REFS (per pose) with every palm acceleration a_h (hand frame, m/s^2): each vertex (w, g) becomes\n"
      "(w + m (a_h, 0), g - a_h), vertex xi |H| + h: the arm's acceleration of the hand as a fictitious gravity.");
  m.def(
      "spaced_base",
      [](int fingers, double spacing) {
        const graspopt::SpacedBase b = graspopt::spaced_base(fingers, spacing);
        return py::make_tuple(matrices(b.mounts), py::make_tuple(b.segment.first, b.segment.second));
      },
      py::arg("fingers"), py::arg("spacing"), "Mounts of first joints spacing apart on the base, and the base segment.");
}

}  // namespace graspopt_python
