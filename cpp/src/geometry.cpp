#include "graspopt/geometry.hpp"

#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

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

namespace {
double cross2(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }
// > 0: c left of a→b; 0: on its line.
double orient(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return cross2(b - a, c - a);
}
// Do the closed segments [a, b] and [c, d] meet? (exact orientation signs)
bool segments_meet(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return true;
  auto on = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& x, double o) {
    return o == 0 && x.x() >= std::min(p.x(), q.x()) && x.x() <= std::max(p.x(), q.x()) &&
           x.y() >= std::min(p.y(), q.y()) && x.y() <= std::max(p.y(), q.y());
  };
  return on(a, b, c, o1) || on(a, b, d, o2) || on(c, d, a, o3) || on(c, d, b, o4);
}
// Do the segments cross at a point interior to both (no end on the other's line)?
bool segments_cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& d) {
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}
std::string edge_name(size_t i, size_t n) {
  return std::to_string(i) + " (vertex " + std::to_string(i) + " to " + std::to_string((i + 1) % n) + ")";
}
}  // namespace

std::string simple_polygon_problem(const std::vector<Eigen::Vector3d>& v3) {
  const size_t n = v3.size();
  if (n < 3) return "a polygon needs at least 3 vertices";
  std::vector<Eigen::Vector2d> v;
  for (const auto& p : v3) v.push_back(p.head<2>());
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if (v[i] == v[j]) return "vertices " + std::to_string(i) + " and " + std::to_string(j) + " are the same point";
  for (size_t i = 0; i < n; ++i) {
    const size_t prev = (i + n - 1) % n, next = (i + 1) % n;
    if (orient(v[prev], v[i], v[next]) == 0.0)
      return "vertex " + std::to_string(i) + " lies on the line through its neighbours (the polygon must turn at every vertex)";
  }
  // Edges that are not neighbours must not meet; neighbours meet only at
  // their shared vertex, which the turn at every vertex ensures.
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through vertex 0
      if (segments_meet(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]))
        return "edges " + edge_name(i, n) + " and " + edge_name(j, n) + " meet: the polygon must not intersect itself";
    }
  double area2 = 0.0;
  for (size_t i = 0; i < n; ++i) area2 += cross2(v[i], v[(i + 1) % n]);
  if (area2 < 0.0) return "the vertices are listed clockwise (list them counter-clockwise)";
  if (!(area2 > 0.0)) return "the polygon has zero area";
  return "";
}

SimplePolygon::SimplePolygon(const std::vector<Eigen::Vector3d>& ccw_vertices) {
  const size_t n = ccw_vertices.size();
  for (const auto& p : ccw_vertices) vertices.push_back(p.head<2>());
  reflex.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    reflex[i] = orient(vertices[(i + n - 1) % n], vertices[i], vertices[(i + 1) % n]) < 0.0;
    if (reflex[i]) convex = false;
  }
}

bool SimplePolygon::contains(const Eigen::Vector2d& x) const {
  // Crossing number of the ray to +x.
  bool inside = false;
  const size_t n = vertices.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d &p = vertices[i], &q = vertices[j];
    if ((p.y() > x.y()) != (q.y() > x.y()) && x.x() < (q.x() - p.x()) * (x.y() - p.y()) / (q.y() - p.y()) + p.x())
      inside = !inside;
  }
  return inside;
}

Eigen::Vector2d SimplePolygon::inward_bisector(int v) const {
  const size_t n = vertices.size();
  const Eigen::Vector2d& x = vertices[v];
  const Eigen::Vector2d to_prev = (vertices[(v + n - 1) % n] - x).normalized();
  const Eigen::Vector2d to_next = (vertices[(v + 1) % n] - x).normalized();
  Eigen::Vector2d b = to_prev + to_next;  // halves the smaller angle: the interior one at a convex vertex
  if (reflex[v]) b = -b;
  return b.normalized();  // the polygon turns at every vertex, so b ≠ 0
}

namespace {
double segment_segment_squared(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p,
                               const Eigen::Vector2d& q) {
  if (segments_cross(a, b, p, q)) return 0.0;
  // Segments that do not cross: the nearest pair has an end of one of them.
  return std::min({point_segment_squared(p, a, b), point_segment_squared(q, a, b), point_segment_squared(a, p, q),
                   point_segment_squared(b, p, q)});
}
}  // namespace

double segment_segment_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p,
                                const Eigen::Vector3d& q) {
  return std::sqrt(segment_segment_squared(a.head<2>(), b.head<2>(), p.head<2>(), q.head<2>()));
}

