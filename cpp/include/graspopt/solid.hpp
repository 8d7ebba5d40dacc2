// graspopt: 3-D objects (the spatial problem's solids): a box, a cylinder, a
// convex polyhedron (the hull of given vertices) and a closed triangle mesh
// (non-convex allowed). Each gives its surface as a TriangleMesh (for
// collision), its mass properties at uniform density, and candidate contact
// points with inward normals. Shapes are in their own frame; the object frame
// Σ_O of the grasp (origin at the centre of mass) is the shape frame shifted
// by the centroid these functions report (box and cylinder: centred, so 0).
#pragma once

#include "graspopt/mesh.hpp"
#include "graspopt/object.hpp"

#include <Eigen/Dense>

#include <vector>

namespace graspopt {

/// \brief A box centred on its frame, faces normal to x, y, z.
struct Box {
  Eigen::Vector3d half_extents = Eigen::Vector3d::Ones();  ///< > 0 each
};

/// \brief A solid circular cylinder centred on its frame, axis z.
struct Cylinder {
  double radius = 1.0;  ///< > 0
  double height = 1.0;  ///< > 0, from z = −height/2 to +height/2
};

/// \brief One face of a convex polyhedron: a convex polygon.
struct PolyhedronFace {
  std::vector<int> vertices;                         ///< counter-clockwise seen from outside
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit, outward
  double offset = 0.0;                               ///< normal · x = offset on the face
};

/// \brief A convex polyhedron: its hull vertices and faces (coplanar
/// triangles merged into one face, no vertex in the middle of an edge).
struct ConvexPolyhedron {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<PolyhedronFace> faces;
};

/// \brief The convex hull of `points` (at least 4 not coplanar; duplicates
/// and interior points are dropped). With tol = 1e-9 × the points' extent
/// (the largest distance from the first): a point within tol of an earlier
/// one is that one; points within tol of a face's plane count as on it, and
/// within tol of a face's edge as on the edge (no vertex). Vertices are
/// input points in input order; each face is a maximal coplanar polygon,
/// its plane through the first three of its points (by index) that fit it,
/// faces ordered by those three. Qhull (qhull_r) finds the hull: O(n log n)
/// in practice (20,000 points in well under a second).
/// \throws std::invalid_argument naming what is wrong (too few points, a
///   non-finite one, all coincident, collinear or coplanar, or faces the
///   tolerance cannot resolve into a closed surface: vertices barely off a
///   face's plane, a nearly flat solid).
ConvexPolyhedron convex_hull(const std::vector<Eigen::Vector3d>& points);

/// \brief A box as a convex polyhedron (8 vertices, 6 faces in the order
/// +x, −x, +y, −y, +z, −z).
ConvexPolyhedron box_polyhedron(const Box& box);

// --------------------------------------------------------------- surfaces
/// \brief The faces split into triangles (fans from each face's first vertex),
/// counter-clockwise seen from outside.
TriangleMesh surface_mesh(const ConvexPolyhedron& polyhedron);
/// \brief The box's 12 triangles.
TriangleMesh surface_mesh(const Box& box);
/// \brief The cylinder as a prism on the regular `sides`-gon inscribed in its
/// circle (vertex k at angle 2πk/sides), caps fanned from their centres:
/// 2 sides + 2 vertices, 4 sides triangles.
/// \throws std::invalid_argument if sides < 3.
TriangleMesh surface_mesh(const Cylinder& cylinder, int sides);

/// \brief Check that `mesh` bounds a solid: finite vertices, indices in
/// range, no degenerate (zero-area) triangle, every edge shared by exactly
/// two triangles that traverse it in opposite directions (closed, manifold,
/// consistently oriented), and a positive enclosed volume (outward facing).
/// \throws std::invalid_argument saying which triangle or edge is wrong.
void check_closed_mesh(const TriangleMesh& mesh);

// --------------------------------------------------------- mass properties
/// \brief Mass properties of a uniform solid.
struct MassProperties {
  double volume = 0.0;                                 ///< m³
  double mass = 0.0;                                   ///< kg: density × volume
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< centre of mass, shape frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   ///< about the centre of mass, shape axes (kg m²)
};

/// Closed forms: I = m/3 (b² + c², …) for half-extents (a, b, c).
MassProperties mass_properties(const Box& box, double density);
/// Closed forms: I_xx = I_yy = m (3r² + h²)/12, I_zz = m r²/2.
MassProperties mass_properties(const Cylinder& cylinder, double density);
/// \brief Volume integrals over the solid a closed mesh bounds, by the
/// divergence theorem over its triangles (Eberly, "Polyhedral Mass
/// Properties", after Mirtich 1996): exact for the polyhedron the mesh is.
/// \throws std::invalid_argument as check_closed_mesh does.
MassProperties mass_properties(const TriangleMesh& mesh, double density);
MassProperties mass_properties(const ConvexPolyhedron& polyhedron, double density);

/// \brief The same solid at a total `mass` (density = mass / volume).
MassProperties with_mass(const MassProperties& properties, double mass);

// ------------------------------------------------------ candidate contacts
/// \brief The most candidate points any generator below makes: 10,000,000
/// (as many as a scenario's generated ranges, kMaxRangeValues; 480 MB of
/// points and normals). Each generator counts its points from its
/// parameters before it makes one (the counts below) and, beyond this,
/// throws FieldError naming the parameter ("per_side", "around",
/// "cap_spacing", "spacing") and the count it would need.
inline constexpr long kMaxCandidatePoints = 10'000'000;

/// \brief How many points the generators below make, counted without making
/// them, as doubles (a tiny spacing's count exceeds every integer type; +inf
/// where even the double overflows). Exact for the box and the mesh; for the
/// polyhedron and the cylinder's caps the lattice points examined (each
/// face's bounding rectangle, each cap's square), an upper bound.
double box_face_candidate_count(int per_side);
double face_lattice_candidate_count(const ConvexPolyhedron& polyhedron, double spacing);
double cylinder_candidate_count(const Cylinder& cylinder, int around, int along, double cap_spacing);
double mesh_surface_candidate_count(const TriangleMesh& mesh, double spacing);

/// \brief `per_side` × `per_side` points on each face (faces +x, −x, +y, −y,
/// +z, −z), at the midpoints of equal parts of the face's two edge
/// directions (so strictly inside the face, as the planar side candidates):
/// for face ±x the parts run over y (outer) then z (inner); ±y over z, x;
/// ±z over x, y. Normals inward.
std::vector<CandidatePoint> box_face_candidates(const Box& box, int per_side);

/// \brief On each face, in face order, the points of a square lattice of
/// `spacing` in the face's plane that lie inside the face at least
/// spacing / 2 from its edges, centred on the face's bounding rectangle
/// (axes: the face's first edge u and n × u); rows along u outer. A face
/// too small for one point gets its vertex centroid. Normals inward.
std::vector<CandidatePoint> face_lattice_candidates(const ConvexPolyhedron& polyhedron, double spacing);

/// \brief Side: `around` × `along` points, at angles 2πk/around (k outer) and
/// heights at the midpoints of `along` equal parts of the height. Then each
/// cap (top z = h/2, then bottom), if `cap_spacing` > 0: a square lattice of
/// `cap_spacing` centred on the cap's centre (x outer, y inner), the points
/// at least cap_spacing / 2 inside the rim. Normals inward.
std::vector<CandidatePoint> cylinder_candidates(const Cylinder& cylinder, int around, int along, double cap_spacing);

/// \brief Points on every triangle of a closed mesh: triangle t with longest
/// edge ℓ is cut into k² similar triangles, k = ⌈ℓ / spacing⌉, and the
/// centroids of the k(k+1)/2 upright ones are taken, barycentric
/// ((i + 1/3)/k, (j + 1/3)/k) on edges (v0→v1, v0→v2), i outer, j inner,
/// i + j < k. Every surface point is then within `spacing` of one; all are
/// strictly inside their triangle. Triangles in mesh order; normals inward.
std::vector<CandidatePoint> mesh_surface_candidates(const TriangleMesh& mesh, double spacing);

}  // namespace graspopt
