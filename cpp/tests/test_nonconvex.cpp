// Non-convex objects in the spatial step 1 (docs/decisions.md, "Non-convex
// objects in spatial step 1"): the mesh geometry (mesh_solid.hpp) against
// the half-space geometry of convex solids and against a U-shaped block
// written as a union of boxes; the mesh path of step 1 forced onto convex
// objects gives the convex path's verdicts and contacts; a U-shaped block
// (a cube with a slot) on which a finger passes through the slot, which its
// convex hull would refuse, and each rule fails once; branch and bound equals
// exhaustive search on it.
#include "gtest_support.hpp"

#include "convex_solid.hpp"
#include "mesh_solid.hpp"
#include "spatial_step1.hpp"

#include "graspopt/errors.hpp"
#include "graspopt/search.hpp"
#include "graspopt/solid.hpp"

#include <cmath>
#include <algorithm>
#include <random>

using namespace graspopt;
using Eigen::Vector3d;

namespace {

// A prism: the polygon (x, z), counter-clockwise in (x, z), with the given
// triangulation of it, extruded over y ∈ [−h, h]; outward triangles.
TriangleMesh extruded(const std::vector<Eigen::Vector2d>& polygon, const std::vector<Eigen::Vector3i>& cap, double h) {
  TriangleMesh m;
  const int n = static_cast<int>(polygon.size());
  for (double y : {-h, h})
    for (const auto& p : polygon) m.vertices.emplace_back(p.x(), y, p.y());
  // Counter-clockwise in (x, z) is clockwise seen from +y: the y = −h cap as is.
  for (const auto& t : cap) {
    m.triangles.emplace_back(t[0], t[1], t[2]);
    m.triangles.emplace_back(n + t[0], n + t[2], n + t[1]);
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.emplace_back(i, n + i, n + j);
    m.triangles.emplace_back(i, n + j, j);
  }
  return m;
}

// The U: the block [−0.03, 0.03] × [−0.02, 0.02] × [−0.02, 0.02] with a
// slot x ∈ [−0.01, 0.01], z ∈ [0, 0.02] along y. It is the union of three
// boxes: the bar below z = 0 and the two posts.
TriangleMesh u_mesh() {
  const std::vector<Eigen::Vector2d> u = {{-0.03, -0.02}, {0.03, -0.02}, {0.03, 0.02}, {0.01, 0.02},
                                          {0.01, 0.0},    {-0.01, 0.0},  {-0.01, 0.02}, {-0.03, 0.02}};
  return extruded(u, {{0, 1, 4}, {0, 4, 5}, {1, 2, 3}, {1, 3, 4}, {0, 5, 6}, {0, 6, 7}}, 0.02);
}

std::vector<geometry::ConvexSolid> u_boxes() {
  std::vector<geometry::ConvexSolid> out;
  for (const auto& [centre, half] : {std::pair{Vector3d(0, 0, -0.01), Vector3d(0.03, 0.02, 0.01)},
                                     std::pair{Vector3d(-0.02, 0, 0.01), Vector3d(0.01, 0.02, 0.01)},
                                     std::pair{Vector3d(0.02, 0, 0.01), Vector3d(0.01, 0.02, 0.01)}}) {
    Pose p = Pose::Identity();
    p.translation() = centre;
    out.push_back(geometry::placed(*geometry::convex_solid_if_convex(surface_mesh(Box{half})), p));
  }
  return out;
}

bool in_u(const Vector3d& x) {
  const bool block = (x.cwiseAbs().array() < Eigen::Array3d(0.03, 0.02, 0.02)).all();
  return block && !(std::abs(x.x()) < 0.01 && x.z() > 0.0);
}

// Convex test solids: a box, a 12-sided prism, the hull of random points.
std::vector<TriangleMesh> convex_meshes() {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  std::vector<Vector3d> pts;
  for (int i = 0; i < 14; ++i) pts.push_back(0.03 * Vector3d(g(rng), g(rng), g(rng)).normalized());
  return {surface_mesh(Box{Vector3d(0.02, 0.03, 0.015)}), surface_mesh(Cylinder{0.025, 0.05}, 12),
          surface_mesh(convex_hull(pts))};
}

// Random segments: anywhere near the solid, and passing close to its edges.
std::vector<std::pair<Vector3d, Vector3d>> random_segments(const geometry::ConvexSolid& s, std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), t(0.0, 1.0);
  std::normal_distribution<double> g;
  std::vector<std::pair<Vector3d, Vector3d>> out;
  for (int i = 0; i < n; ++i) {
    const Vector3d dir = Vector3d(g(rng), g(rng), g(rng)).normalized() * (0.005 + 0.05 * t(rng));
    Vector3d mid = 0.05 * Vector3d(u(rng), u(rng), u(rng));
    if (i % 2 == 1) {  // near an edge, within a few δ
      const auto& e = s.edges[static_cast<size_t>(t(rng) * s.edges.size()) % s.edges.size()];
      mid = e.first + t(rng) * (e.second - e.first) + 0.003 * Vector3d(u(rng), u(rng), u(rng));
    }
    const double along = t(rng);
    out.emplace_back(mid - along * dir, mid + (1.0 - along) * dir);
  }
  return out;
}

