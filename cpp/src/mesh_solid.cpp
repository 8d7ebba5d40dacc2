#include "mesh_solid.hpp"

#include "convex_solid.hpp"

#include "graspopt/solid.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace graspopt {
namespace geometry {

namespace {

struct Interval {
  double lo = kInf, hi = -kInf;
  bool empty() const { return lo > hi; }
  void join(const Interval& o) {
    if (o.empty()) return;
    lo = std::min(lo, o.lo);
    hi = std::max(hi, o.hi);
  }
};

// {t : A t² + 2 B t + C ≤ 0} for A ≥ 0, intersected with `within`.
Interval quadratic_below(double A, double B, double C, Interval within) {
  if (A <= 0.0) return C <= 0.0 ? within : Interval{};
  const double disc = B * B - A * C;
  if (disc < 0.0) return Interval{};
  const double s = std::sqrt(disc);
  return Interval{std::max(within.lo, (-B - s) / A), std::min(within.hi, (-B + s) / A)};
}

// {t : lo ≤ n·(a + t d) − o ≤ hi}.
Interval slab(const Eigen::Vector3d& n, double o, const Eigen::Vector3d& a, const Eigen::Vector3d& d, double lo,
              double hi) {
  const double x0 = n.dot(a) - o, dx = n.dot(d);
  if (dx == 0.0) return (x0 >= lo && x0 <= hi) ? Interval{-kInf, kInf} : Interval{};
  const double t0 = (lo - x0) / dx, t1 = (hi - x0) / dx;
  return Interval{std::min(t0, t1), std::max(t0, t1)};
}

Interval meet(Interval a, const Interval& b) {
  a.lo = std::max(a.lo, b.lo);
  a.hi = std::min(a.hi, b.hi);
  return a;
}

// Möller–Trumbore: the parameter t ∈ [0, 1] where [a, a + d] crosses the
// triangle, or none (a segment in the triangle's plane: none; its distance
// is found through the edges).
bool crossing(const Eigen::Vector3d& a, const Eigen::Vector3d& d, const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
              const Eigen::Vector3d& p2, double& t) {
  return line_meets_triangle(a, d, p0, p1, p2, t) && t >= 0.0 && t <= 1.0;
}

}  // namespace

MeshSolid::MeshSolid(const TriangleMesh& mesh) {
  check_closed_mesh(mesh);
  lo_ = hi_ = mesh.vertices.front();
  for (const auto& v : mesh.vertices) {
    lo_ = lo_.cwiseMin(v);
    hi_ = hi_.cwiseMax(v);
  }
  double extent = 0.0;  // as convex_solid's tolerance
  for (const auto& v : mesh.vertices) extent = std::max(extent, v.cwiseAbs().maxCoeff());
  const double tol = 1e-9 * std::max(extent, 1e-300);
  pad_ = 1e-9 * std::max((hi_ - lo_).norm(), 1e-300);
  std::vector<double> offsets;
  for (const Eigen::Vector3i& f : mesh.triangles) {
    Triangle t{mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]], Eigen::Vector3d::Zero()};
    t.n = (t.b - t.a).cross(t.c - t.a).normalized();
    offsets.push_back(t.n.dot(t.a));
    triangles_.push_back(t);
  }
  // Each undirected edge with its two triangles (closed: exactly two), in
  // convex_solid's order; sharp when their planes differ, a ridge when the
  // second triangle's far vertex is not above the first's plane.
  std::map<std::pair<int, int>, std::vector<std::pair<int, int>>> at;  // edge → (triangle, its edge k)
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int i = mesh.triangles[t][k], j = mesh.triangles[t][(k + 1) % 3];
      at[{std::min(i, j), std::max(i, j)}].emplace_back(static_cast<int>(t), k);
    }
  ridge_of_.assign(triangles_.size(), {-1, -1, -1});
  for (const auto& [edge, sides] : at) {
    const auto [t1, k1] = sides[0];
    const auto [t2, k2] = sides[1];
    const Triangle &a = triangles_[t1], &b = triangles_[t2];
    const bool coplanar = (a.n - b.n).norm() <= 1e-12 && std::abs(offsets[t1] - offsets[t2]) <= tol;
    if (coplanar) continue;
    const Eigen::Vector3d far = mesh.vertices[mesh.triangles[t2][(k2 + 2) % 3]];
    if (a.n.dot(far) - offsets[t1] > tol) continue;  // a valley: nothing a straight link can wrap
    ridge_of_[t1][k1] = ridge_of_[t2][k2] = static_cast<int>(ridges_.size());
    ridges_.emplace_back(mesh.vertices[edge.first], mesh.vertices[edge.second]);
    ridge_triangles_.push_back({t1, t2});
  }
  std::vector<fcl::Triangle> tris;
  for (const auto& f : mesh.triangles) tris.emplace_back(f.x(), f.y(), f.z());
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(tris.size()), static_cast<int>(mesh.vertices.size()));
  model->addSubModel(mesh.vertices, tris);
  model->endModel();
  bvh_ = std::move(model);
}

