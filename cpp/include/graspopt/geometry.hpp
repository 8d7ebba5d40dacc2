// graspopt: exact planar geometry of links (segments) against the object
// (a polygon: convex, or any simple one), for step 1's contact and interference rules
// (docs/decisions.md, "Step 1"). Exact rather than through FCL's GJK,
// whose tolerances (about 1e-6) cannot resolve the spec's touching distance
// of 1e-9 or the depth δ of an enveloping overlap; finger against finger,
// segment against segment, goes through FCL's closed-form capsule distance.
#pragma once

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace graspopt {
namespace geometry {

/// Distance from point p to the segment [a, b] (x-y plane).
double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Distance between the segments [a, b] and [p, q] (x-y plane).
double segment_segment_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p,
                                const Eigen::Vector3d& q);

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

/// \brief A simple polygon (counter-clockwise, not self-intersecting), convex
/// or not; the rules for a non-convex one are in docs/decisions.md
/// ("Non-convex planar objects").
struct SimplePolygon {
  std::vector<Eigen::Vector2d> vertices;
  std::vector<char> reflex;  ///< per vertex: the boundary turns clockwise there (interior angle > π)
  bool convex = true;        ///< no vertex is reflex
  explicit SimplePolygon(const std::vector<Eigen::Vector3d>& ccw_vertices);
  /// Is x inside? (crossing number: exact off the boundary, either on it)
  bool contains(const Eigen::Vector2d& x) const;
  /// The unit vector at vertex v halving its interior angle (into the polygon near v).
  Eigen::Vector2d inward_bisector(int v) const;
};

/// \brief Why `vertices` is not a simple counter-clockwise polygon that
/// turns at every vertex ("" when it is): the vertex or edges at fault named.
std::string simple_polygon_problem(const std::vector<Eigen::Vector3d>& vertices);

/// Distance from the segment [a, b] to the polygon (0 when they meet or the segment is inside).
double segment_polygon_distance(const SimplePolygon& poly, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// \brief Does a point of the segment [a, b] lie inside the polygon farther
/// than `depth` from its boundary? (For a convex polygon: is
/// segment_penetration_depth > depth.)
bool segment_reaches_deeper(const SimplePolygon& poly, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            double depth);

/// \brief Segment-to-segment distance through FCL's closed-form capsule
/// distance (capsules of the given radii; the result is the gap between the
/// capsule surfaces, ≤ 0 when they overlap).
double capsule_distance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, double ra, const Eigen::Vector3d& b0,
                        const Eigen::Vector3d& b1, double rb);

}  // namespace geometry
}  // namespace graspopt