TEST(MeshSolid, MatchesTheConvexGeometryOnConvexSolids) {
  std::mt19937 rng(11);
  const double delta = 0.001, touch = 1e-9;
  int within = 0, deeper = 0, enveloped = 0;
  for (const TriangleMesh& mesh : convex_meshes()) {
    const geometry::ConvexSolid c = *geometry::convex_solid_if_convex(mesh);
    const geometry::MeshSolid m(mesh);
    ASSERT_EQ(m.ridges().size(), c.edges.size());
    for (size_t e = 0; e < c.edges.size(); ++e) EXPECT_EQ(m.ridges()[e], c.edges[e]) << "the same edges, in order";
    for (const auto& [a, b] : random_segments(c, rng, 4000)) {
      const double d = geometry::segment_solid_distance(c, a, b), depth = geometry::segment_solid_depth(c, a, b);
      for (double tol : {touch, delta, 0.004})
        if (std::abs(d - tol) > 1e-12) EXPECT_EQ(m.segment_within(a, b, tol), d <= tol) << d << " vs " << tol;
      if (std::abs(depth - delta) > 1e-12) EXPECT_EQ(m.reaches_deeper(a, b, delta), depth > delta) << depth;
      std::vector<int> near;
      for (size_t e = 0; e < c.edges.size(); ++e) {
        const auto p = geometry::nearest_points(a, b, c.edges[e].first, c.edges[e].second);
        if ((p.first - p.second).norm() <= delta) near.push_back(static_cast<int>(e));
      }
      EXPECT_EQ(m.ridges_within(a, b, delta), near);
      // Inside: below every face's plane.
      double outside = -1.0;
      for (size_t f = 0; f < c.normals.size(); ++f) outside = std::max(outside, c.plane_distance(f, a));
      if (std::abs(outside) > 1e-12) EXPECT_EQ(m.contains(a), outside < 0.0);
      within += d <= delta;
      deeper += depth > delta;
      enveloped += !near.empty();
    }
  }
  EXPECT_GT(within, 1000);
  EXPECT_GT(deeper, 500);
  EXPECT_GT(enveloped, 500);
}