void MeshSolid::near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double margin, std::vector<int>& out) const {
  out.clear();
  const double pad = margin + pad_;
  if (((a.cwiseMin(b).array() - pad) > hi_.array()).any() || ((a.cwiseMax(b).array() + pad) < lo_.array()).any())
    return;  // the whole mesh is farther
  // The segment's box, its x axis along it (FCL's OBB overlap test is conservative).
  const Eigen::Vector3d d = b - a;
  const double length = d.norm();
  fcl::OBBd query;
  query.axis.col(0) = length > 0.0 ? Eigen::Vector3d(d / length) : Eigen::Vector3d::UnitX();
  query.axis.col(1) = query.axis.col(0).unitOrthogonal();
  query.axis.col(2) = query.axis.col(0).cross(query.axis.col(1));
  query.To = (a + b) / 2;
  query.extent = Eigen::Vector3d(length / 2 + pad, pad, pad);
  thread_local std::vector<int> stack;  // nodes to visit (reused: no allocation per query)
  stack.assign(1, 0);
  while (!stack.empty()) {
    const auto& node = bvh_->getBV(stack.back());
    stack.pop_back();
    if (!node.bv.obb.overlap(query)) continue;
    if (node.isLeaf()) {
      out.push_back(node.primitiveId());
    } else {
      stack.push_back(node.rightChild());
      stack.push_back(node.leftChild());
    }
  }
}

double MeshSolid::segment_triangle_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Triangle& t) const {
  double s = 0.0;
  if (crossing(a, b - a, t.a, t.b, t.c, s)) return 0.0;
  // Disjoint: the nearest pair has an end of the segment or lies on an edge.
  double best = std::min((nearest_on_triangle(a, t.a, t.b, t.c) - a).squaredNorm(),
                         (nearest_on_triangle(b, t.a, t.b, t.c) - b).squaredNorm());
  const Eigen::Vector3d* v[3] = {&t.a, &t.b, &t.c};
  for (int e = 0; e < 3; ++e) {
    const auto p = nearest_points(a, b, *v[e], *v[(e + 1) % 3]);
    best = std::min(best, (p.first - p.second).squaredNorm());
  }
  return std::sqrt(best);
}

bool MeshSolid::segment_within(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) const {
  std::vector<int> ids;
  near(a, b, tol, ids);
  for (int id : ids)
    if (segment_triangle_distance(a, b, triangles_[id]) <= tol) return true;
  // Clear of the surface by more than tol: wholly inside or wholly outside.
  return contains(a);
}

bool MeshSolid::contains(const Eigen::Vector3d& p) const {
  if ((p.array() < lo_.array()).any() || (p.array() > hi_.array()).any()) return false;
  // Fixed directions that no mesh of ours is aligned with; the next one when
  // a ray passes within rounding of an edge or lies in a triangle's plane.
  static const Eigen::Vector3d kDirections[] = {Eigen::Vector3d(0.5773502691896257, 0.4082482904638630, 0.7071067811865475),
                                                Eigen::Vector3d(-0.3162277660168379, 0.8944271909999159, 0.3162277660168379),
                                                Eigen::Vector3d(0.2672612419124244, -0.5345224838248488, 0.8017837257372732)};
  const double reach = 2.0 * (hi_ - lo_).norm() + 1.0;
  std::vector<int> ids;
  for (const Eigen::Vector3d& u : kDirections) {
    const Eigen::Vector3d d = reach * u;
    near(p, p + d, 0.0, ids);
    int crossings = 0;
    bool clean = true;
    for (int id : ids) {
      const Triangle& t = triangles_[id];
      const Eigen::Vector3d e1 = t.b - t.a, e2 = t.c - t.a, h = u.cross(e2);
      const double det = e1.dot(h);
      if (std::abs(det) <= 1e-12 * e1.norm() * e2.norm()) {  // the ray parallel to the triangle
        if (std::abs(t.n.dot(p - t.a)) <= pad_) clean = false;
        continue;
      }
      const Eigen::Vector3d s = p - t.a, q = s.cross(e1);
      const double bu = s.dot(h) / det, bv = u.dot(q) / det, bw = 1.0 - bu - bv, along = e2.dot(q) / det;
      if (along <= 0.0 || std::min({bu, bv, bw}) < -1e-12) continue;
      if (std::min({bu, bv, bw}) <= 1e-12 || along <= pad_) {
        clean = false;
        break;
      }
      ++crossings;
    }
    if (clean) return crossings % 2 == 1;
  }
  return winding_number(p) > 0.5;
}

