#include "convex_solid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

namespace graspopt {
namespace geometry {

namespace {

struct Clip3 {
  double t0 = 1.0, t1 = 0.0;
  bool empty() const { return t0 > t1; }
};

// Cyrus–Beck: the segment's parameter range inside every half-space.
Clip3 clip(const ConvexSolid& s, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  Clip3 c{0.0, 1.0};
  for (size_t i = 0; i < s.normals.size() && !c.empty(); ++i) {
    const double num = s.offsets[i] - s.normals[i].dot(a);  // ≥ 0 when a is inside face i
    const double den = s.normals[i].dot(d);
    if (den == 0.0) {
      if (num < 0.0) c = Clip3{};
    } else if (den > 0.0) {
      c.t1 = std::min(c.t1, num / den);
    } else {
      c.t0 = std::max(c.t0, num / den);
    }
  }
  return c;
}

}  // namespace

// Ericson, Real-Time Collision Detection, 5.1.5.
bool line_meets_triangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, const Eigen::Vector3d& c, double& t) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, h = d.cross(e2);
  const double det = e1.dot(h);
  if (det == 0.0) return false;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(h) / det;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0.0 || u + v > 1.0) return false;
  t = e2.dot(q) / det;
  return true;
}

Eigen::Vector3d nearest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

std::optional<ConvexSolid> convex_solid_if_convex(const TriangleMesh& mesh) {
  ConvexSolid s;
  double extent = 0.0;
  for (const auto& v : mesh.vertices) extent = std::max(extent, v.cwiseAbs().maxCoeff());
  const double tol = 1e-9 * std::max(extent, 1e-300);
  std::vector<size_t> plane_of(mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    const Eigen::Vector3d &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    s.triangles.push_back({a, b, c});
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    const double o = n.dot(a);
    size_t k = 0;
    while (k < s.normals.size() && !((s.normals[k] - n).norm() <= 1e-12 && std::abs(s.offsets[k] - o) <= tol)) ++k;
    if (k == s.normals.size()) {
      s.normals.push_back(n);
      s.offsets.push_back(o);
    }
    plane_of[t] = k;
  }
  for (size_t i = 0; i < s.normals.size(); ++i)
    for (const auto& v : mesh.vertices)
      if (s.plane_distance(i, v) > tol) return std::nullopt;
  // Each undirected edge with the planes of the triangles on it: sharp when they differ.
  std::map<std::pair<int, int>, std::vector<size_t>> planes_at;
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) {
      const int i = mesh.triangles[t][e], j = mesh.triangles[t][(e + 1) % 3];
      planes_at[{std::min(i, j), std::max(i, j)}].push_back(plane_of[t]);
    }
  for (const auto& [edge, planes] : planes_at)
    if (std::any_of(planes.begin(), planes.end(), [&](size_t p) { return p != planes.front(); }))
      s.edges.emplace_back(mesh.vertices[edge.first], mesh.vertices[edge.second]);
  return s;
}

ConvexSolid placed(const ConvexSolid& solid, const Pose& pose) {
  ConvexSolid s;
  const Eigen::Matrix3d R = pose.linear();
  const Eigen::Vector3d t = pose.translation();
  for (size_t i = 0; i < solid.normals.size(); ++i) {
    s.normals.push_back(R * solid.normals[i]);
    s.offsets.push_back(solid.offsets[i] + s.normals.back().dot(t));
  }
  for (const auto& tri : solid.triangles) s.triangles.push_back({pose * tri[0], pose * tri[1], pose * tri[2]});
  for (const auto& e : solid.edges) s.edges.emplace_back(pose * e.first, pose * e.second);
  return s;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> nearest_points(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                                           const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  // Ericson, Real-Time Collision Detection, 5.1.9.
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a == 0.0 && e == 0.0) return {p1, p2};
  if (a == 0.0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e == 0.0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return {p1 + d1 * s, p2 + d2 * t};
}

double segment_solid_distance(const ConvexSolid& solid, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (!clip(solid, a, b).empty()) return 0.0;
  // Disjoint: the nearest pair has an end of the segment or lies on a triangle's edge.
  double best = std::numeric_limits<double>::infinity();
  for (const auto& tri : solid.triangles) {
    best = std::min({best, (nearest_on_triangle(a, tri[0], tri[1], tri[2]) - a).squaredNorm(),
                     (nearest_on_triangle(b, tri[0], tri[1], tri[2]) - b).squaredNorm()});
    for (int e = 0; e < 3; ++e) {
      const auto p = nearest_points(a, b, tri[e], tri[(e + 1) % 3]);
      best = std::min(best, (p.first - p.second).squaredNorm());
    }
  }
  return std::sqrt(best);
}

double segment_solid_depth(const ConvexSolid& solid, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Clip3 c = clip(solid, a, b);
  if (c.empty()) return 0.0;
  // As the polygon's (geometry.cpp): min_i (o_i − n_i·x) is concave and
  // piecewise linear along the segment; its maximum is at an end or where
  // two faces' distances are equal.
  const Eigen::Vector3d d = b - a;
  const size_t n = solid.normals.size();
  auto depth_at = [&](double t) {
    const Eigen::Vector3d x = a + t * d;
    double m = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < n; ++i) m = std::min(m, -solid.plane_distance(i, x));
    return std::max(m, 0.0);
  };
  double best = std::max(depth_at(c.t0), depth_at(c.t1));
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const double den = (solid.normals[i] - solid.normals[j]).dot(d);
      if (den == 0.0) continue;
      const double t = ((solid.offsets[i] - solid.normals[i].dot(a)) - (solid.offsets[j] - solid.normals[j].dot(a))) / den;
      if (t > c.t0 && t < c.t1) best = std::max(best, depth_at(t));
    }
  return best;
}

}  // namespace geometry
}  // namespace graspopt