// The U against its three boxes: inside when in one of them, and a
// segment's distance the least of its distances to them.
TEST(MeshSolid, UShapeIsTheUnionOfItsBoxes) {
  const geometry::MeshSolid m(u_mesh());
  const std::vector<geometry::ConvexSolid> boxes = u_boxes();
  // Ridges by hand: the 8-gon's 6 convex corners extruded, and its 8 sides
  // on each cap; the 2 floor corners of the slot are valleys.
  EXPECT_EQ(m.ridges().size(), 6u + 16u);
  for (const auto& r : m.ridges())
    EXPECT_FALSE(std::abs(std::abs(r.first.x()) - 0.01) < 1e-15 && r.first.z() == 0.0 && r.second.z() == 0.0 &&
                 r.first.y() != r.second.y())
        << "a floor corner of the slot is a valley: " << r.first.transpose();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.04, 0.04);
  int inside = 0, hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vector3d a(u(rng), u(rng), u(rng)), b = a + 0.3 * Vector3d(u(rng), u(rng), u(rng));
    EXPECT_EQ(m.contains(a), in_u(a)) << a.transpose();
    inside += in_u(a);
    double d = 1.0;
    for (const auto& box : boxes) d = std::min(d, geometry::segment_solid_distance(box, a, b));
    for (double tol : {1e-9, 0.001, 0.003})
      if (std::abs(d - tol) > 1e-12) EXPECT_EQ(m.segment_within(a, b, tol), d <= tol) << d;
    hits += d == 0.0;
  }
  EXPECT_GT(inside, 3000);
  EXPECT_GT(hits, 3000);
  // Depths worked out by hand. Across the right post at z = 0.01: the
  // deepest point (0.02, 0, 0.01) is 0.01 from the post's top and sides.
  EXPECT_TRUE(m.reaches_deeper(Vector3d(0.0, 0, 0.01), Vector3d(0.04, 0, 0.01), 0.0099));
  EXPECT_FALSE(m.reaches_deeper(Vector3d(0.0, 0, 0.01), Vector3d(0.04, 0, 0.01), 0.0101));
  // At z = 0.0195 it is never more than 0.0005 below the top.
  EXPECT_FALSE(m.reaches_deeper(Vector3d(0.0, 0, 0.0195), Vector3d(0.04, 0, 0.0195), 0.001));
  EXPECT_TRUE(m.reaches_deeper(Vector3d(0.0, 0, 0.0195), Vector3d(0.04, 0, 0.0195), 0.0004));
  // Both ends inside the bar, crossing no triangle: 0.01 from floor and bottom.
  const Vector3d a(-0.02, 0, -0.01), b(0.02, 0, -0.01);
  EXPECT_TRUE(m.contains(a) && m.contains(b));
  EXPECT_TRUE(m.segment_within(a, b, 1e-9));
  EXPECT_TRUE(m.reaches_deeper(a, b, 0.0099));
  EXPECT_FALSE(m.reaches_deeper(a, b, 0.0101));
  // Down the slot's middle to 0.001 above its floor: inside the hull, not the U.
  EXPECT_FALSE(m.segment_within(Vector3d(0, 0, 0.05), Vector3d(0, 0, 0.001), 0.0009));
  EXPECT_TRUE(m.segment_within(Vector3d(0, 0, 0.05), Vector3d(0, 0, 0.001), 0.0011));
}

// The palm turned so that its fingers (joints about its z axis) move in the
// world's x-z plane, bending down: its x axis is the world's x, its y axis
// −z, its z axis y (a turn about it takes x towards −z).
const Eigen::Matrix3d kDown = Eigen::AngleAxisd(-kPi / 2, Vector3d::UnitX()).toRotationMatrix();

// Two two-link fingers (links 0.03, elbows bending down: q2 ∈ [0, π]) in
// the palm's plane, finger a at the palm point and finger b at `mount_b`
// (palm frame); the palm's base segment is a 5 mm stub along its x axis.
Scenario scene(const TriangleMesh& surface, std::vector<CandidatePoint> points, std::vector<Pose> poses,
               double q1_lower = -kPi, double q1_upper = kPi, const Vector3d& mount_b = Vector3d(0.045, 0, 0)) {
  Scenario s;
  s.space = Space::Spatial;
  s.object.surface = surface;
  s.object.mass = 0.1;
  s.object.inertia = Eigen::Matrix3d::Identity() * 2e-5;
  s.object.friction = 0.6;
  s.object.candidates = std::move(points);
  Pose b = Pose::Identity();
  b.translation() = mount_b;
  const Link l1 = rod_link(0.03, 0.01, q1_lower, q1_upper), l2 = rod_link(0.03, 0.01, 0.0, kPi);
  s.hand.fingers.emplace_back(std::vector<Link>{l1, l2}, Pose::Identity(), "a");
  s.hand.fingers.emplace_back(std::vector<Link>{l1, l2}, b, "b");
  s.hand.base_segments.push_back({Vector3d::Zero(), Vector3d(0.005, 0, 0)});
  s.poses = std::move(poses);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd weight = zero;
  weight(2) = s.object.mass * 9.8;
  s.sets.accelerations.assign(s.poses.size(), {zero});
  s.sets.wrenches.assign(s.poses.size(), {WrenchVertex{weight, Vector3d(0.0, 0.0, -9.8)}});
  s.search.bases = {Vector3d::Zero()};
  s.search.rotations = {kDown};
  s.cones = ConeModel{8, ConeApproximation::Inscribed};
  validate(s);
  return s;
}

