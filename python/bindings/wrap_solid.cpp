// Python bindings of the spatial foundations: 3-D shapes (box, cylinder,
// convex hull, closed triangle mesh), their mass properties and candidate
// points, and the spatial workspace / required-set generators. A triangle
// mesh crosses as two numpy arrays (vertices N×3 float, triangles M×3 int),
// not as a class of its own.
#include "graspopt/solid.hpp"
#include "graspopt/spatial_generators.hpp"
#include "mesh_cast.hpp"
#include "pose_cast.hpp"

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace py = pybind11;
using namespace graspopt;

namespace graspopt_python {

namespace {

std::vector<Eigen::Vector3d> rows_of(const VertexArray& points) {
  std::vector<Eigen::Vector3d> out;
  for (Eigen::Index i = 0; i < points.rows(); ++i) out.push_back(points.row(i).transpose());
  return out;
}

}  // namespace

void wrap_solid(py::module_& m) {
  py::class_<ConvexPolyhedron>(m, "ConvexPolyhedron", "A convex polyhedron: hull vertices and faces (outward normals).")
      .def_property_readonly("vertices",
                             [](const ConvexPolyhedron& p) {
                               VertexArray v(p.vertices.size(), 3);
                               for (size_t i = 0; i < p.vertices.size(); ++i) v.row(i) = p.vertices[i].transpose();
                               return v;
                             })
      .def_property_readonly("faces",
                             [](const ConvexPolyhedron& p) {
                               std::vector<std::vector<int>> f;
                               for (const auto& face : p.faces) f.push_back(face.vertices);
                               return f;
                             }, "Vertex indices of each face, counter-clockwise seen from outside.")
      .def_property_readonly("normals",
                             [](const ConvexPolyhedron& p) {
                               VertexArray n(p.faces.size(), 3);
                               for (size_t i = 0; i < p.faces.size(); ++i) n.row(i) = p.faces[i].normal.transpose();
                               return n;
                             }, "Unit outward normal of each face.")
      .def_property_readonly("offsets", [](const ConvexPolyhedron& p) {
        Eigen::VectorXd o(p.faces.size());
        for (size_t i = 0; i < p.faces.size(); ++i) o(i) = p.faces[i].offset;
        return o;
      }, "normal · x = offset on each face.");
  m.def("convex_hull", [](const VertexArray& points) { return convex_hull(rows_of(points)); }, py::arg("points"),
        "The convex hull of N×3 points (at least 4, not coplanar).");
  m.def("box_polyhedron", [](const Eigen::Vector3d& h) { return box_polyhedron(Box{h}); }, py::arg("half_extents"),
        "A centred box as a convex polyhedron (faces +x, −x, +y, −y, +z, −z).");

  m.def("box_mesh", [](const Eigen::Vector3d& h) { return from_mesh(surface_mesh(Box{h})); }, py::arg("half_extents"),
        "(vertices, triangles) of a centred box.");
  m.def("cylinder_mesh", [](double r, double h, int sides) { return from_mesh(surface_mesh(Cylinder{r, h}, sides)); },
        py::arg("radius"), py::arg("height"), py::arg("sides"),
        "(vertices, triangles) of a centred z-axis cylinder as a prism on its inscribed regular polygon.");
  m.def("polyhedron_mesh", [](const ConvexPolyhedron& p) { return from_mesh(surface_mesh(p)); }, py::arg("polyhedron"),
        "(vertices, triangles): the faces fanned into triangles.");
  m.def("check_closed_mesh", [](const VertexArray& v, const TriangleArray& t) { check_closed_mesh(to_mesh(v, t)); },
        py::arg("vertices"), py::arg("triangles"),
        "Raise ValueError unless the mesh is closed, manifold, consistently oriented and outward facing.");

  py::class_<MassProperties>(m, "MassProperties", "Volume, mass, centre of mass and inertia about it (uniform density).")
      .def_readonly("volume", &MassProperties::volume)
      .def_readonly("mass", &MassProperties::mass)
      .def_readonly("centroid", &MassProperties::centroid)
      .def_readonly("inertia", &MassProperties::inertia)
      .def("with_mass", &with_mass, py::arg("mass"), "The same solid at a total mass.");
  m.def("box_mass_properties", [](const Eigen::Vector3d& h, double density) { return mass_properties(Box{h}, density); },
        py::arg("half_extents"), py::arg("density"));
  m.def("cylinder_mass_properties",
        [](double r, double h, double density) { return mass_properties(Cylinder{r, h}, density); }, py::arg("radius"),
        py::arg("height"), py::arg("density"));
  m.def("mesh_mass_properties",
        [](const VertexArray& v, const TriangleArray& t, double density) { return mass_properties(to_mesh(v, t), density); },
        py::arg("vertices"), py::arg("triangles"), py::arg("density"),
        "Mass properties of the solid a closed mesh bounds (divergence theorem).");
  m.def("polyhedron_mass_properties",
        [](const ConvexPolyhedron& p, double density) { return mass_properties(p, density); }, py::arg("polyhedron"),
        py::arg("density"));

  m.def("box_face_candidates", [](const Eigen::Vector3d& h, int n) { return box_face_candidates(Box{h}, n); },
        py::arg("half_extents"), py::arg("per_side"), "n × n points per face at the midpoints of equal parts, inward normals.");
  m.def("face_lattice_candidates", &face_lattice_candidates, py::arg("polyhedron"), py::arg("spacing"),
        "A square lattice of the spacing on each face, spacing/2 inside its edges, inward normals.");
  m.def("cylinder_candidates",
        [](double r, double h, int around, int along, double cap) { return cylinder_candidates(Cylinder{r, h}, around, along, cap); },
        py::arg("radius"), py::arg("height"), py::arg("around"), py::arg("along"), py::arg("cap_spacing") = 0.0,
        "Side points (around × along), then cap lattices (top, bottom), inward normals.");
  m.def("mesh_surface_candidates",
        [](const VertexArray& v, const TriangleArray& t, double spacing) { return mesh_surface_candidates(to_mesh(v, t), spacing); },
        py::arg("vertices"), py::arg("triangles"), py::arg("spacing"),
        "Per-triangle barycentric lattice points at the spacing, inward normals.");

  m.def("translation_grid_workspace",
        [](const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& zs,
           const Eigen::Matrix3d& rotation) { return from_poses(translation_grid_workspace(xs, ys, zs, rotation)); },
        py::arg("x"), py::arg("y"), py::arg("z"), py::arg("rotation") = Eigen::Matrix3d::Identity(),
        "4x4 poses translated by every (x, y, z), x outer, z inner.");
  m.def("axis_rotation_workspace",
        [](const Eigen::Vector3d& axis, const Eigen::Vector3d& point, const std::vector<double>& angles) {
          return from_poses(axis_rotation_workspace(axis, point, angles));
        },
        py::arg("axis"), py::arg("point"), py::arg("angles"), "4x4 poses turned about an axis through a point.");
  m.def(
      "spherical_cap_directions",
      [](const Eigen::Vector3d& centre, double cap_angle, int count) {
        VertexArray out(count > 0 ? count : 0, 3);
        const auto d = spherical_cap_directions(centre, cap_angle, count);
        for (size_t i = 0; i < d.size(); ++i) out.row(i) = d[i].transpose();
        return out;
      },
      py::arg("centre"), py::arg("cap_angle"), py::arg("count"), "count×3 unit directions: a Fibonacci spiral on the cap.");
  m.def("gravity_cap_wrenches", &gravity_cap_wrenches, py::arg("mass"), py::arg("gravity"), py::arg("up"),
        py::arg("cap_angle"), py::arg("count"), "REFS vertices (m g u, 0) with gravity −g u for u on the cap about `up`.");
  m.def(
      "axis_rotation_accelerations",
      [](const std::vector<Eigen::Matrix4d>& poses, const Eigen::Vector3d& axis, const Eigen::Vector3d& point,
         const std::vector<double>& alphas) { return axis_rotation_accelerations(to_poses(poses), axis, point, alphas); },
      py::arg("poses"), py::arg("axis"), py::arg("point"), py::arg("angular_accelerations"),
      "6-D RAS vertices (α u × (c − p), α u) per pose.");
}

}  // namespace graspopt_python
