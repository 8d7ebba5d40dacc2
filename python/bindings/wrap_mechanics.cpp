// Python bindings of the mechanics: fingers, inverse kinematics, the object,
// contacts, G, J and friction cones. Numpy arrays in and out.
#include "graspopt/contact.hpp"
#include "graspopt/finger.hpp"
#include "graspopt/inverse_kinematics.hpp"
#include "graspopt/object.hpp"
#include "mesh_cast.hpp"
#include "pose_cast.hpp"

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;
using namespace graspopt;

namespace graspopt_python {

void wrap_mechanics(py::module_& m) {
  py::enum_<Space>(m, "Space").value("PLANAR", Space::Planar).value("SPATIAL", Space::Spatial);
  m.def("wrench_dim", &wrench_dim, "D: 3 planar, 6 spatial");
  m.def("point_dim", &point_dim, "d: 2 planar, 3 spatial");
  m.def("planar_pose", [](double x, double y, double theta) { return from_pose(planar_pose(x, y, theta)); },
        py::arg("x"), py::arg("y"), py::arg("theta"), "The 4x4 pose of a planar placement (x, y, θ).");
  m.def(
      "planar_rotation_about",
      [](const Eigen::VectorXd& point, double theta) {
        return from_pose(planar_rotation_about(lift_point(point, "point"), theta));
      },
      py::arg("point"), py::arg("theta"), "The 4x4 pose of the object turned by θ about a point (hand frame).");

  py::class_<Link>(m, "Link", "One link of a finger and the revolute joint at its start (link-frame vectors).")
      .def(py::init([](const Eigen::Vector3d& tip, double mass, const Eigen::Vector3d& com,
                       const Eigen::Matrix3d& inertia, double lower, double upper, const Eigen::Vector3d& axis,
                       double radius, double torque_limit) {
             Link l;
             l.tip = tip;
             l.mass = mass;
             l.com = com;
             l.inertia = inertia;
             l.lower = lower;
             l.upper = upper;
             l.axis = axis;
             l.radius = radius;
             l.torque_limit = torque_limit;
             return l;
           }),
           py::arg("tip"), py::arg("mass"), py::arg("com"), py::arg("inertia"), py::arg("lower"), py::arg("upper"),
           py::arg("axis") = Eigen::Vector3d::UnitZ(), py::arg("radius") = 0.0,
           py::arg("torque_limit") = std::numeric_limits<double>::infinity())
      .def_readwrite("axis", &Link::axis)
      .def_readwrite("tip", &Link::tip)
      .def_readwrite("mass", &Link::mass)
      .def_readwrite("com", &Link::com)
      .def_readwrite("inertia", &Link::inertia)
      .def_readwrite("lower", &Link::lower)
      .def_readwrite("upper", &Link::upper)
      .def_readwrite("radius", &Link::radius)
      .def_readwrite("torque_limit", &Link::torque_limit, "τ_max of the joint (N m); inf: none")
      .def("__repr__", [](const Link& l) {
        return "Link(length=" + std::to_string(l.tip.norm()) + ", mass=" + std::to_string(l.mass) + ")";
      });
  m.def("rod_link", &rod_link, py::arg("length"), py::arg("mass"), py::arg("lower"), py::arg("upper"),
        "A uniform thin rod along the link's x axis, rotating about z.");

  py::class_<Finger>(m, "Finger",
                     "A serial chain of revolute and prismatic joints on the hand base (a KDL chain), some possibly "
                     "coupled (URDF <mimic>): its variables are its independent joints.")
      .def(py::init([](std::vector<Link> links, const Eigen::Matrix4d& mount, std::string name) {
             return Finger(std::move(links), to_pose(mount), std::move(name));
           }),
           py::arg("links"), py::arg("mount") = Eigen::Matrix4d::Identity(), py::arg("name") = "")
      .def_property_readonly("joints", &Finger::joints, "the number of its variables (independent joints)")
      .def_property_readonly("segments", &Finger::segments,
                             "the number of its chain's links (each with its joint): link_points has segments + 1")
      .def_property_readonly(
          "joint_kinds",
          [](const Finger& f) {
            std::vector<std::string> kinds;
            for (JointKind k : f.joint_kinds()) kinds.emplace_back(to_string(k));
            return kinds;
          },
          "per independent joint, 'revolute' (rad, its torque N m) or 'prismatic' (m, its force N)")
      .def_property_readonly("coupled", &Finger::coupled, "True when some joint mimics another")
      .def_property_readonly("reach", [](const Finger& f) { return reach(f); },
                             "the links end to end, each prismatic joint at its largest travel (m)")
      .def_property_readonly("coupling", &Finger::coupling, "C (segments x joints) of q_full = C q + c0")
      .def_property_readonly("coupling_offset", &Finger::coupling_offset, "c0 of q_full = C q + c0")
      .def("full_configuration", &Finger::full_configuration, py::arg("q"),
           "every segment's joint value for the independent joints q")
      .def_property_readonly("links", &Finger::links, "its Links (a hand of links; empty for a URDF finger)")
      .def_property_readonly("mount", [](const Finger& f) { return from_pose(f.mount()); }, "its first joint's frame in the palm frame (4x4)")
      .def_property_readonly("name", &Finger::name, "its name (a URDF finger: its tip link's)")
      .def_property_readonly("planar", &Finger::planar,
                             "True when every joint is revolute and uncoupled, its axis along the palm's z, and "
                             "every link in its plane z = 0")
      .def_property_readonly("lower_limits", &Finger::lower_limits,
                             "each joint's lower limit (rad; m for a prismatic joint)")
      .def_property_readonly("upper_limits", &Finger::upper_limits,
                             "each joint's upper limit (rad; m for a prismatic joint)")
      .def("within_limits", &Finger::within_limits, py::arg("q"), py::arg("tolerance") = kJointLimitTolerance)
      .def(
          "link_points",
          [](const Finger& f, const Eigen::VectorXd& q, const Eigen::Matrix4d& base) {
            FingerWorkspace ws(f);
            const auto pts = link_points(f, ws, to_pose(base), q);
            Eigen::MatrixXd out(static_cast<Eigen::Index>(pts.size()), 3);
            for (size_t i = 0; i < pts.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = pts[i];
            return out;
          },
          py::arg("q"), py::arg("base") = Eigen::Matrix4d::Identity(),
          "Joint origins and the fingertip ((segments + 1) × 3), hand frame.")
      .def(
          "point_jacobian",
          [](const Finger& f, const Eigen::VectorXd& q, int link, const Eigen::VectorXd& point,
             const Eigen::Matrix4d& base) {
            FingerWorkspace ws(f);
            return point_jacobian(f, ws, to_pose(base), q, link, lift_point(point, "point"));
          },
          py::arg("q"), py::arg("link"), py::arg("point"), py::arg("base") = Eigen::Matrix4d::Identity(),
          "Linear-velocity Jacobian (3 × joints) of a point attached to a link (a segment index).")
      .def(
          "joint_inertia",
          [](const Finger& f, const Eigen::VectorXd& q) {
            FingerWorkspace ws(f);
            return joint_inertia(f, ws, q);
          },
          py::arg("q"), "M_r(q).")
      .def(
          "gravity_basis",
          [](const Finger& f, const Eigen::VectorXd& q, const Eigen::Matrix4d& base) {
            FingerWorkspace ws(f);
            return gravity_basis(f, ws, to_pose(base), q);
          },
          py::arg("q"), py::arg("base") = Eigen::Matrix4d::Identity(), "B(q) with g_r(q, g) = B(q) g.")
      .def(
          "gravity_torques",
          [](const Finger& f, const Eigen::VectorXd& q, const Eigen::VectorXd& g, const Eigen::Matrix4d& base) {
            FingerWorkspace ws(f);
            return gravity_torques(f, ws, to_pose(base), q, lift_point(g, "gravity"));
          },
          py::arg("q"), py::arg("gravity"), py::arg("base") = Eigen::Matrix4d::Identity(),
          "g_r(q, g): torques holding the finger against gravity g (m/s²).");

  py::enum_<IkStatus>(m, "IkStatus")
      .value("OK", IkStatus::Ok)
      .value("UNREACHABLE", IkStatus::Unreachable)
      .value("OUTSIDE_LIMITS", IkStatus::OutsideLimits)
      .value("NO_CONVERGENCE", IkStatus::NoConvergence);  // the general IK only (wrap_urdf.cpp)
  py::class_<IkResult>(m, "IkResult")
      .def_readonly("status", &IkResult::status)
      .def_readonly("q", &IkResult::q)
      .def_readonly("solutions", &IkResult::solutions)
      .def("__bool__", [](const IkResult& r) { return r.status == IkStatus::Ok; })
      .def("__repr__", [](const IkResult& r) { return std::string("IkResult(") + to_string(r.status) + ")"; });
  m.def(
      "inverse_kinematics_planar",
      [](const Finger& f, const Eigen::VectorXd& target, const Eigen::Matrix4d& base) {
        return inverse_kinematics_planar(f, to_pose(base), lift_point(target, "target"));
      },
      py::arg("finger"), py::arg("target"), py::arg("base") = Eigen::Matrix4d::Identity(),
      "Joint angles putting a planar two-link fingertip at target, within the limits.");
  m.attr("JOINT_LIMIT_TOLERANCE") = kJointLimitTolerance;

  py::class_<CandidatePoint>(m, "CandidatePoint")
      .def(py::init([](const Eigen::VectorXd& p, const Eigen::VectorXd& n) {
             return CandidatePoint{lift_point(p, "point"), lift_point(n, "normal")};
           }),
           py::arg("point"), py::arg("normal"))
      .def_readwrite("point", &CandidatePoint::point)
      .def_readwrite("normal", &CandidatePoint::normal);
  py::class_<Object>(m, "Object", "A rigid object (planar: a simple polygon; spatial: its closed surface too) with mass, inertia, friction and candidate points.")
      .def(py::init([](const Eigen::MatrixXd& vertices, double mass, const Eigen::Matrix3d& inertia,
                       double friction, std::vector<CandidatePoint> candidates) {
             Object o;
             for (Eigen::Index i = 0; i < vertices.rows(); ++i)
               o.vertices.push_back(lift_point(vertices.row(i).transpose(), "vertices"));
             o.mass = mass;
             o.inertia = inertia;
             o.friction = friction;
             o.candidates = std::move(candidates);
             normalize_normals(o);
             validate(o);
             return o;
           }),
           py::arg("vertices"), py::arg("mass"), py::arg("inertia"), py::arg("friction"),
           py::arg("candidates") = std::vector<CandidatePoint>{})
      .def_property_readonly("vertices",
                             [](const Object& o) {
                               Eigen::MatrixXd v(static_cast<Eigen::Index>(o.vertices.size()), 3);
                               for (size_t i = 0; i < o.vertices.size(); ++i)
                                 v.row(static_cast<Eigen::Index>(i)) = o.vertices[i];
                               return v;
                             }, "planar: the polygon's vertices (hand frame at B_r); spatial: none")
      .def_readonly("mass", &Object::mass, "kg")
      .def_readonly("inertia", &Object::inertia, "about its centre of mass (kg m², 3x3)")
      .def_readonly("friction", &Object::friction, "μ at every contact")
      .def_readonly("candidates", &Object::candidates, "the candidate contact points, each with its inward unit normal")
      .def_property_readonly(
          "surface",
          [](const Object& o) { return o.surface.triangles.empty() ? py::object(py::none()) : py::object(from_mesh(o.surface)); },
          "Spatial: the closed surface in the object frame, (vertices N×3, outward triangles M×3); None for a planar object.")
      .def("mass_matrix", py::overload_cast<const Object&, Space>(&object_mass_matrix), py::arg("space"),
           "M_B restricted to the space (D × D).")
      .def(
          "placed_vertices",
          [](const Object& o, const Eigen::Matrix4d& pose) {
            const auto v = placed_vertices(o, to_pose(pose));
            Eigen::MatrixXd out(static_cast<Eigen::Index>(v.size()), 3);
            for (size_t i = 0; i < v.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = v[i];
            return out;
          },
          py::arg("pose"));
  m.def(
      "rectangle_object",
      [](double width, double height, double mass, double friction, std::vector<CandidatePoint> candidates) {
        Object o = rectangle_object(width, height, mass, friction);
        o.candidates = std::move(candidates);
        normalize_normals(o);
        validate(o);
        return o;
      },
      py::arg("width"), py::arg("height"), py::arg("mass"), py::arg("friction"),
      py::arg("candidates") = std::vector<CandidatePoint>{}, "A uniform rectangle centred on the object frame.");

  py::enum_<ContactKind>(m, "ContactKind")
      .value("FINGERTIP", ContactKind::Fingertip)
      .value("ENVELOPING", ContactKind::Enveloping);
  py::enum_<ConeApproximation>(m, "ConeApproximation")
      .value("INSCRIBED", ConeApproximation::Inscribed)
      .value("CIRCUMSCRIBED", ConeApproximation::Circumscribed);
  py::class_<Contact>(m, "Contact", "A frictional point contact (hand frame).")
      .def(py::init([](int finger, int link, const Eigen::VectorXd& point, const Eigen::VectorXd& normal,
                       double friction, ContactKind kind) {
             check::non_negative(friction, "friction");
             Contact c{finger, link, lift_point(point, "point"), lift_point(normal, "normal"), friction, kind};
             if (c.normal.norm() < 1e-12) throw std::invalid_argument("normal: must not be zero");
             c.normal.normalize();
             return c;
           }),
           py::arg("finger"), py::arg("link"), py::arg("point"), py::arg("normal"), py::arg("friction"),
           py::arg("kind") = ContactKind::Fingertip)
      .def_readwrite("finger", &Contact::finger, "the finger it belongs to (0-based)")
      .def_readwrite("link", &Contact::link, "the link that touches (0 = the link at the base)")
      // Checked as the constructor checks them: a NaN set afterwards would reach the LP.
      .def_property(
          "point", [](const Contact& c) { return c.point; },
          [](Contact& c, const Eigen::VectorXd& p) { c.point = lift_point(p, "point"); }, "where it touches (hand frame, m)")
      .def_property(
          "normal", [](const Contact& c) { return c.normal; },
          [](Contact& c, const Eigen::VectorXd& n) {
            const Eigen::Vector3d v = lift_point(n, "normal");
            if (v.norm() < 1e-12) throw std::invalid_argument("normal: must not be zero");
            c.normal = v.normalized();
          }, "unit normal into the object")
      .def_property(
          "friction", [](const Contact& c) { return c.friction; },
          [](Contact& c, double mu) {
            check::non_negative(mu, "friction");
            c.friction = mu;
          }, "μ at this contact")
      .def_readwrite("kind", &Contact::kind, "\"fingertip\" or \"enveloping\"", "\"fingertip\" or \"enveloping\"");
  m.def(
      "grasp_matrix",
      [](Space s, const std::vector<Contact>& contacts, const Eigen::VectorXd& origin) {
        return grasp_matrix(s, contacts, lift_point(origin, "object_origin"));
      },
      py::arg("space"), py::arg("contacts"), py::arg("object_origin"), "G (D × L d).");
  m.def(
      "contact_jacobian",
      [](Space s, const std::vector<Finger>& fingers, const std::vector<Eigen::VectorXd>& q,
         const std::vector<Contact>& contacts, const Eigen::Matrix4d& base) {
        return contact_jacobian(s, fingers, to_pose(base), q, contacts);
      },
      py::arg("space"), py::arg("fingers"), py::arg("q"), py::arg("contacts"),
      py::arg("base") = Eigen::Matrix4d::Identity(), "J of eq. (2) (L d × M), block diagonal over fingers.");
  m.def(
      "friction_cone_generators",
      [](Space s, const Eigen::VectorXd& normal, double mu, int sides, ConeApproximation a) {
        return friction_cone_generators(s, lift_point(normal, "normal"), mu, sides, a);
      },
      py::arg("space"), py::arg("normal"), py::arg("friction"), py::arg("sides") = 8,
      py::arg("approximation") = ConeApproximation::Inscribed, "Cone generators E (d × m): f = E λ, λ ≥ 0.");
}

}  // namespace graspopt_python