Pose shifted(const Vector3d& t) {
  Pose p = Pose::Identity();
  p.translation() = t;
  return p;
}

Pose at_point(const Vector3d& t, const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
  Pose p = Pose::Identity();
  p.linear() = r;
  p.translation() = t;
  return p;
}

// The mesh path forced onto convex objects decides every track as the
// convex path does, with the same contacts, and every palm alike.
TEST(NonConvexStep1, MeshPathOnConvexObjectsIsTheConvexPath) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g;
  int clear = 0, feasible = 0, enveloping = 0, by_rule[kRejectionKinds] = {};
  for (const TriangleMesh& mesh : convex_meshes()) {
    std::vector<CandidatePoint> points = mesh_surface_candidates(mesh, 0.012);
    // B_r only: the object moved would leave a random finger plane.
    Scenario s = scene(mesh, points, {Pose::Identity()});
    s.search.enveloping_tolerance = 0.004;  // more enveloping contacts to compare
    s.hand.base_segments = {{Vector3d::Zero(), Vector3d(0.05, 0, 0)}};  // long enough to meet the object at times
    const auto convex = detail::make_spatial_step1(s);
    const auto mesh_path = detail::make_spatial_step1(s, detail::SpatialObjectPath::Mesh);
    FingerWorkspace wa(s.hand.fingers[0]), wb(s.hand.fingers[0]);
    for (int trial = 0; trial < 1500; ++trial) {
      // Finger a's first joint 0.02–0.058 out from a random candidate point
      // (on the outer side of its face), its plane (the palm's x-y) through
      // the point at a random turn.
      const int point = static_cast<int>((u(rng) + 1) / 2 * points.size()) % static_cast<int>(points.size());
      const Vector3d p = points[point].point, n = points[point].normal;
      Vector3d out = Vector3d(g(rng), g(rng), g(rng)).normalized();
      if (out.dot(n) > 0.0) out -= 2 * out.dot(n) * n;
      const Vector3d first = p + (0.02 + 0.019 * (u(rng) + 1)) * out;
      const Vector3d z = (p - first).cross(Vector3d(g(rng), g(rng), g(rng))).normalized();
      const Vector3d x = z.cross(Vector3d(g(rng), g(rng), g(rng))).normalized();
      Eigen::Matrix3d r;
      r << x, z.cross(x), z;
      const Pose aimed = at_point(first, r);
      EXPECT_EQ(convex->base_clear(aimed), mesh_path->base_clear(aimed));
      clear += convex->base_clear(aimed);
      FingerTrack ta, tb;
      convex->track_finger(0, aimed, point, wa, ta);
      mesh_path->track_finger(0, aimed, point, wb, tb);
      ASSERT_EQ(ta.rejection, tb.rejection) << "trial " << trial;
      ASSERT_EQ(ta.failed_pose, tb.failed_pose);
      by_rule[static_cast<size_t>(ta.rejection)]++;
      if (!ta.feasible()) continue;
      ++feasible;
      EXPECT_EQ(ta.reference.enveloping, tb.reference.enveloping);
      enveloping += ta.enveloping();
      convex->add_mechanics(wa, ta);
      mesh_path->add_mechanics(wb, tb);
      const auto& ca = ta.reference.state->contacts;
      const auto& cb = tb.reference.state->contacts;
      ASSERT_EQ(ca.size(), cb.size());
      for (size_t k = 0; k < ca.size(); ++k) {
        EXPECT_LT((ca[k].point - cb[k].point).norm(), 1e-12);
        EXPECT_LT((ca[k].normal - cb[k].normal).norm(), 1e-9);
        EXPECT_EQ(ca[k].kind, cb[k].kind);
      }
    }
  }
  std::cout << "feasible " << feasible << " (enveloping " << enveloping << "); rejected: unreachable "
            << by_rule[static_cast<size_t>(Rejection::Unreachable)] << ", joint limits "
            << by_rule[static_cast<size_t>(Rejection::JointLimits)] << ", link-object "
            << by_rule[static_cast<size_t>(Rejection::LinkObject)] << ", contact change "
            << by_rule[static_cast<size_t>(Rejection::ContactChange)] << "\n";
  std::cout << "palms clear " << clear << " of 4500\n";
  EXPECT_GT(clear, 500);
  EXPECT_LT(clear, 4300);
  EXPECT_GT(feasible, 300);
  EXPECT_GT(enveloping, 30);
  EXPECT_GT(by_rule[static_cast<size_t>(Rejection::LinkObject)], 300);
}

