// graspopt: exact planar geometry of links (segments) against the object
// (a convex polygon), for step 1's contact and interference rules
// (docs/decisions.md, "Step 1"). Exact rather than through FCL's GJK,
// whose tolerances (about 1e-6) cannot resolve the spec's touching distance
// of 1e-9 or the depth δ of an enveloping overlap; finger against finger,
// segment against segment, goes through FCL's closed-form capsule distance.
#pragma once

#include <Eigen/Dense>

#include <vector>

namespace graspopt {
namespace geometry {

/// Distance from point p to the segment [a, b] (x-y plane).
double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// \brief A convex polygon (counter-clockwise), with outward edge normals.
struct ConvexPolygon {
  std::vector<Eigen::Vector2d> vertices;
  std::vector<Eigen::Vector2d> normals;  ///< outward unit normal of edge i (vertex i to i+1)
  std::vector<double> offsets;           ///< normals[i] · x ≤ offsets[i] inside
  explicit ConvexPolygon(const std::vector<Eigen::Vector3d>& ccw_vertices);
  /// Signed distance to edge i's line, positive outside.
  double edge_distance(int i, const Eigen::Vector2d& x) const { return normals[i].dot(x) - offsets[i]; }
};

/// \brief The part of segment [a, b] inside the polygon, as parameters
/// t ∈ [t0, t1] of a + t (b − a); empty when t0 > t1.
struct Clip {
  double t0 = 1.0, t1 = 0.0;
  bool empty() const { return t0 > t1; }
};
Clip clip_segment(const ConvexPolygon& poly, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Distance from the segment [a, b] to the polygon (0 when they meet).
double segment_polygon_distance(const ConvexPolygon& poly, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// \brief How deep the segment reaches into the polygon: the largest
/// distance from the polygon's boundary of a point of the segment inside it
/// (0 when the segment stays outside).
double segment_penetration_depth(const ConvexPolygon& poly, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// \brief Segment-to-segment distance through FCL's closed-form capsule
/// distance (capsules of the given radii; the result is the gap between the
/// capsule surfaces, ≤ 0 when they overlap).
double capsule_distance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, double ra, const Eigen::Vector3d& b0,
                        const Eigen::Vector3d& b1, double rb);

}  // namespace geometry
}  // namespace graspopt
