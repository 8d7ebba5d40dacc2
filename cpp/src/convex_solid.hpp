// graspopt internals: exact 3-D geometry of segment links against a convex
// solid (the spatial step 1's object), the spatial counterpart of
// geometry.hpp's polygon functions (docs/decisions.md, "Spatial step 1"):
// exact rather than FCL's GJK for the same reason (its ~1e-6 cannot resolve
// the touching distance 1e-9 or the depth δ of an enveloping overlap).
#pragma once

#include "graspopt/mesh.hpp"
#include "graspopt/types.hpp"

#include <array>
#include <optional>
#include <utility>
#include <vector>

namespace graspopt {
namespace geometry {

/// \brief A convex solid as half-spaces, its surface triangles and its sharp
/// edges (between faces that are not coplanar): the features a link can
/// envelop, as a polygon's vertices are in the plane.
struct ConvexSolid {
  std::vector<Eigen::Vector3d> normals;  ///< outward unit normal of each face plane (coplanar triangles merged)
  std::vector<double> offsets;           ///< normals[i] · x ≤ offsets[i] inside
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> edges;  ///< sharp edges
  /// Signed distance to face plane i, positive outside.
  double plane_distance(size_t i, const Eigen::Vector3d& x) const { return normals[i].dot(x) - offsets[i]; }
};

/// \brief The solid a closed mesh bounds, when convex; none when a vertex
/// lies outside a face's plane by more than 1e-9 × the mesh's extent.
std::optional<ConvexSolid> convex_solid_if_convex(const TriangleMesh& mesh);

/// The same solid moved by `pose`.
ConvexSolid placed(const ConvexSolid& solid, const Pose& pose);

/// Distance from the segment [a, b] to the solid (0 when they meet).
double segment_solid_distance(const ConvexSolid& solid, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// \brief How deep the segment reaches into the solid: the largest distance
/// from the boundary of a point of the segment inside it (0 outside).
double segment_solid_depth(const ConvexSolid& solid, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// \brief Möller–Trumbore: does the line o + t d meet triangle (a, b, c)?
/// Then t is where; a line in the triangle's plane meets it nowhere.
bool line_meets_triangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, const Eigen::Vector3d& c, double& t);

/// The point of triangle (a, b, c) nearest p.
Eigen::Vector3d nearest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c);

/// \brief The nearest points of segments [a0, a1] and [b0, b1] (first on a, second on b).
std::pair<Eigen::Vector3d, Eigen::Vector3d> nearest_points(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                                                           const Eigen::Vector3d& b0, const Eigen::Vector3d& b1);

}  // namespace geometry
}  // namespace graspopt
