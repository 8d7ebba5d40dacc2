// Python bindings of the scenario, step 1, Subproblem 1 and the search.
#include "graspopt/diagnose.hpp"
#include "graspopt/parallel.hpp"
#include "graspopt/search.hpp"
#include "mesh_cast.hpp"
#include "pose_cast.hpp"

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>

namespace py = pybind11;
using namespace graspopt;

namespace graspopt_python {
namespace {

// A thread count from any Python integer (numpy's too): one beyond the core's
// range is a ValueError naming it, not pybind11's TypeError.
int thread_count(const py::object& v) {
  if (PyBool_Check(v.ptr()) || !PyIndex_Check(v.ptr())) throw py::type_error("threads: expected an integer");
  const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()));
  if (!i) throw py::error_already_set();
  int overflow = 0;
  const long long n = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow || n < 0 || n > kMaxThreads)
    throw std::invalid_argument("threads: expected 0 (every core) to " + std::to_string(kMaxThreads) + ", got " +
                                py::str(i).cast<std::string>());
  return static_cast<int>(n);
}

py::dict stats_dict(const SearchStats& s) {
  py::dict d;
  d["candidates"] = s.candidates;
  d["feasible"] = s.feasible;
  d["enveloping"] = s.enveloping;
  d["rejected"] = s.rejected;
  d["lp_solves"] = s.lp_solves;
  d["eliminated"] = s.eliminated;
  d["lp_infeasible"] = s.lp_infeasible;
  d["seconds"] = s.seconds;
  d["step1_seconds"] = s.step1_seconds;
  d["search_seconds"] = s.search_seconds;
  d["refine_seconds"] = s.refine_seconds;
  d["threads"] = s.threads;
  d["method"] = to_string(s.method);
  return d;
}

// A search's ρ, or None when it has no grasp (infeasible, or stopped before one).
py::object optional_rho(const SearchResult& r) {
  return r.optimum_index >= 0 ? py::object(py::float_(r.rho)) : py::object(py::none());
}

}  // namespace