Candidate grasp(const Vector3d& base, std::vector<int> points) {
  Candidate c;
  c.base = base;
  c.points = std::move(points);
  c.rotation = kDown;
  return c;
}

// The elbow of a two-link finger (links 0.03) in the x-z plane from its
// first joint b to its fingertip t, bending down (q2 > 0: the elbow on the
// side of b → t turned by −90° about y): the law of cosines, worked here.
Vector3d elbow(const Vector3d& b, const Vector3d& t) {
  const Vector3d d = t - b, m = (b + t) / 2;
  const double h = std::sqrt(0.03 * 0.03 - d.squaredNorm() / 4);
  return m + h * Vector3d(-d.z(), 0.0, d.x()) / d.norm();
}

double point_segment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (a + t * (b - a) - p).norm();
}

// The enveloping set-up on the U: link 1 passes 0.0005 above the block's
// outer top edge (0.03, y, 0.02), 30° below the horizontal, and link 2 comes
// down onto the right face x = 0.03.
struct Wrap {
  Vector3d ridge{0.03, 0.0, 0.02}, up{0.5, 0.0, std::sqrt(3.0) / 2}, along{std::sqrt(3.0) / 2, 0.0, -0.5};
  Vector3d e = ridge + 0.0005 * up + 0.01 * along;  // the elbow, 0.01 past the edge
  Vector3d base = e - 0.03 * along;
  Vector3d tip{0.03, 0.0, e.z() - std::sqrt(0.03 * 0.03 - (e.x() - 0.03) * (e.x() - 0.03))};
};

std::vector<CandidatePoint> u_points() {
  const Vector3d down = -Vector3d::UnitZ(), left = -Vector3d::UnitX();
  return {{Vector3d(0.001, 0, 0), down}, {Vector3d(0.03, 0, 0.005), left}, {Vector3d(-0.001, 0, 0), down},
          {Wrap().tip, left}};
}