// The generalised winding number (Van Oosterom & Strackee's solid angles): 1 inside, 0 outside.
double MeshSolid::winding_number(const Eigen::Vector3d& p) const {
  double total = 0.0;
  for (const Triangle& t : triangles_) {
    const Eigen::Vector3d a = t.a - p, b = t.b - p, c = t.c - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    total += 2.0 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
  }
  return total / (4.0 * 3.141592653589793);
}

bool MeshSolid::reaches_deeper(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double depth) const {
  std::vector<int> ids;
  near(a, b, depth, ids);
  const Eigen::Vector3d d = b - a;
  // Where the segment crosses the surface: between two crossings it is wholly in or out.
  std::vector<double> cuts = {0.0, 1.0};
  for (int id : ids) {
    double t = 0.0;
    if (crossing(a, d, triangles_[id].a, triangles_[id].b, triangles_[id].c, t)) cuts.push_back(t);
  }
  std::sort(cuts.begin(), cuts.end());
  // Along the line, each triangle's δ-neighbourhood (the triangle ⊕ a ball:
  // a slab prism, three cylinders, three spheres; convex) is an interval.
  std::vector<Interval> cover;
  for (int id : ids) {
    const Triangle& t = triangles_[id];
    const Eigen::Vector3d* v[3] = {&t.a, &t.b, &t.c};
    Interval prism = slab(t.n, t.n.dot(t.a), a, d, -depth, depth), all;
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3d& p = *v[e];
      const Eigen::Vector3d& q = *v[(e + 1) % 3];
      const Eigen::Vector3d side = t.n.cross(q - p);  // points into the triangle
      prism = meet(prism, slab(side, side.dot(p), a, d, 0.0, kInf));
      const Eigen::Vector3d w = a - p;
      all.join(quadratic_below(d.squaredNorm(), d.dot(w), w.squaredNorm() - depth * depth, Interval{-kInf, kInf}));
      const Eigen::Vector3d axis = (q - p).normalized();
      const Eigen::Vector3d dp = d - d.dot(axis) * axis, wp = w - w.dot(axis) * axis;
      all.join(quadratic_below(dp.squaredNorm(), dp.dot(wp), wp.squaredNorm() - depth * depth,
                               slab(axis, axis.dot(p), a, d, 0.0, (q - p).norm())));
    }
    all.join(prism);
    if (!all.empty()) cover.push_back(all);
  }
  std::sort(cover.begin(), cover.end(), [](const Interval& x, const Interval& y) { return x.lo < y.lo; });
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double t0 = cuts[i], t1 = cuts[i + 1];
    if (!(t1 > t0) || !contains(a + (t0 + t1) / 2 * d)) continue;
    double reached = t0;  // [t0, reached] lies within depth of the surface
    for (const Interval& c : cover) {
      if (c.lo > reached) break;
      reached = std::max(reached, c.hi);
    }
    if (reached < t1) return true;
  }
  return false;
}

std::vector<int> MeshSolid::ridges_within(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double delta) const {
  std::vector<int> ids, found;
  near(a, b, delta, ids);
  for (int id : ids)
    for (int r : ridge_of_[id])
      if (r >= 0) found.push_back(r);
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  std::vector<int> out;
  for (int r : found) {
    const auto p = nearest_points(a, b, ridges_[r].first, ridges_[r].second);
    if ((p.first - p.second).norm() <= delta) out.push_back(r);
  }
  return out;
}

bool MeshSolid::meets_only_at(const Eigen::Vector3d& joint, const Eigen::Vector3d& contact, double touch) const {
  std::vector<int> ids;
  near(joint, contact, touch, ids);
  bool on_surface = false;
  for (int id : ids) {
    const Triangle& t = triangles_[id];
    if ((nearest_on_triangle(contact, t.a, t.b, t.c) - contact).norm() <= touch) {
      on_surface = true;
      if (!(t.n.dot(joint - t.a) > touch)) return false;
    } else if (segment_triangle_distance(joint, contact, t) <= touch) {
      return false;
    }
  }
  return on_surface;
}

bool MeshSolid::enters_at_ridge(int r, const Eigen::Vector3d& direction) const {
  const auto [t1, t2] = ridge_triangles_[r];
  return triangles_[t1].n.dot(direction) < 0.0 && triangles_[t2].n.dot(direction) < 0.0;
}

}  // namespace geometry
}  // namespace graspopt
