// Python bindings of the hand as one thing (HandModel, load_hand), collision
// shapes and queries, and load_mesh. Arrays in and out are numpy; poses 4×4.
#include "graspopt/collision.hpp"
#include "graspopt/hand_model.hpp"
#include "graspopt/mesh.hpp"
#include "graspopt/scenario.hpp"
#include "graspopt/shape_triangles.hpp"
#include "mesh_cast.hpp"
#include "pose_cast.hpp"

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <type_traits>

namespace py = pybind11;
using namespace graspopt;

namespace graspopt_python {
namespace {

const Eigen::Matrix4d kIdentity = Eigen::Matrix4d::Identity();

// `value` as a T, or a TypeError naming the key (pybind11's own cast_error is a RuntimeError).
template <class T>
T typed(const py::handle& value, const std::string& at, const char* expected) {
  try {
    if constexpr (std::is_same_v<T, py::dict>) {  // a cast to dict would call dict(value): no conversions here
      if (!py::isinstance<py::dict>(value)) throw py::cast_error();
    }
    return value.cast<T>();
  } catch (const py::cast_error&) {
    throw py::type_error(at + ": expected " + expected + ", got " +
                         py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
  }
}

// {"tip": ..., "name": ..., "contact": {"centre": [...], "radius": r}, "rest": [...]}, or just the tip's name.
FingerSpec finger_spec(const py::handle& item, size_t i) {
  const std::string at = "fingers[" + std::to_string(i) + "]";
  if (py::isinstance<py::str>(item)) return FingerSpec{item.cast<std::string>(), {}, std::nullopt};
  if (!py::isinstance<py::dict>(item))
    throw py::type_error(at + ": expected a dict {\"tip\": ..., \"contact\": ..., \"rest\": ...} or a tip link's name");
  const py::dict d = item.cast<py::dict>();
  for (const auto& kv : d) {
    const std::string key = py::str(kv.first);
    if (key != "tip" && key != "name" && key != "contact" && key != "rest")
      throw py::value_error(at + "." + key + ": unknown key (expected tip, name, contact, rest)");
  }
  if (!d.contains("tip")) throw py::value_error(at + ".tip: missing (the tip link's name)");
  FingerSpec spec{typed<std::string>(d["tip"], at + ".tip", "the tip link's name (a str)"), {}, std::nullopt};
  if (d.contains("contact") && !d["contact"].is_none()) {
    const auto c = typed<py::dict>(d["contact"], at + ".contact", "a dict {\"centre\": ..., \"radius\": ...}");
    for (const auto& kv : c) {
      const std::string key = py::str(kv.first);
      if (key != "centre" && key != "radius" && key != "shape")
        throw py::value_error(at + ".contact." + key + ": unknown key (expected centre, radius, shape)");
    }
    if (c.contains("centre")) spec.contact.centre = typed<Eigen::Vector3d>(c["centre"], at + ".contact.centre", "3 numbers");
    if (c.contains("radius")) spec.contact.radius = typed<double>(c["radius"], at + ".contact.radius", "a number");
    if (c.contains("shape") && !c["shape"].is_none()) {  // the tip link's <collision> index, or a <collision> name
      const py::handle v = c["shape"];
      if (py::isinstance<py::str>(v))
        spec.contact.shape = v.cast<std::string>();
      else if (py::isinstance<py::int_>(v) && !py::isinstance<py::bool_>(v)) {
        const long k = v.cast<long>();
        if (k < 0 || k > (1L << 20)) throw py::value_error(at + ".contact.shape: expected an index >= 0, got " + std::to_string(k));
        spec.contact.shape = static_cast<int>(k);
      } else {
        throw py::type_error(at + ".contact.shape: expected the tip link's <collision> index (an int) or a <collision> "
                             "name (a str), got " + py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>());
      }
    }
  }
  if (d.contains("name") && !d["name"].is_none()) spec.name = typed<std::string>(d["name"], at + ".name", "a str");
  if (d.contains("rest") && !d["rest"].is_none()) spec.rest = typed<Eigen::VectorXd>(d["rest"], at + ".rest", "a list of joint angles");
  return spec;
}

// An object given as one Shape or a list of them.
std::vector<Shape> object_shapes(const py::handle& object) {
  if (py::isinstance<Shape>(object)) return {object.cast<Shape>()};
  return typed<std::vector<Shape>>(object, "object", "a Shape or a list of Shapes");
}

Eigen::MatrixXd rows(const Eigen::Matrix3Xd& points) { return points.transpose(); }

TriangleMesh mesh_from(const Eigen::MatrixXd& vertices, const Eigen::MatrixXi& triangles) {
  if (vertices.cols() != 3 || triangles.cols() != 3)
    throw std::invalid_argument("mesh: expected vertices N x 3 and triangles M x 3");
  TriangleMesh m;
  for (Eigen::Index i = 0; i < vertices.rows(); ++i) m.vertices.push_back(vertices.row(i).transpose());
  for (Eigen::Index i = 0; i < triangles.rows(); ++i) m.triangles.push_back(triangles.row(i).transpose());
  return m;
}

}  // namespace

void wrap_hand(py::module_& m) {
  m.def(
      "load_mesh",
      [](const std::string& path, const Eigen::Vector3d& scale) {
        const TriangleMesh mesh = load_mesh(path, scale);
        Eigen::MatrixXd v(static_cast<Eigen::Index>(mesh.vertices.size()), 3);
        Eigen::MatrixXi t(static_cast<Eigen::Index>(mesh.triangles.size()), 3);
        for (size_t i = 0; i < mesh.vertices.size(); ++i) v.row(static_cast<Eigen::Index>(i)) = mesh.vertices[i];
        for (size_t i = 0; i < mesh.triangles.size(); ++i) t.row(static_cast<Eigen::Index>(i)) = mesh.triangles[i];
        return py::make_tuple(v, t);
      },
      py::arg("path"), py::arg("scale") = Eigen::Vector3d::Ones(),
      "Every mesh of a file (assimp) merged: (vertices N x 3, triangles M x 3).");

  py::class_<Shape> shape(m, "Shape", "One collision solid at a pose in its carrier's frame (FCL).");
  py::enum_<Shape::Kind>(shape, "Kind")
      .value("BOX", Shape::Kind::Box)
      .value("SPHERE", Shape::Kind::Sphere)
      .value("CYLINDER", Shape::Kind::Cylinder)
      .value("CAPSULE", Shape::Kind::Capsule)
      .value("MESH", Shape::Kind::Mesh)
      .value("FCL", Shape::Kind::Fcl);
  shape
      .def_static(
          "box", [](const Eigen::Vector3d& sides, const Eigen::Matrix4d& pose) { return Shape::box(sides, to_pose(pose)); },
          py::arg("sides"), py::arg("pose") = kIdentity, "Side lengths along x, y, z, centred.")
      .def_static(
          "sphere", [](double r, const Eigen::Matrix4d& pose) { return Shape::sphere(r, to_pose(pose)); },
          py::arg("radius"), py::arg("pose") = kIdentity)
      .def_static(
          "cylinder",
          [](double r, double l, const Eigen::Matrix4d& pose) { return Shape::cylinder(r, l, to_pose(pose)); },
          py::arg("radius"), py::arg("length"), py::arg("pose") = kIdentity, "Axis z, centred.")
      .def_static(
          "capsule",
          [](double r, double l, const Eigen::Matrix4d& pose) { return Shape::capsule(r, l, to_pose(pose)); },
          py::arg("radius"), py::arg("length"), py::arg("pose") = kIdentity, "Axis z, centred; length between the end centres.")
      .def_static(
          "mesh",
          [](const Eigen::MatrixXd& v, const Eigen::MatrixXi& t, const Eigen::Matrix4d& pose) {
            return Shape::mesh(mesh_from(v, t), to_pose(pose));
          },
          py::arg("vertices"), py::arg("triangles"), py::arg("pose") = kIdentity, "A triangle surface.")
      .def_property_readonly(
          "triangles",
          [](const Shape& s) -> py::object {
            const auto mesh = shape_triangles(s);
            return mesh ? py::object(graspopt_python::from_mesh(*mesh)) : py::object(py::none());
          },
          "A mesh's (vertices n x 3, triangles k x 3) in its own frame (its pose not applied); None for other kinds.")
      .def_property_readonly("kind", &Shape::kind)
      .def_property_readonly("pose", [](const Shape& s) { return from_pose(s.pose()); })
      .def_property_readonly("link", [](const Shape& s) { return s.source().link; },
                             "The URDF link it was read from ('' when not from a URDF).")
      .def_property_readonly("collision_index", [](const Shape& s) { return s.source().index; },
                             "Its <collision> element's index among its URDF link's (0-based), or -1.")
      .def_property_readonly("collision_name", [](const Shape& s) { return s.source().name; },
                             "Its <collision> element's name attribute ('' when none).")
      .def("signed_distance", [](const Shape& s, const Eigen::Vector3d& p) { return signed_distance(s, p); },
           py::arg("point"), "From a point in the carrier's frame: < 0 inside (minus the depth), > 0 outside.")
      .def("__repr__", [](const Shape& s) { return "Shape(" + s.description() + ")"; });

  py::class_<Clearance>(m, "Clearance", "How far apart two things are (m); 0 and colliding when they overlap.")
      .def_readonly("distance", &Clearance::distance)
      .def_readonly("colliding", &Clearance::colliding)
      .def_readonly("first", &Clearance::first)
      .def_readonly("second", &Clearance::second)
      .def("__repr__", [](const Clearance& c) {
        return "Clearance(" + std::to_string(c.distance) + (c.colliding ? ", colliding" : "") +
               (c.first.empty() ? "" : ", " + c.first + " - " + c.second) + ")";
      });
  m.def(
      "shape_clearance",
      [](const Shape& a, const Eigen::Matrix4d& fa, const Shape& b, const Eigen::Matrix4d& fb) {
        return shape_clearance(a, to_pose(fa), b, to_pose(fb));
      },
      py::arg("a"), py::arg("frame_a"), py::arg("b"), py::arg("frame_b"));

  py::class_<HandModel, std::shared_ptr<HandModel>>(m, "HandModel", "A URDF hand: fingers, their contacts and rest postures, collision geometry.")
      .def_property_readonly("urdf", &HandModel::urdf)
      .def_property_readonly("palm", &HandModel::palm)
      .def_property_readonly("fingers", &HandModel::fingers)
      .def_property_readonly("couplings", [](const HandModel& h) {
        py::list out;
        for (const FingerCoupling& c : h.couplings()) {
          py::dict d;
          d["follower_finger"] = c.follower_finger;
          d["follower_joint"] = c.follower_joint;
          d["leader_finger"] = c.leader_finger;
          d["leader_joint"] = c.leader_joint;
          d["multiplier"] = c.multiplier;
          d["offset"] = c.offset;
          out.append(d);
        }
        return out;
      }, "The <mimic>s across fingers: each a dict of follower_finger, follower_joint, leader_finger, leader_joint "
         "(indices, from 0; joints among the finger's variables), multiplier and offset: "
         "q_follower = multiplier * q_leader + offset.")
      .def_property_readonly("tips", [](const HandModel& h) {
        std::vector<std::string> tips;
        for (const auto& s : h.specs()) tips.push_back(s.tip);
        return tips;
      })
      .def_property_readonly("contacts", [](const HandModel& h) {
        py::list out;
        for (const auto& s : h.specs()) {
          py::dict c;
          c["centre"] = s.contact.centre;
          c["radius"] = s.contact.radius;
          if (s.contact.shape) {
            if (const int* k = std::get_if<int>(&*s.contact.shape))
              c["shape"] = *k;
            else
              c["shape"] = std::get<std::string>(*s.contact.shape);
          }
          out.append(c);
        }
        return out;
      })
      .def("__len__", &HandModel::size)
      .def_property_readonly("disabled_pairs", [](const HandModel& h) { return h.geometry().disabled.size(); },
                             "How many link pairs the SRDF disabled (0 without one).")
      .def("pair_disabled",
           [](const HandModel& h, const std::string& a, const std::string& b) { return h.geometry().disabled.contains(a, b); },
           py::arg("link1"), py::arg("link2"), "Did the SRDF disable this pair of URDF links?")
      .def("contact_shape", &HandModel::contact_shape, py::arg("finger"),
           "The contact's shape: an index into link_shapes(finger)[-1] (the last link's), or -1 when it has none.")
      .def_property_readonly("palm_shapes", [](const HandModel& h) { return h.geometry().palm; },
                             "The palm's collision shapes, in the palm frame.")
      .def(
          "link_shapes",
          [](const HandModel& h, int i) {
            if (i < 0 || static_cast<size_t>(i) >= h.size())
              throw py::index_error("link_shapes: finger " + std::to_string(i) + " is not one of the " +
                                    std::to_string(h.size()) + " fingers");
            return h.geometry().links[static_cast<size_t>(i)];
          },
          py::arg("finger"), "Per link of the finger (link k moves with joint k): its collision shapes, in its frame.")
      .def(
          "link_frames",
          [](const HandModel& h, int i, const Eigen::VectorXd& q, const Eigen::Matrix4d& base) {
            if (i < 0 || static_cast<size_t>(i) >= h.size())
              throw py::index_error("link_frames: finger " + std::to_string(i) + " is not one of the " +
                                    std::to_string(h.size()) + " fingers");
            return from_poses(link_frames(h.fingers()[static_cast<size_t>(i)], to_pose(base), q));
          },
          py::arg("finger"), py::arg("q"), py::arg("base") = kIdentity,
          "Link k's frame (4×4, world) for each joint k at angles q and palm pose base, then the tip link's.")
      .def(
          "joint_points",
          [](const HandModel& h, int i, const Eigen::VectorXd& q, const Eigen::Matrix4d& base) {
            return rows(h.joint_points(i, q, to_pose(base)));
          },
          py::arg("finger"), py::arg("q"), py::arg("base") = kIdentity,
          "Joint origins and the tip link's origin ((segments + 1) x 3).")
      .def(
          "tip_frame",
          [](const HandModel& h, int i, const Eigen::VectorXd& q, const Eigen::Matrix4d& base) {
            return from_pose(h.tip_frame(i, q, to_pose(base)));
          },
          py::arg("finger"), py::arg("q"), py::arg("base") = kIdentity, "The tip link's frame (4 x 4).")
      .def(
          "contact_centre",
          [](const HandModel& h, int i, const Eigen::VectorXd& q, const Eigen::Matrix4d& base) {
            return h.contact_centre(i, q, to_pose(base));
          },
          py::arg("finger"), py::arg("q"), py::arg("base") = kIdentity)
      .def(
          "contact_point",
          [](const HandModel& h, int i, const Eigen::VectorXd& q, const Eigen::Vector3d& n, const Eigen::Matrix4d& base) {
            return h.contact_point(i, q, n, to_pose(base));
          },
          py::arg("finger"), py::arg("q"), py::arg("inward_normal"), py::arg("base") = kIdentity,
          "centre + r n: where the sphere touches a surface of inward normal n.")
      .def(
          "contact_jacobian",
          [](const HandModel& h, int i, const Eigen::VectorXd& q, const Eigen::Matrix4d& base) {
            return h.contact_jacobian(i, q, to_pose(base));
          },
          py::arg("finger"), py::arg("q"), py::arg("base") = kIdentity, "3 x joints, of the contact centre.")
      .def(
          "point_jacobian",
          [](const HandModel& h, int i, const Eigen::VectorXd& q, int link, const Eigen::Vector3d& p,
             const Eigen::Matrix4d& base) { return h.point_jacobian(i, q, link, p, to_pose(base)); },
          py::arg("finger"), py::arg("q"), py::arg("link"), py::arg("point"), py::arg("base") = kIdentity)
      .def("joint_inertia", &HandModel::joint_inertia, py::arg("finger"), py::arg("q"), "M_r(q).")
      .def(
          "gravity_torques",
          [](const HandModel& h, int i, const Eigen::VectorXd& q, const Eigen::Vector3d& g, const Eigen::Matrix4d& base) {
            return h.gravity_torques(i, q, g, to_pose(base));
          },
          py::arg("finger"), py::arg("q"), py::arg("gravity"), py::arg("base") = kIdentity, "g_r(q, g).")
      .def(
          "inverse_kinematics",
          [](const HandModel& h, int i, const Eigen::Vector3d& target, const Eigen::Vector3d& n,
             const Eigen::Matrix4d& base) {
            const Pose b = to_pose(base);
            py::gil_scoped_release release;
            return h.inverse_kinematics(i, target, n, b);
          },
          py::arg("finger"), py::arg("target"), py::arg("inward_normal"), py::arg("base") = kIdentity,
          "Joint angles putting the contact on target (sphere centre at target - r n), nearest the rest posture.")
      .def(
          "finger_finger",
          [](const HandModel& h, const std::vector<Eigen::VectorXd>& q, const Eigen::Matrix4d& base) {
            return h.finger_finger(q, to_pose(base));
          },
          py::arg("q"), py::arg("base") = kIdentity,
          "Nearest pair of links of two fingers, or of one finger two or more joints apart.")
      .def(
          "finger_palm",
          [](const HandModel& h, const std::vector<Eigen::VectorXd>& q, const Eigen::Matrix4d& base) {
            return h.finger_palm(q, to_pose(base));
          },
          py::arg("q"), py::arg("base") = kIdentity, "The palm against every finger link but the first.")
      .def(
          "finger_object",
          [](const HandModel& h, int i, const Eigen::VectorXd& q, const py::object& object,
             const Eigen::Matrix4d& object_pose, const Eigen::Matrix4d& base) {
            return h.finger_object(i, q, object_shapes(object), to_pose(object_pose), to_pose(base));
          },
          py::arg("finger"), py::arg("q"), py::arg("object"), py::arg("object_pose") = kIdentity,
          py::arg("base") = kIdentity, "Per link of the finger: its clearance from the object (a Shape or a list).")
      .def(
          "finger_object_except_contact",
          [](const HandModel& h, int i, const Eigen::VectorXd& q, const py::object& object,
             const Eigen::Matrix4d& object_pose, const Eigen::Matrix4d& base) {
            return h.finger_object_except_contact(i, q, object_shapes(object), to_pose(object_pose), to_pose(base));
          },
          py::arg("finger"), py::arg("q"), py::arg("object"), py::arg("object_pose") = kIdentity,
          py::arg("base") = kIdentity,
          "As finger_object, the contact's shape (contact_shape) left out of the last link's: step 1's rule.")
      .def(
          "palm_object",
          [](const HandModel& h, const py::object& object, const Eigen::Matrix4d& object_pose,
             const Eigen::Matrix4d& base) {
            return h.palm_object(object_shapes(object), to_pose(object_pose), to_pose(base));
          },
          py::arg("object"), py::arg("object_pose") = kIdentity, py::arg("base") = kIdentity);

  // A scenario's Hand (wrap_search.cpp) tells the URDF hand its fingers came from.
  auto hand = py::reinterpret_borrow<py::class_<Hand>>(py::type::of<Hand>());
  hand.def_property_readonly(
      "urdf", [](const Hand& h) { return std::const_pointer_cast<HandModel>(h.urdf); },
      "The HandModel of a URDF hand ([hand] urdf = ...); None for a hand of links.");

  m.def(
      "load_hand",
      [](const std::string& urdf, const std::string& palm, const py::sequence& fingers, const std::optional<std::string>& srdf) {
        std::vector<FingerSpec> specs;
        for (size_t i = 0; i < fingers.size(); ++i) specs.push_back(finger_spec(fingers[i], i));
        return load_hand(urdf, palm, specs, {}, srdf.value_or(""));
      },
      py::arg("urdf"), py::kw_only(), py::arg("palm"), py::arg("fingers"), py::arg("srdf") = py::none(),
      "A URDF hand: fingers=[{\"tip\": link, \"contact\": {\"centre\": [x, y, z], \"radius\": r, \"shape\": k or name}, "
      "\"rest\": [...]}, ...].");

  // For bench/bench_hands.py: one finger's FCL check against an object
  // (per link), timed inside C++ (no Python per call).
  m.def(
      "_time_finger_object",
      [](const HandModel& h, int i, const std::vector<Eigen::VectorXd>& qs, const py::object& object,
         const Eigen::Matrix4d& object_pose) {
        const std::vector<Shape> shapes = object_shapes(object);
        const Pose at = to_pose(object_pose);
        double sink = 0.0;
        const auto t0 = std::chrono::steady_clock::now();
        for (const auto& q : qs)
          for (const Clearance& c : h.finger_object(i, q, shapes, at)) sink += c.distance;
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return py::make_tuple(s / static_cast<double>(qs.size()), sink);
      },
      py::arg("hand"), py::arg("finger"), py::arg("qs"), py::arg("object"), py::arg("object_pose") = kIdentity);
}

}  // namespace graspopt_python