// Each rule fails once on the U, the geometry worked out by hand.
TEST(NonConvexStep1, UShapeRulesEachFailOnce) {
  const TriangleMesh u = u_mesh();
  const std::vector<Pose> poses = {Pose::Identity(), shifted(Vector3d(-0.002, 0, 0))};
  const Scenario s = scene(u, u_points(), poses);
  // Finger a down the slot: from (0.001, 0.059) to the floor point (0.001,
  // 0): 0.059 apart, the elbow 0.0054 to +x at z = 0.0295 (above the top,
  // z = 0.02), link 2 in the slot, 0.0035 or more from its walls x = ±0.01.
  // At the second pose (the U 0.002 to −x) the elbow is at x ≈ 0.0054, the
  // walls at −0.012 and 0.008, and link 2 crosses z = 0.02 at x ≈ 0.0034.
  // Finger b from (0.046, 0.059) onto (0.03, 0.005): its elbow at (0.048,
  // 0.029), link 2 to the right of the face x = 0.03.
  const Vector3d above(0.001, 0, 0.059);
  const Evaluation ok = evaluate(s, grasp(above, {0, 1}));
  ASSERT_EQ(ok.rejection, Rejection::None) << ok.reason;
  const FingerTrack& a = ok.fingers[0];
  EXPECT_LT((a.reference.points.col(1) - elbow(above, Vector3d(0.001, 0, 0))).norm(), 1e-9);
  EXPECT_FALSE(ok.enveloping());
  // Link 2's midpoint lies inside the U's convex hull (the block): a step 1
  // on the hull would refuse this finger.
  const Vector3d mid = (a.reference.points.col(1) + a.reference.points.col(2)) / 2;
  EXPECT_TRUE((mid.cwiseAbs().array() < Eigen::Array3d(0.03, 0.02, 0.02)).all()) << mid.transpose();
  EXPECT_FALSE(in_u(mid));

  EXPECT_EQ(evaluate(s, grasp(Vector3d(0.5, 0, 0), {0, 1})).rejection, Rejection::Unreachable);
  // Link 1 must point 1.39 rad down (atan(0.0295 / 0.0054)): outside [1.0, 1.2].
  EXPECT_EQ(evaluate(scene(u, u_points(), poses, 1.0, 1.2), grasp(above, {0, 1})).rejection, Rejection::JointLimits);
  // From (0.012, 0.055) the elbow is at (0.0169, 0.0254) and link 2 crosses
  // z = 0.02 at x ≈ 0.0135, over the right post (x ∈ [0.01, 0.03]).
  const Vector3d e = elbow(Vector3d(0.012, 0, 0.055), Vector3d(0.001, 0, 0));
  const double cross_x = e.x() + (0.02 - e.z()) / (0.0 - e.z()) * (0.001 - e.x());
  EXPECT_GT(cross_x, 0.01);
  EXPECT_LT(cross_x, 0.03);
  EXPECT_EQ(evaluate(s, grasp(Vector3d(0.012, 0, 0.055), {0, 1})).rejection, Rejection::LinkObject);
  // Both fingers from the palm point onto the floor: their first links meet there.
  EXPECT_EQ(evaluate(scene(u, u_points(), poses, -kPi, kPi, Vector3d::Zero()), grasp(above, {0, 2})).rejection,
            Rejection::FingerFinger);
  // The palm's stub (x from −0.004 to 0.001) in the slot 0.005 above its
  // floor is clear (in the hull, not in the U); on the floor it touches.
  const auto step1 = make_step1(s);
  EXPECT_TRUE(step1->base_clear(at_point(Vector3d(-0.004, 0, 0.005), kDown)));
  EXPECT_EQ(evaluate(s, grasp(Vector3d(-0.004, 0, 0), {0, 1})).rejection, Rejection::BaseObject);

  // Enveloping: link 1 within δ = 0.001 of the edge (0.0005), of no other
  // edge, and not into the block; the contact on the edge at y = 0; its
  // normal is (centre − contact) = (−0.03, 0, −0.02) without its part along
  // the link: (−0.5, 0, −√3/2).
  const Wrap w;
  const Scenario one = scene(u, u_points(), {Pose::Identity()});
  const auto step1_one = make_step1(one);
  FingerWorkspace ws(one.hand.fingers[0]);
  FingerTrack t = step1_one->track_finger(0, at_point(w.base, kDown), 3, ws);
  ASSERT_TRUE(t.feasible()) << to_string(t.rejection);
  EXPECT_LT((t.reference.points.col(1) - w.e).norm(), 1e-9);
  ASSERT_TRUE(t.enveloping());
  step1_one->add_mechanics(ws, t);
  const std::vector<Contact>& c = t.reference.state->contacts;
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].kind, ContactKind::Enveloping);
  EXPECT_EQ(c[1].link, 0);
  EXPECT_LT((c[1].point - w.ridge).norm(), 1e-12);
  EXPECT_LT((c[1].normal - Vector3d(-0.5, 0.0, -std::sqrt(3.0) / 2)).norm(), 1e-12);
  EXPECT_LT((c[0].point - w.tip).norm(), 1e-12);
  // Contact change: with the U 0.002 to −x, link 1 passes 0.0011 from the
  // moved edge (more than δ, above it): no enveloping contact there.
  const Vector3d moved_tip = w.tip - Vector3d(0.002, 0, 0), e1 = elbow(w.base, moved_tip);
  EXPECT_GT(point_segment(w.ridge - Vector3d(0.002, 0, 0), w.base, e1), 0.001);
  const auto step1_two = make_step1(s);
  FingerWorkspace ws_two(s.hand.fingers[0]);
  const FingerTrack change = step1_two->track_finger(0, at_point(w.base, kDown), 3, ws_two);
  EXPECT_EQ(change.rejection, Rejection::ContactChange);
  EXPECT_EQ(change.failed_pose, 1);
  // The centre must lie into the solid from the edge: the same scene with
  // the U 0.025 lower in its own frame (the centre 0.005 above its top)
  // refuses the enveloping link.
  TriangleMesh lower = u;
  for (Vector3d& v : lower.vertices) v.z() -= 0.025;
  std::vector<CandidatePoint> lowered = u_points();
  for (CandidatePoint& p : lowered) p.point.z() -= 0.025;
  const Scenario pulled = scene(lower, lowered, {Pose::Identity()});
  FingerWorkspace ws_pulled(pulled.hand.fingers[0]);
  const FingerTrack refused =
      make_step1(pulled)->track_finger(0, at_point(w.base - Vector3d(0, 0, 0.025), kDown), 3, ws_pulled);
  EXPECT_EQ(refused.rejection, Rejection::LinkObject);
}