void wrap_search(py::module_& m) {
  py::class_<Hand>(m, "Hand", "Fingers on one rigid base; mounts and base segments relative to the base point.")
      .def(py::init([](std::vector<Finger> fingers, std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> segs) {
             Hand h;
             h.fingers = std::move(fingers);
             for (const auto& s : segs)
               h.base_segments.emplace_back(lift_point(s.first, "base_segments"), lift_point(s.second, "base_segments"));
             return h;
           }),
           py::arg("fingers"), py::arg("base_segments") = std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>>{})
      .def_readonly("fingers", &Hand::fingers)
      .def_readonly("base_segments", &Hand::base_segments);

  py::class_<WrenchVertex>(m, "WrenchVertex", "A REFS vertex w_d and the gravity g̃ it counteracts.")
      .def(py::init([](const Eigen::VectorXd& w, const Eigen::VectorXd& g) {
             return WrenchVertex{w, lift_point(g, "gravity")};
           }),
           py::arg("wrench"), py::arg("gravity"))
      .def_readonly("wrench", &WrenchVertex::wrench)
      .def_readonly("gravity", &WrenchVertex::gravity);

  py::class_<RequiredSets>(m, "RequiredSets", "RAS and REFS vertex lists, one list per pose.")
      .def(py::init([](std::vector<std::vector<Eigen::VectorXd>> a, std::vector<std::vector<WrenchVertex>> w) {
             return RequiredSets{std::move(a), std::move(w)};
           }),
           py::arg("accelerations"), py::arg("wrenches"))
      .def_readonly("accelerations", &RequiredSets::accelerations)
      .def_readonly("wrenches", &RequiredSets::wrenches);

  py::class_<SearchSpace>(m, "SearchSpace", "Candidate base positions and step 1's tolerances.")
      .def(py::init([](const Eigen::MatrixXd& bases, int nx, int ny, double delta, double touch) {
             if (nx < 0 || ny < 0)
               throw std::invalid_argument(std::string(nx < 0 ? "grid_nx" : "grid_ny") +
                                           ": expected a non-negative grid size (0: not a grid), got " +
                                           std::to_string(nx < 0 ? nx : ny));
             SearchSpace s;
             for (Eigen::Index i = 0; i < bases.rows(); ++i)
               s.bases.push_back(lift_point(bases.row(i).transpose(), "bases"));
             s.grid_nx = nx;
             s.grid_ny = ny;
             s.enveloping_tolerance = delta;
             s.touch_tolerance = touch;
             return s;
           }),
           py::arg("bases"), py::arg("grid_nx") = 0, py::arg("grid_ny") = 0, py::arg("enveloping_tolerance") = 0.001,
           py::arg("touch_tolerance") = 1e-9)
      .def_property_readonly("bases",
                             [](const SearchSpace& s) {
                               Eigen::MatrixXd b(static_cast<Eigen::Index>(s.bases.size()), 3);
                               for (size_t i = 0; i < s.bases.size(); ++i) b.row(static_cast<Eigen::Index>(i)) = s.bases[i];
                               return b;
                             })
      .def_readonly("rotations", &SearchSpace::rotations,
                    "Per base, the palm's orientation (3×3); empty: every palm unturned (planar: always empty).")
      .def(
          "palm",
          [](const SearchSpace& s, long b) {
            if (b < 0 || static_cast<size_t>(b) >= s.bases.size())
              throw py::index_error("palm: base " + std::to_string(b) + " is not one of the " +
                                    std::to_string(s.bases.size()) + " bases");
            return from_pose(s.palm(static_cast<size_t>(b)));
          },
          py::arg("base"), "Base b's palm pose (4×4): its position, turned by its rotation.")
      .def_readonly("grid_nx", &SearchSpace::grid_nx)
      .def_readonly("grid_ny", &SearchSpace::grid_ny)
      .def_readonly("enveloping_tolerance", &SearchSpace::enveloping_tolerance)
      .def_readonly("touch_tolerance", &SearchSpace::touch_tolerance);

  py::class_<Candidate>(m, "Candidate", "A candidate grasp: base position and one candidate point per finger.")
      .def(py::init([](const Eigen::VectorXd& base, std::vector<int> points, const Eigen::Matrix3d& rotation) {
             // the same checks as a pose's rotation block (a spatial palm's orientation)
             Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
             m.topLeftCorner<3, 3>() = rotation;
             to_pose(m);
             return Candidate{lift_point(base, "base"), std::move(points), rotation};
           }),
           py::arg("base"), py::arg("points"), py::arg("rotation") = Eigen::Matrix3d::Identity())
      .def_readonly("base", &Candidate::base, "the base (palm) position, hand frame (m)")
      .def_readonly("points", &Candidate::points, "per finger, the index of its candidate contact point")
      .def_readonly("rotation", &Candidate::rotation, "The palm's orientation (spatial; the identity in the plane).")
      .def_property_readonly("palm", [](const Candidate& c) { return from_pose(c.palm()); },
                             "The palm pose (4×4): base turned by rotation.")
      .def("__repr__", [](const Candidate& c) {
        std::string p;
        for (int i : c.points) p += (p.empty() ? "" : ", ") + std::to_string(i);
        return "Candidate(base=(" + std::to_string(c.base.x()) + ", " + std::to_string(c.base.y()) + "), points=[" + p + "])";
      });

  py::enum_<Objective>(m, "Objective", "What Subproblem 2 minimises at a vertex.")
      .value("MAX_TORQUE", Objective::MaxTorque, "max_k |τ_k| (N m): the paper's")
      .value("MAX_TORQUE_RATIO", Objective::MaxTorqueRatio, "max_k |τ_k| / τ_max,k")
      .def_property_readonly("label", [](Objective o) { return std::string(to_string(o)); });

  py::class_<Obstacle>(m, "Obstacle", "A static obstacle of the scene (a scenario file's [[obstacles]]).")
      .def_property_readonly("shape", [](const Obstacle& o) { return std::string(to_string(o.kind)); },
                             "\"plane\", \"box\" or \"mesh\"")
      .def_property_readonly("frame", [](const Obstacle& o) { return std::string(to_string(o.frame)); },
                             "\"world\" (fixed: the frame of the palm placements and the poses) or \"object\" (Σ_O, moving with the object)")
      .def_readonly("point", &Obstacle::point, "plane: a point on it")
      .def_readonly("normal", &Obstacle::normal, "plane: the unit normal pointing to the free side")
      .def_readonly("size", &Obstacle::size, "box: side lengths")
      .def_property_readonly("pose", [](const Obstacle& o) { return from_pose(o.pose); }, "box, mesh: its pose in its frame (4x4)")
      .def_readonly("file", &Obstacle::file, "mesh: the file it was read from")
      .def_property_readonly(
          "surface", [](const Obstacle& o) { return o.surface.triangles.empty() ? py::object(py::none()) : py::object(from_mesh(o.surface)); },
          "mesh: (vertices, triangles) in its own frame, before `pose`; None for a plane or a box");

  py::class_<Scenario>(m, "Scenario", "Everything a search needs (validated on construction).")
      .def(py::init([](std::string name, Space space, Hand hand, Object object, std::vector<Eigen::Matrix4d> poses,
                       RequiredSets sets, SearchSpace search, ConeModel cones, const Eigen::Matrix4d& reference_pose,
                       std::optional<Candidate> reference, Objective objective) {
             Scenario s;
             s.name = std::move(name);
             s.space = space;
             s.hand = std::move(hand);
             s.object = std::move(object);
             for (const auto& p : poses) s.poses.push_back(to_pose(p));
             s.sets = std::move(sets);
             s.search = std::move(search);
             s.cones = cones;
             s.reference_pose = to_pose(reference_pose);
             s.reference = std::move(reference);
             s.objective = objective;
             validate(s);
             return s;
           }),
           py::arg("name"), py::arg("space"), py::arg("hand"), py::arg("object"), py::arg("poses"), py::arg("sets"),
           py::arg("search"), py::arg("cones") = ConeModel{}, py::arg("reference_pose") = Eigen::Matrix4d::Identity(),
           py::arg("reference") = std::nullopt, py::arg("objective") = Objective::MaxTorque)
      .def_readonly("name", &Scenario::name, "the scenario's name")
      .def_readonly("space", &Scenario::space, "Space.PLANAR or Space.SPATIAL")
      .def_readonly("hand", &Scenario::hand, "the hand: fingers, base segments, URDF model")
      .def_readonly("object", &Scenario::object, "the object: shape, mass, inertia, friction, candidate points")
      .def_property_readonly("poses",
                             [](const Scenario& s) {
                               std::vector<Eigen::Matrix4d> out;
                               for (const auto& p : s.poses) out.push_back(p.matrix());
                               return out;
                             }, "S_B: the object's poses (4x4, hand frame)")
      .def_property_readonly("reference_pose", [](const Scenario& s) { return from_pose(s.reference_pose); }, "B_r: the pose at which contacts are chosen (4x4)")
      .def_readonly("sets", &Scenario::sets, "RAS and REFS: the required accelerations and wrenches, per pose")
      .def_readonly("search", &Scenario::search, "S_C: base positions (and palm rotations) to search")
      .def_readonly("cones", &Scenario::cones, "how spatial friction cones are linearised (sides, approximation)")
      .def_readonly("objective", &Scenario::objective, "Objective.MAX_TORQUE or Objective.MAX_TORQUE_RATIO")
      .def_property_readonly("torque_limits", &objective_torque_limits,
                             "τ_max per joint (fingers in order) when the objective is MAX_TORQUE_RATIO; empty otherwise")
      .def_readonly("reference", &Scenario::reference, "a reference grasp to compare with, or None")
      .def_readonly("obstacles", &Scenario::obstacles, "the static obstacles (Obstacle each; [] when none)")
      .def_property_readonly("candidate_count", &count_candidates, "the number of candidates in S_C (bases x ordered tuples of distinct points)")
      .def("candidate_at", &candidate_at, py::arg("index"), "The candidate with this index in the fixed order.")
      .def(
          "with_cone_approximation",
          [](const Scenario& s, ConeApproximation approximation) {
            if (s.space != Space::Spatial)
              throw std::invalid_argument("with_cone_approximation: a planar scenario's friction cones are exact");
            Scenario out = s;
            out.cones.approximation = approximation;
            return out;
          },
          py::arg("approximation"), "A copy with every friction cone replaced by the other m-sided pyramid (spatial).");

  py::class_<FingerPose>(m, "FingerPose", "One finger at one pose: joints, link points, contacts, mechanics.")
      .def_property_readonly("q", [](const FingerPose& f) { return Eigen::VectorXd(f.q); }, "joint angles (rad)")
      .def_property_readonly("points", [](const FingerPose& f) { return Eigen::MatrixXd(f.points.transpose()); },
                             "One row per point: the joint origins, then the fingertip.")
      .def_property_readonly("enveloping",
                             [](const FingerPose& f) {
                               return std::vector<int>(f.enveloping.data(), f.enveloping.data() + f.enveloping.size());
                             }, "per link, the object vertex it envelops, or -1")
      .def_property_readonly("contacts",
                             [](const FingerPose& f) { return f.state ? f.state->contacts : std::vector<Contact>{}; }, "its contacts: the fingertip first, then enveloping ones")
      .def_property_readonly(
          "state", [](const FingerPose& f) { return f.state.get(); }, py::return_value_policy::reference_internal,
          "Its mechanics (None where they were not worked out).");
  py::class_<FingerTrack>(m, "FingerTrack", "One finger at B_r and at every pose.")
      .def_property_readonly("rejection", [](const FingerTrack& t) { return std::string(to_string(t.rejection)); }, "step 1's rule that rejected it (\"none\" when feasible)")
      .def_readonly("failed_pose", &FingerTrack::failed_pose, "the pose where it first failed (-1: at B_r)")
      .def_readonly("reference", &FingerTrack::reference, "the finger at B_r (a FingerPose)")
      .def_readonly("poses", &FingerTrack::poses, "the finger at every pose of S_B (FingerPose each; empty when rejected)")
      .def_property_readonly("feasible", &FingerTrack::feasible, "True when it passed step 1 at B_r and every pose")
      .def_property_readonly("enveloping", &FingerTrack::enveloping, "True when a link envelops the object");

  py::class_<Evaluation>(m, "Evaluation", "Step 1 and Subproblem 1 of one candidate.")
      .def_readonly("candidate", &Evaluation::candidate, "the candidate evaluated")
      .def_readonly("feasible", &Evaluation::feasible, "True when step 1 passes and every vertex LP has a solution")
      .def_readonly("reason", &Evaluation::reason, "why not feasible (\"\" when feasible)", "why not feasible (\"\" when feasible)")
      .def_property_readonly("rejection", [](const Evaluation& e) { return std::string(to_string(e.rejection)); }, "step 1's rule that rejected it (\"none\" when it passed)", "step 1's rule that rejected it (\"none\" when it passed)")
      .def_property_readonly("rho", [](const Evaluation& e) { return e.feasible ? py::object(py::float_(e.result.rho)) : py::none(); }, "ρ_C, the largest joint torque it needs over every vertex (None when infeasible)")
      .def_property_readonly("worst", [](const Evaluation& e) {
        return py::make_tuple(e.result.worst.pose, e.result.worst.acceleration, e.result.worst.wrench);
      }, "(pose, acceleration vertex, wrench vertex) attaining ρ_C")
      .def_property_readonly("torques", [](const Evaluation& e) { return e.result.at_worst.tau; }, "τ at the worst vertex, every joint in finger order (canonical: least Σ|τ|)")
      .def_property_readonly("forces", [](const Evaluation& e) { return e.result.at_worst.force; }, "contact forces at the worst vertex, every contact in finger order")
      .def_property_readonly("lp_solves", [](const Evaluation& e) { return e.result.lp_solves; }, "vertex LPs solved")
      .def_readonly("values", &Evaluation::values, "φ of every [pose][RAS vertex][REFS vertex], flattened (NaN: infeasible).")
      .def(
          "values_by_pose",
          [](const Evaluation& e, const Scenario& s) -> py::object {
            // The counts per pose live in the scenario, not in the evaluation.
            const auto& a = s.sets.accelerations;
            const auto& w = s.sets.wrenches;
            if (e.values.empty()) return py::none();  // not swept (infeasible at step 1)
            size_t total = 0;
            bool equal = true;
            for (size_t p = 0; p < a.size(); ++p) {
              total += a[p].size() * w[p].size();
              equal = equal && a[p].size() == a[0].size() && w[p].size() == w[0].size();
            }
            if (total != e.values.size())
              throw std::invalid_argument("scenario: its sets have " + std::to_string(total) + " vertex pairs, the "
                                          "evaluation " + std::to_string(e.values.size()) + " values");
            if (equal && !a.empty())
              return py::array_t<double>(std::vector<py::ssize_t>{py::ssize_t(a.size()), py::ssize_t(a[0].size()), py::ssize_t(w[0].size())},
                                         e.values.data());
            py::list per;
            const double* v = e.values.data();
            for (size_t p = 0; p < a.size(); v += a[p].size() * w[p].size(), ++p)
              per.append(py::array_t<double>(std::vector<py::ssize_t>{py::ssize_t(a[p].size()), py::ssize_t(w[p].size())}, v));
            return per;
          },
          py::arg("scenario"),
          "The values as a (poses, RAS vertices, REFS vertices) array, or a list of one 2-D array per pose when the "
          "counts differ between poses; None when nothing was swept.")
      .def_readonly("fingers", &Evaluation::fingers, "per finger, its FingerTrack (at B_r and every pose)")
      .def_property_readonly("enveloping", &Evaluation::enveloping, "True when some link envelops the object");

  py::class_<SearchResult>(m, "SearchResult", "The answer to eq. (13).")
      .def_property_readonly("status", [](const SearchResult& r) { return std::string(to_string(r.status)); },
                             "\"optimal\", \"infeasible\", \"stopped\" (the time limit) or \"interrupted\" "
                             "(the progress callback or Ctrl-C).")
      .def_readonly("reason", &SearchResult::reason, "why not optimal (\"\" when optimal)", "why not optimal (\"\" when optimal)")
      .def_property_readonly("rho", &optional_rho, "ρ of the optimum (None when none was solved)")  // stopped or interrupted: the best found so far
      .def_property_readonly(
          "lower_bound",
          [](const SearchResult& r) {
            return std::isnan(r.lower_bound) ? py::none() : py::object(py::float_(r.lower_bound));
          },
          "A proven lower bound on the optimum rho (rho itself when optimal; None when stopped before every "
          "candidate had one, or infeasible).")
      .def_readonly("optimum_index", &SearchResult::optimum_index, "the optimum's candidate index (-1: none)")
      .def_readonly("optimum", &SearchResult::optimum, "the optimum's Evaluation (None when none)")
      .def_readonly("top", &SearchResult::top, "The `top` best candidates, best first, each evaluated.")
      .def_readonly("top_index", &SearchResult::top_index, "the k best candidates' indices, best first (top=k)")
      .def_property_readonly(
          "base_best",
          [](const SearchResult& r) -> py::object {
            if (r.base_best.empty()) return py::none();
            return py::cast(r.base_best);
          },
          "With per_base=True: per base of the search space, the least rho_C of its candidates (NaN: none); else None.")
      .def_property_readonly(
          "values",
          [](const SearchResult& r) -> py::object {
            if (r.values.empty()) return py::none();
            const py::ssize_t n = static_cast<py::ssize_t>(r.values.size());
            py::array_t<long long> index(n);
            py::array_t<double> value(n);
            py::list kind;
            auto ix = index.mutable_unchecked<1>();
            auto vx = value.mutable_unchecked<1>();
            for (py::ssize_t i = 0; i < n; ++i) {
              ix(i) = r.values[static_cast<size_t>(i)].index;
              vx(i) = r.values[static_cast<size_t>(i)].value;
              kind.append(to_string(r.values[static_cast<size_t>(i)].kind));
            }
            py::dict d;
            d["index"] = index;
            d["value"] = value;
            d["kind"] = kind;
            return std::move(d);
          },
          "With keep_values=True: every feasible candidate (dict of index, value, kind: \"exact\" "
          "(value is rho_C), \"lower_bound\" (rho_C >= value), \"infeasible\", \"unknown\"); else None.")
      .def_property_readonly("stats", [](const SearchResult& r) { return stats_dict(r.stats); }, "counts and times (dict): candidates, feasible, rejected, LPs, seconds");

  m.def(
      "diagnose",
      [](const Scenario& s, int examples, bool count_candidates) {
        Step1Diagnosis d;
        {
          py::gil_scoped_release release;
          d = diagnose_step1(s, examples, count_candidates);
        }
        py::dict tracks, candidates;
        for (size_t r = 0; r < kRejectionKinds; ++r) {
          const char* name = to_string(static_cast<Rejection>(r));
          tracks[name] = d.tracks[r];
          if (count_candidates) candidates[name] = d.candidates[r];
        }
        py::list examples_out;
        for (const Step1Example& e : d.examples) {
          py::dict x;
          x["rule"] = to_string(e.rule);
          x["base"] = e.base;
          x["finger"] = e.finger;
          x["points"] = e.points;
          x["pose"] = e.pose;
          x["detail"] = e.detail;
          examples_out.append(x);
        }
        py::dict out;
        out["bases"] = d.bases;
        out["bases_touching"] = d.bases_touching;
        out["bases_blocked"] = d.bases_blocked;
        out["tracks"] = tracks;
        out["candidates"] = count_candidates ? py::object(candidates) : py::none();
        out["examples"] = examples_out;
        return out;
      },
      py::arg("scenario"), py::arg("examples") = 3, py::arg("count_candidates") = true,
      "Step 1 counted rule by rule: why candidates fail. tracks[rule][finger][pose + 1] counts finger tracks "
      "(base clear of the object x candidate point) first failing that rule at that pose (column 0: B_r; "
      "tracks['none'][finger][0]: feasible tracks); candidates[rule]: candidates first failing it; "
      "examples: a few failures per rule (finger -1: the base's or the pair's rule; pose -1: B_r).");
  py::class_<BracketResult>(m, "BracketResult",
                            "A spatial scenario solved with the inscribed and the circumscribed m-sided pyramid: "
                            "upper = ρ_in ≥ ρ_exact ≥ lower = ρ_out.")
      .def_readonly("inscribed", &BracketResult::inscribed, "The search with inscribed pyramids (safe for the real cone).")
      .def_readonly("circumscribed", &BracketResult::circumscribed, "The search with circumscribed pyramids.")
      .def_property_readonly("upper", [](const BracketResult& b) { return optional_rho(b.inscribed); }, "ρ under the inscribed pyramid (≥ ρ_exact)")
      .def_property_readonly("lower", [](const BracketResult& b) { return optional_rho(b.circumscribed); }, "ρ under the circumscribed pyramid (≤ ρ_exact)")
      .def_property_readonly("width", [](const BracketResult& b) {
        const py::object up = optional_rho(b.inscribed), low = optional_rho(b.circumscribed);
        return up.is_none() || low.is_none() ? py::object(py::none())
                                              : py::object(py::float_(b.upper() - b.lower()));
      }, "upper − lower");
  m.def(
      "solve_bracket",
      [](const Scenario& s, const py::object& threads, bool exhaustive, double epsilon, double time_limit) {
        SearchOptions o;
        o.threads = thread_count(threads);
        o.exhaustive = exhaustive;
        o.epsilon = epsilon;
        o.time_limit = time_limit;
        py::gil_scoped_release release;
        return solve_bracket(s, o);
      },
      py::arg("scenario"), py::arg("threads") = 1, py::arg("exhaustive") = false, py::arg("epsilon") = SearchOptions{}.epsilon,
      py::arg("time_limit") = 0.0,
      "Solve a spatial scenario twice, with inscribed and circumscribed pyramids (C++ solve_bracket): "
      "ρ_in ≥ ρ_exact ≥ ρ_out. ValueError for a planar scenario (its cones are exact).");
  m.def("evaluate",
        [](const Scenario& s, const Candidate& c, const py::object& threads) {
          const int n = thread_count(threads);
          py::gil_scoped_release release;
          return evaluate(s, c, n);
        },
        py::arg("scenario"), py::arg("candidate"), py::arg("threads") = 1,
        "Step 1 and Subproblem 1 of one candidate (its poses swept on `threads` threads, 0: every core).");
  m.def(
      "solve",
      [](const Scenario& s, const py::object& threads, bool exhaustive, double epsilon, long subsample,
         std::uint64_t seed, std::optional<py::function> progress, int top, bool keep_values, bool per_base,
         double time_limit) {
        SearchOptions o;
        o.time_limit = time_limit;
        o.per_base = per_base;
        o.top = top;
        o.keep_values = keep_values;
        o.threads = thread_count(threads);
        o.exhaustive = exhaustive;
        o.epsilon = epsilon;
        o.subsample = subsample;
        o.seed = seed;
        // Ctrl-C: the progress hook checks Python's signals and stops the
        // search cleanly; the KeyboardInterrupt is raised once it returned.
        bool python_error = false;
        py::object saved_type, saved_value, saved_trace;
        // A callback of four positional parameters also hears the phases
        // before the search proper (step 1, the probe) and their names; one
        // of three hears the search's phase only, as before.
        bool with_phase = false;
        if (progress) {
          try {
            const py::object kinds = py::module_::import("inspect").attr("Parameter");
            int positional = 0;
            for (const auto& item : py::module_::import("inspect").attr("signature")(*progress).attr("parameters").attr("values")()) {
              const py::object kind = item.attr("kind");
              if (kind.equal(kinds.attr("VAR_POSITIONAL"))) positional += 4;
              if (kind.equal(kinds.attr("POSITIONAL_ONLY")) || kind.equal(kinds.attr("POSITIONAL_OR_KEYWORD"))) ++positional;
            }
            with_phase = positional >= 4;
          } catch (py::error_already_set&) {  // no signature to read (a builtin): three arguments
          }
        }
        o.progress = [&](const Progress& p) {
          py::gil_scoped_acquire gil;
          try {
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
            const bool search_phase = std::string(p.phase) == "search";
            if (progress && (with_phase || search_phase)) {
              py::object keep = with_phase ? (*progress)(p.done, p.total, p.incumbent, p.phase)
                                           : (*progress)(p.done, p.total, p.incumbent);
              if (!keep.is_none() && !py::bool_(keep).cast<bool>()) return false;  // any falsy value stops
            }
          } catch (py::error_already_set& e) {
            python_error = true;
            e.restore();
            return false;
          }
          return true;
        };
        SearchResult r;
        {
          py::gil_scoped_release release;
          r = solve(s, o);
        }
        if (python_error) throw py::error_already_set();
        return r;
      },
      py::arg("scenario"), py::arg("threads") = 0, py::arg("exhaustive") = false, py::arg("epsilon") = 1e-9,
      py::arg("subsample") = 0, py::arg("seed") = 0, py::arg("progress") = std::nullopt, py::arg("top") = 1,
      py::arg("keep_values") = false, py::arg("per_base") = false, py::arg("time_limit") = 0.0,
      "Solve eq. (13): the branch and bound (or exhaustive search) over the candidates. time_limit > 0: stop "
      "after that many seconds (status \"stopped\": rho and optimum the best found so far, lower_bound proven).");
}

}  // namespace graspopt_python
