#include "graspopt/geometry.hpp"

#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspopt {
namespace geometry {

namespace {
// The squared distance: a minimum over several of them needs one square root.
double point_segment_squared(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a, ap = p - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp(ap.dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (ap - t * ab).squaredNorm();
}
}  // namespace

double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::sqrt(point_segment_squared(p.head<2>(), a.head<2>(), b.head<2>()));
}

ConvexPolygon::ConvexPolygon(const std::vector<Eigen::Vector3d>& ccw_vertices) {
  const size_t n = ccw_vertices.size();
  for (const auto& v : ccw_vertices) vertices.push_back(v.head<2>());
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d e = vertices[(i + 1) % n] - vertices[i];
    const Eigen::Vector2d out = Eigen::Vector2d(e.y(), -e.x()).normalized();  // right of a ccw edge
    normals.push_back(out);
    offsets.push_back(out.dot(vertices[i]));
  }
}

Clip clip_segment(const ConvexPolygon& poly, const Eigen::Vector3d& a3, const Eigen::Vector3d& b3) {
  // Cyrus–Beck: intersect the segment's parameter range with every half-plane.
  const Eigen::Vector2d a = a3.head<2>(), d = (b3 - a3).head<2>();
  Clip c{0.0, 1.0};
  for (size_t i = 0; i < poly.normals.size() && !c.empty(); ++i) {
    const double num = poly.offsets[i] - poly.normals[i].dot(a);  // ≥ 0 when a is inside edge i
    const double den = poly.normals[i].dot(d);
    if (den == 0.0) {
      if (num < 0.0) c = Clip{};
    } else if (den > 0.0) {
      c.t1 = std::min(c.t1, num / den);
    } else {
      c.t0 = std::max(c.t0, num / den);
    }
  }
  return c;
}

double segment_polygon_distance(const ConvexPolygon& poly, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (!clip_segment(poly, a, b).empty()) return 0.0;
  // Disjoint convex sets: the nearest pair has an end point of one of them.
  double best = std::numeric_limits<double>::infinity();
  const size_t n = poly.vertices.size();
  const Eigen::Vector2d a2 = a.head<2>(), b2 = b.head<2>();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = poly.vertices[i];
    const Eigen::Vector2d& q = poly.vertices[(i + 1) % n];
    best = std::min({best, point_segment_squared(p, a2, b2), point_segment_squared(a2, p, q),
                     point_segment_squared(b2, p, q)});
  }
  return std::sqrt(best);  // √ is monotone: the root of the least square is the least distance
}

double segment_penetration_depth(const ConvexPolygon& poly, const Eigen::Vector3d& a3, const Eigen::Vector3d& b3) {
  const Clip c = clip_segment(poly, a3, b3);
  if (c.empty()) return 0.0;
  // Depth of an inside point x is min_i (offsets_i − n_i·x), concave and
  // piecewise linear along the segment: its maximum over [t0, t1] is at an
  // end or where two edges' distances are equal.
  const Eigen::Vector2d a = a3.head<2>(), d = (b3 - a3).head<2>();
  const size_t n = poly.normals.size();
  auto depth_at = [&](double t) {
    const Eigen::Vector2d x = a + t * d;
    double m = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < n; ++i) m = std::min(m, -poly.edge_distance(static_cast<int>(i), x));
    return std::max(m, 0.0);
  };
  double best = std::max(depth_at(c.t0), depth_at(c.t1));
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      // (o_i − n_i·a) − t n_i·d = (o_j − n_j·a) − t n_j·d
      const double den = (poly.normals[i] - poly.normals[j]).dot(d);
      if (den == 0.0) continue;
      const double t = ((poly.offsets[i] - poly.normals[i].dot(a)) - (poly.offsets[j] - poly.normals[j].dot(a))) / den;
      if (t > c.t0 && t < c.t1) best = std::max(best, depth_at(t));
    }
  }
  return best;
}

double capsule_distance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, double ra, const Eigen::Vector3d& b0,
                        const Eigen::Vector3d& b1, double rb) {
  // An FCL capsule lies along its local z axis, centred on its origin.
  auto place = [](const Eigen::Vector3d& p0, const Eigen::Vector3d& p1) {
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    const Eigen::Vector3d axis = p1 - p0;
    if (axis.norm() > 0.0)
      tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
    tf.translation() = 0.5 * (p0 + p1);
    return tf;
  };
  const fcl::Capsuled ca(ra, (a1 - a0).norm()), cb(rb, (b1 - b0).norm());
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(&ca, place(a0, a1), &cb, place(b0, b1), request, result);
  return result.min_distance;
}

}  // namespace geometry
}  // namespace graspopt