double segment_polygon_distance(const SimplePolygon& poly, const Eigen::Vector3d& a3, const Eigen::Vector3d& b3) {
  const Eigen::Vector2d a = a3.head<2>(), b = b3.head<2>();
  const size_t n = poly.vertices.size();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n && best > 0.0; ++i)
    best = std::min(best, segment_segment_squared(a, b, poly.vertices[i], poly.vertices[(i + 1) % n]));
  if (best > 0.0 && poly.contains(a)) return 0.0;  // wholly inside
  return std::sqrt(best);
}

namespace {
// The parameters t of x(t) = a + t d within distance r of the segment [p, q]
// (its capsule, convex: one interval); empty when lo > hi.
std::pair<double, double> capsule_interval(const Eigen::Vector2d& a, const Eigen::Vector2d& d, const Eigen::Vector2d& p,
                                           const Eigen::Vector2d& q, double r) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto add = [&](double t0, double t1) {
    if (t0 <= t1) {
      lo = std::min(lo, t0);
      hi = std::max(hi, t1);
    }
  };
  const double dd = d.squaredNorm();
  for (const Eigen::Vector2d& c : {p, q}) {  // the end discs: |a − c + t d|² ≤ r²
    const Eigen::Vector2d w = a - c;
    const double half_b = d.dot(w), disc = half_b * half_b - dd * (w.squaredNorm() - r * r);
    if (disc >= 0.0) add((-half_b - std::sqrt(disc)) / dd, (-half_b + std::sqrt(disc)) / dd);
  }
  // The strip: 0 ≤ (x − p)·u ≤ L and |(x − p)·m| ≤ r, both linear in t.
  const double L = (q - p).norm();
  const Eigen::Vector2d u = (q - p) / L, m(-u.y(), u.x());
  double t0 = -std::numeric_limits<double>::infinity(), t1 = -t0;
  auto slab = [&](double s0, double ds, double lower, double upper) {  // lower ≤ s0 + t ds ≤ upper
    if (ds == 0.0) {
      if (s0 < lower || s0 > upper) t0 = 1.0, t1 = 0.0;
    } else {
      double e0 = (lower - s0) / ds, e1 = (upper - s0) / ds;
      if (e0 > e1) std::swap(e0, e1);
      t0 = std::max(t0, e0);
      t1 = std::min(t1, e1);
    }
  };
  slab((a - p).dot(u), d.dot(u), 0.0, L);
  slab((a - p).dot(m), d.dot(m), -r, r);
  add(t0, t1);
  return {lo, hi};
}
}  // namespace

bool segment_reaches_deeper(const SimplePolygon& poly, const Eigen::Vector3d& a3, const Eigen::Vector3d& b3,
                            double depth) {
  // The points of the segment within `depth` of the boundary are the union
  // of its intervals in the edges' capsules; elsewhere it does not meet the
  // boundary, so each remaining piece is inside or outside as a whole, and
  // its middle point says which. Pieces are also cut where the segment
  // crosses an edge, so a crossing lost to rounding cannot join two pieces.
  const Eigen::Vector2d a = a3.head<2>(), d = (b3 - a3).head<2>();
  const size_t n = poly.vertices.size();
  if (d.squaredNorm() == 0.0) {  // a point: inside, and farther than depth from every edge
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < n; ++i)
      nearest = std::min(nearest, point_segment_squared(a, poly.vertices[i], poly.vertices[(i + 1) % n]));
    return poly.contains(a) && std::sqrt(nearest) > depth;
  }
  std::vector<std::pair<double, double>> covered;
  std::vector<double> cuts{0.0, 1.0};
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = poly.vertices[i];
    const Eigen::Vector2d& q = poly.vertices[(i + 1) % n];
    const auto c = capsule_interval(a, d, p, q, depth);
    if (c.first <= c.second && c.second >= 0.0 && c.first <= 1.0) {
      covered.push_back(c);
      for (double t : {c.first, c.second})
        if (t > 0.0 && t < 1.0) cuts.push_back(t);
    }
    const double den = cross2(d, q - p);
    if (den != 0.0) {
      const double t = cross2(p - a, q - p) / den;
      if (t > 0.0 && t < 1.0) cuts.push_back(t);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    if (!(cuts[k + 1] > cuts[k])) continue;
    const double mid = 0.5 * (cuts[k] + cuts[k + 1]);
    bool near = false;
    for (const auto& c : covered) near = near || (mid >= c.first && mid <= c.second);
    if (!near && poly.contains(a + mid * d)) return true;
  }
  return false;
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