// A non-convex surface that bounds no solid (a triangle missing: not
// closed) is refused by name when step 1 is made; the U itself is not.
TEST(NonConvexStep1, AnOpenSurfaceIsRefusedByName) {
  Scenario s = scene(u_mesh(), u_points(), {Pose::Identity()});
  EXPECT_NO_THROW(make_step1(s));
  s.object.surface.triangles.pop_back();
  try {
    make_step1(s);
    ADD_FAILURE() << "accepted an open surface";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "object.surface");
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
}

// Branch and bound proves what exhaustive search finds on the U, on 1 and 2 threads.
TEST(NonConvexStep1, BranchAndBoundEqualsExhaustiveOnTheU) {
  std::vector<CandidatePoint> points;
  for (double x : {-0.004, 0.0, 0.004}) points.push_back({Vector3d(x, 0, 0.0), -Vector3d::UnitZ()});
  for (double z : {-0.015, -0.01, -0.005, 0.005, 0.015}) {
    points.push_back({Vector3d(0.03, 0, z), -Vector3d::UnitX()});
    points.push_back({Vector3d(-0.03, 0, z), Vector3d::UnitX()});
  }
  for (double z : {0.005, 0.01, 0.015}) {
    points.push_back({Vector3d(-0.01, 0, z), -Vector3d::UnitX()});  // the slot's walls
    points.push_back({Vector3d(0.01, 0, z), Vector3d::UnitX()});
  }
  Scenario s = scene(u_mesh(), points, {Pose::Identity(), shifted(Vector3d(0.0, 0.0, 0.002))});
  s.search.bases.clear();
  for (double x : {-0.03, -0.02, -0.01, 0.0})
    for (double z : {0.025, 0.035, 0.045}) s.search.bases.emplace_back(x, 0.0, z);
  s.search.rotations.assign(s.search.bases.size(), kDown);
  validate(s);
  SearchOptions ex;
  ex.exhaustive = true;
  ex.threads = 1;
  const SearchResult exhaustive = solve(s, ex);
  ASSERT_EQ(exhaustive.status, SearchStatus::Optimal);
  EXPECT_GT(exhaustive.stats.feasible, 10);
  for (int threads : {1, 2}) {
    SearchOptions o;
    o.threads = threads;
    const SearchResult bb = solve(s, o);
    ASSERT_EQ(bb.status, SearchStatus::Optimal);
    EXPECT_EQ(bb.optimum_index, exhaustive.optimum_index);
    EXPECT_EQ(bb.rho, exhaustive.rho);
    EXPECT_EQ(bb.stats.feasible, exhaustive.stats.feasible);
    EXPECT_EQ(bb.stats.rejected, exhaustive.stats.rejected);
  }
  std::cout << "feasible " << exhaustive.stats.feasible << " of " << exhaustive.stats.candidates << ", rho "
            << exhaustive.rho << "\n";
}

}  // namespace
