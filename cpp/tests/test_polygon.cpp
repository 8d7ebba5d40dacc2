// Non-convex planar objects (docs/decisions.md, "Non-convex planar
// objects"): simple polygons refused when they are not simple, the general
// geometry against convex pieces and a sampled depth, step 1's rules on a
// U-shaped object built here (each made to fail once, the configurations
// placed by hand and checked after inverse kinematics), branch and bound
// against exhaustive search on random U-shaped scenarios, and the general
// rules against the convex ones on random convex scenarios.
#include "gtest_support.hpp"
#include "planar_step1.hpp"

#include <graspopt/generators.hpp>
#include <graspopt/geometry.hpp>
#include <graspopt/object.hpp>
#include <graspopt/search.hpp>
#include <graspopt/step1.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using graspopt::Rejection;
using graspopt::Scenario;
namespace geometry = graspopt::geometry;
using graspopt::kPi;

// A U opening up (+y): outer w × h centred on the origin, a notch nw wide
// and nd deep. Vertices 4 and 5 (the notch's bottom corners) are reflex.
std::vector<Vector3d> u_shape(double w = 0.06, double h = 0.04, double nw = 0.02, double nd = 0.025) {
  return {{-w / 2, -h / 2, 0}, {w / 2, -h / 2, 0},       {w / 2, h / 2, 0},        {nw / 2, h / 2, 0},
          {nw / 2, h / 2 - nd, 0}, {-nw / 2, h / 2 - nd, 0}, {-nw / 2, h / 2, 0}, {-w / 2, h / 2, 0}};
}

// Written here: the distance from p to the segment [a, b].
double dist_point_segment(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - a - t * ab).norm();
}

// ---------------------------------------------------------------- the polygon itself

TEST(Polygon, SimpleNonConvexAcceptedWithItsReflexVertices) {
  const auto u = u_shape();
  EXPECT_EQ(geometry::simple_polygon_problem(u), "");
  const geometry::SimplePolygon p(u);
  EXPECT_FALSE(p.convex);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(static_cast<bool>(p.reflex[i]), i == 4 || i == 5) << "vertex " << i;
  EXPECT_TRUE(geometry::SimplePolygon(graspopt::rectangle_object(0.05, 0.1, 1, 0.5).vertices).convex);
  // The notch is outside, the prongs inside.
  EXPECT_FALSE(p.contains({0.0, 0.01}));
  EXPECT_TRUE(p.contains({-0.02, 0.01}));
  EXPECT_TRUE(p.contains({0.02, 0.01}));
  EXPECT_TRUE(p.contains({0.0, -0.01}));
  // The bisector at a reflex corner points into the material: down-right of (0.01, -0.005).
  EXPECT_NEAR((p.inward_bisector(4) - Vector2d(1, -1).normalized()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((p.inward_bisector(0) - Vector2d(1, 1).normalized()).norm(), 0.0, 1e-15);
}

TEST(Polygon, BadPolygonsRefusedNamingTheFault) {
  auto problem = [](std::vector<Vector3d> v) { return geometry::simple_polygon_problem(v); };
  auto has = [](const std::string& s, const std::string& needle) { return s.find(needle) != std::string::npos; };
  // A bow tie: edges 1 and 3 cross.
  EXPECT_TRUE(has(problem({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), "edges 1 (vertex 1 to 2) and 3 (vertex 3 to 0) meet"));
  // A vertex on a non-neighbouring edge (touching itself).
  EXPECT_TRUE(has(problem({{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {1, 0.5, 0}, {1, 0, 0}, {0, 1, 0}}), "meet"));
  // Repeated vertices.
  auto u = u_shape();
  u.insert(u.begin() + 6, u[2]);
  EXPECT_TRUE(has(problem(u), "vertices 2 and 6 are the same point"));
  // Clockwise.
  u = u_shape();
  std::reverse(u.begin(), u.end());
  EXPECT_TRUE(has(problem(u), "clockwise"));
  // A vertex that does not turn; zero area (every vertex on one line).
  EXPECT_TRUE(has(problem({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}}), "vertex 1 lies on the line"));
  EXPECT_FALSE(problem({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}).empty());
  // Object validation names the field.
  graspopt::Object o = graspopt::rectangle_object(0.05, 0.1, 1, 0.5);
  o.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  EXPECT_INVALID(graspopt::validate(o), "object.vertices");
  o.vertices = u_shape();
  EXPECT_NO_THROW(graspopt::validate(o));
}

// The lamina's inertia of an L against two rectangles by the parallel-axis theorem.
TEST(Polygon, InertiaOfAnLIsItsTwoRectangles) {
  // L = A [0,2]×[0,1] ∪ B [0,1]×[1,2]; its centroid moved to the origin.
  const double aA = 2.0, aB = 1.0, area = aA + aB;
  const Vector2d cA(1.0, 0.5), cB(0.5, 1.5), c = (aA * cA + aB * cB) / area;
  std::vector<Vector3d> L = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  for (auto& v : L) v.head<2>() -= c;
  const double mass = 3.0, rho = mass / area;
  // Rectangle a × b about its own centre: Ixx = m b²/12, Iyy = m a²/12, Ixy = 0.
  auto about_c = [&](double a, double b, const Vector2d& ci) {
    const double m = rho * a * b;
    const Vector2d d = ci - c;
    return Eigen::Vector3d(m * b * b / 12 + m * d.y() * d.y(), m * a * a / 12 + m * d.x() * d.x(), m * d.x() * d.y());
  };
  const Vector3d s = about_c(2, 1, cA) + about_c(1, 1, cB);  // (Ixx, Iyy, ∫xy)
  const Eigen::Matrix3d I = graspopt::polygon_inertia(L, mass);
  EXPECT_NEAR(I(0, 0), s.x(), 1e-12);
  EXPECT_NEAR(I(1, 1), s.y(), 1e-12);
  EXPECT_NEAR(I(0, 1), -s.z(), 1e-12);
  EXPECT_NEAR(I(2, 2), s.x() + s.y(), 1e-12);
  EXPECT_GT(std::abs(s.z()), 0.1) << "an L has a product of inertia: the check can fail";
}

// Per-edge candidate points have inward normals beside reflex vertices too.
TEST(Polygon, PerEdgeNormalsPointInward) {
  const auto u = u_shape();
  const geometry::SimplePolygon p(u);
  const auto cs = graspopt::per_edge_candidates(u, 3);
  ASSERT_EQ(cs.size(), 24u);
  for (size_t i = 0; i < cs.size(); ++i) {
    const Vector2d x = cs[i].point.head<2>(), n = cs[i].normal.head<2>();
    EXPECT_TRUE(p.contains(x + 1e-4 * n)) << "candidate " << i;
    EXPECT_FALSE(p.contains(x - 1e-4 * n)) << "candidate " << i;
  }
}

// ---------------------------------------------------------------- the geometry against independent computations

// Distance to an L is the least distance to its two convex rectangles.
TEST(Polygon, DistanceToAnLIsTheLeastOverItsConvexPieces) {
  const std::vector<Vector3d> L = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  const geometry::ConvexPolygon A({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}}), B({{0, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}});
  const geometry::SimplePolygon P(L);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 3.0);
  int zero = 0, positive = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vector3d a(U(rng), U(rng), 0), b(U(rng), U(rng), 0);
    const Vector3d b2 = k % 4 == 0 ? Vector3d(a + 0.1 * (b - a)) : b;  // short segments too
    const double want = std::min(geometry::segment_polygon_distance(A, a, b2), geometry::segment_polygon_distance(B, a, b2));
    const double got = geometry::segment_polygon_distance(P, a, b2);
    ASSERT_NEAR(got, want, 1e-12) << "segment " << a.transpose() << " to " << b2.transpose();
    (want == 0.0 ? zero : positive)++;
  }
  EXPECT_GT(zero, 1000);
  EXPECT_GT(positive, 1000);
}

// Whether a segment reaches deeper than δ into the L, against its depth
// sampled finely (depth is 1-Lipschitz along the segment: a sample spacing h
// brackets the maximum within h).
TEST(Polygon, ReachesDeeperAgreesWithSampledDepth) {
  const std::vector<Vector3d> L = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  const geometry::SimplePolygon P(L);
  auto inside = [](const Vector2d& x) {  // A or B, open
    return (x.x() > 0 && x.x() < 2 && x.y() > 0 && x.y() < 1) || (x.x() > 0 && x.x() < 1 && x.y() > 0 && x.y() < 2) ||
           (x.x() > 0 && x.x() < 1 && std::abs(x.y() - 1) < 1e-300);
  };
  auto depth = [&](const Vector2d& x) {
    if (!inside(x)) return 0.0;
    double d = 1e300;
    for (size_t i = 0; i < L.size(); ++i) d = std::min(d, dist_point_segment(x, L[i].head<2>(), L[(i + 1) % L.size()].head<2>()));
    return d;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-0.5, 2.5), D(0.0, 0.4);
  int yes = 0, no = 0;
  const int trials = graspopt_test::budget(150, 3000);
  for (int k = 0; k < trials; ++k) {
    const Vector3d a(U(rng), U(rng), 0), b(U(rng), U(rng), 0);
    const double delta = D(rng);
    const int N = 4000;
    double m = 0.0;
    for (int s = 0; s <= N; ++s) m = std::max(m, depth((a + (b - a) * (double(s) / N)).head<2>()));
    const double h = (b - a).norm() / N;
    const bool got = geometry::segment_reaches_deeper(P, a, b, delta);
    if (m > delta) {
      EXPECT_TRUE(got) << k;
      ++yes;
    } else if (m + h < delta) {
      EXPECT_FALSE(got) << k;
      ++no;
    }
  }
  EXPECT_GT(yes, trials / 10);
  EXPECT_GT(no, trials / 10);
}

// A random convex polygon: n points on an ellipse at sorted random angles.
std::vector<Vector3d> random_convex(std::mt19937& rng, int n, double rx, double ry) {
  std::uniform_real_distribution<double> A(0.0, 2 * kPi);
  std::vector<double> t(n);
  for (double& x : t) x = A(rng);
  std::sort(t.begin(), t.end());
  std::vector<Vector3d> v;
  for (double x : t) v.emplace_back(rx * std::cos(x), ry * std::sin(x), 0.0);
  return v;
}

// On convex polygons the general functions are the convex ones.
TEST(Polygon, GeneralGeometryIsTheConvexOneOnConvexPolygons) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.5, 1.5), D(0.0, 0.3);
  int deeper = 0, distance_zero = 0;
  for (int k = 0; k < 300; ++k) {
    const auto v = random_convex(rng, 3 + k % 6, 1.0, 0.7);
    if (!geometry::simple_polygon_problem(v).empty()) continue;
    const geometry::ConvexPolygon C(v);
    const geometry::SimplePolygon S(v);
    ASSERT_TRUE(S.convex);
    for (int j = 0; j < 50; ++j) {
      const Vector3d a(U(rng), U(rng), 0), b(U(rng), U(rng), 0);
      ASSERT_NEAR(geometry::segment_polygon_distance(S, a, b), geometry::segment_polygon_distance(C, a, b), 1e-12);
      distance_zero += geometry::segment_polygon_distance(C, a, b) == 0.0;
      const double delta = D(rng), depth = geometry::segment_penetration_depth(C, a, b);
      if (std::abs(depth - delta) < 1e-9) continue;
      ASSERT_EQ(geometry::segment_reaches_deeper(S, a, b, delta), depth > delta) << "depth " << depth << " δ " << delta;
      deeper += depth > delta;
    }
  }
  EXPECT_GT(deeper, 1000);
  EXPECT_GT(distance_zero, 1000);
}

// ---------------------------------------------------------------- step 1 on the U, one finger placed by hand

// One finger of links l1, l2 (first joint at the base), its elbow turning
// clockwise (θ2 < 0) or not, at one pose (B_r), the U as the object with
// the given candidate points.
Scenario one_finger(double l1, double l2, bool clockwise, std::vector<graspopt::CandidatePoint> points) {
  Scenario s;
  s.name = "u-one-finger";
  const double lo = clockwise ? -kPi + 1e-3 : 1e-3, hi = clockwise ? -1e-3 : kPi - 1e-3;
  s.hand.fingers.emplace_back(std::vector<graspopt::Link>{graspopt::rod_link(l1, 0.02, -kPi, kPi),
                                                          graspopt::rod_link(l2, 0.02, lo, hi)});
  s.object.vertices = u_shape();
  s.object.mass = 0.2;
  s.object.inertia = graspopt::polygon_inertia(s.object.vertices, s.object.mass);
  s.object.friction = 0.5;
  s.object.candidates = std::move(points);
  s.poses = {graspopt::Pose::Identity()};
  s.sets.accelerations = {{Eigen::VectorXd::Zero(3)}};
  s.sets.wrenches = {graspopt::half_circle_wrenches(1.0, 3, s.object.mass)};
  s.search.bases = {Vector3d::Zero()};
  return s;
}

struct Placed {
  Vector3d base, elbow, tip;
};

// The finger's base for an elbow at `elbow` with link 1 along `dir` (unit).
Placed place(const Vector2d& elbow, const Vector2d& dir, double l1, const Vector2d& tip) {
  return {Vector3d(elbow.x() - l1 * dir.x(), elbow.y() - l1 * dir.y(), 0), Vector3d(elbow.x(), elbow.y(), 0),
          Vector3d(tip.x(), tip.y(), 0)};
}

// Step 1 of the finger with its tip at candidate 0; checks that inverse
// kinematics found the configuration placed.
graspopt::FingerTrack track(const Scenario& s, const Placed& p) {
  const auto step1 = graspopt::make_step1(s);
  graspopt::FingerWorkspace ws(s.hand.fingers[0]);
  graspopt::FingerTrack t = step1->track_finger(0, graspopt::palm_pose(p.base, Eigen::Matrix3d::Identity()), 0, ws);
  if (t.rejection != Rejection::Unreachable && t.rejection != Rejection::JointLimits) {
    EXPECT_NEAR((t.reference.points.col(1) - p.elbow).norm(), 0.0, 1e-9) << "not the elbow placed";
    EXPECT_NEAR((t.reference.points.col(2) - p.tip).norm(), 0.0, 1e-9) << "not the tip placed";
  }
  if (t.feasible()) step1->add_mechanics(ws, t);
  return t;
}

Vector2d unit(double degrees) { return {std::cos(degrees * kPi / 180), std::sin(degrees * kPi / 180)}; }

// The notch's bottom (edge 4, y = −0.005) at its middle, normal down into the material.
const graspopt::CandidatePoint kNotchBottom{{0.0, -0.005, 0.0}, {0.0, -1.0, 0.0}};

TEST(PolygonStep1, LinkThroughTheNotchIsLegal) {
  const double l = 0.03;
  const Vector2d tip(0.0, -0.005), elbow = tip + l * Vector2d(0.12, 1.0).normalized();
  const Placed p = place(elbow, {1.0, 0.0}, l, tip);  // link 1 along +x, above the U
  const Scenario s = one_finger(l, l, true, {kNotchBottom});
  const auto t = track(s, p);
  EXPECT_EQ(t.rejection, Rejection::None);
  EXPECT_FALSE(t.enveloping());
  // The convex hull would have refused it: link 2 meets the hull (the outer rectangle).
  const geometry::ConvexPolygon hull({{-0.03, -0.02, 0}, {0.03, -0.02, 0}, {0.03, 0.02, 0}, {-0.03, 0.02, 0}});
  EXPECT_EQ(geometry::segment_polygon_distance(hull, p.elbow, p.tip + Vector3d(0, 0.001, 0)), 0.0);
}

TEST(PolygonStep1, LastLinkThroughAProngIsRefused) {
  // Link 2 from the right, across the right prong, to the notch's bottom; its
  // joint outside the bottom's line (the convex rule alone would pass it).
  const double l = 0.04;
  const Vector2d tip(0.0, -0.005), elbow = tip + l * unit(30);
  ASSERT_GT(elbow.x(), 0.03);
  const Placed p = place(elbow, {0.0, -1.0}, l, tip);  // link 1 down, right of the U
  const Scenario s = one_finger(l, l, true, {kNotchBottom});
  EXPECT_EQ(track(s, p).rejection, Rejection::LinkObject);
  // The same elbow and tip turned through the notch pass: only the prong refused it.
  const Vector2d elbow2 = tip + l * unit(85);
  EXPECT_EQ(track(s, place(elbow2, {1.0, 0.0}, l, tip)).rejection, Rejection::None);
}

TEST(PolygonStep1, FirstLinkThroughAProngIsRefused) {
  const double l = 0.03;
  const Vector2d tip(0.0, -0.005), elbow = tip + l * Vector2d(-0.12, 1.0).normalized();
  const Placed p = place(elbow, unit(22), l, tip);  // link 1 up-right, from low on the left of the U
  ASSERT_LT(p.base.x(), -0.03);
  const double t_mid = (-0.02 - p.base.x()) / (p.elbow.x() - p.base.x());  // link 1 over the left prong's middle
  ASSERT_TRUE(geometry::SimplePolygon(u_shape()).contains((p.base + t_mid * (p.elbow - p.base)).head<2>()))
      << "link 1 was meant to cross the left prong";
  for (const auto& v : u_shape()) ASSERT_GT(dist_point_segment(v.head<2>(), p.base.head<2>(), p.elbow.head<2>()), 0.001);
  const Scenario s = one_finger(l, l, true, {kNotchBottom});
  EXPECT_EQ(track(s, p).rejection, Rejection::LinkObject);
}

// Link 1 passes δ/2 above the U's top-left corner (vertex 7, convex): an
// enveloping contact there, its normal perpendicular to the link, into the object.
TEST(PolygonStep1, EnvelopingAConvexVertexIsAccepted) {
  const double l = 0.03, s_gap = 0.0005, beta = 20.0;
  const Vector2d corner(-0.03, 0.02), along = unit(beta), up(-along.y(), along.x());
  // The elbow left of the corner, on the line δ/2 above it.
  const double xe = -0.035, ye = (up.dot(corner) + s_gap - up.x() * xe) / up.y();
  const Vector2d elbow(xe, ye), tip(-0.03, ye - std::sqrt(l * l - 0.005 * 0.005));
  ASSERT_GT(tip.y(), -0.02 + 0.001);
  const Placed p = place(elbow, -along, l, tip);  // link 1 from up-right down to the elbow
  ASSERT_NEAR(dist_point_segment(corner, p.base.head<2>(), p.elbow.head<2>()), s_gap, 1e-12);
  const Scenario s = one_finger(l, l, false, {{{-0.03, tip.y(), 0}, {1, 0, 0}}});
  const auto t = track(s, p);
  ASSERT_EQ(t.rejection, Rejection::None);
  ASSERT_EQ(t.reference.enveloping.size(), 2);
  EXPECT_EQ(t.reference.enveloping[0], 7);
  ASSERT_TRUE(t.reference.has_mechanics());
  const auto& contacts = t.reference.state->contacts;
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_EQ(contacts[1].kind, graspopt::ContactKind::Enveloping);
  EXPECT_NEAR((contacts[1].point.head<2>() - corner).norm(), 0.0, 1e-15);
  EXPECT_NEAR((contacts[1].normal.head<2>() + up).norm(), 0.0, 1e-12) << "perpendicular to link 1, down into the U";
}

// Link 1 ends δ/2 from a reflex corner (vertex 4), clear of the object: refused.
TEST(PolygonStep1, NearAReflexVertexIsRefused) {
  const double l = 0.03;
  const Vector2d corner(0.01, -0.005), elbow = corner + 0.0005 * Vector2d(-1, 1).normalized();
  const Vector2d tip(-0.01, elbow.y() + std::sqrt(l * l - std::pow(elbow.x() + 0.01, 2)));
  ASSERT_LT(tip.y(), 0.02 - 0.001);
  const Placed p = place(elbow, unit(-60), l, tip);
  for (int v = 0; v < 8; ++v)
    if (v != 4) ASSERT_GT(dist_point_segment(u_shape()[v].head<2>(), p.base.head<2>(), p.elbow.head<2>()), 0.001);
  EXPECT_GT(geometry::segment_polygon_distance(geometry::SimplePolygon(u_shape()), p.base, p.elbow), 1e-4);
  // The inner wall of the left prong (edge 5, x = −0.01), normal −x into the prong.
  const Scenario s = one_finger(l, l, true, {{{-0.01, tip.y(), 0}, {-1, 0, 0}}});
  EXPECT_EQ(track(s, p).rejection, Rejection::LinkObject);
  // The same finger a little farther from the corner (beyond δ) passes.
  const Vector2d elbow2 = corner + 0.002 * Vector2d(-1, 1).normalized();
  const Vector2d tip2(-0.01, elbow2.y() + std::sqrt(l * l - std::pow(elbow2.x() + 0.01, 2)));
  const Scenario s2 = one_finger(l, l, true, {{{-0.01, tip2.y(), 0}, {-1, 0, 0}}});
  EXPECT_EQ(track(s2, place(elbow2, unit(-60), l, tip2)).rejection, Rejection::None);
}

// Link 1 envelops vertex 6 (convex) but then crosses the right prong, deeper than δ.
TEST(PolygonStep1, EnvelopingButDeeperThanDeltaIsRefused) {
  const double l1 = 0.06, l2 = 0.015;
  const Vector2d v6(-0.01, 0.02), along = unit(-30), up(-along.y(), along.x());
  const double xe = 0.033, ye = (up.dot(v6) + 0.0005 - up.x() * xe) / up.y();
  const Vector2d elbow(xe, ye), tip(0.03, ye + std::sqrt(l2 * l2 - 0.003 * 0.003));
  const Placed p = place(elbow, along, l1, tip);
  ASSERT_LT(p.base.x(), -0.01);
  for (int v = 0; v < 8; ++v)
    if (v != 6) ASSERT_GT(dist_point_segment(u_shape()[v].head<2>(), p.base.head<2>(), p.elbow.head<2>()), 0.001);
  ASSERT_NEAR(dist_point_segment(v6, p.base.head<2>(), p.elbow.head<2>()), 0.0005, 1e-12);
  ASSERT_TRUE(geometry::segment_reaches_deeper(geometry::SimplePolygon(u_shape()), p.base, p.elbow, 0.005));
  const Scenario s = one_finger(l1, l2, false, {{{0.03, tip.y(), 0}, {-1, 0, 0}}});
  EXPECT_EQ(track(s, p).rejection, Rejection::LinkObject);
}

// A one-link finger's tip at a reflex corner (vertex 4): its joint must be
// outside the lines of both sides there. Inside the right prong it is
// outside the bottom's line only, and no other side is near: refused.
TEST(PolygonStep1, TipAtAReflexCornerNeedsTheOutsideOfBothSides) {
  const double l = 0.02;
  const Vector3d corner(0.01, -0.005, 0);
  Scenario s = one_finger(l, l, true, {{corner, Vector3d(1, -1, 0).normalized()}});
  s.hand.fingers = {graspopt::Finger({graspopt::rod_link(l, 0.02, -kPi, kPi)})};
  auto verdict = [&](const Vector3d& dir) {
    const Vector3d base = corner + l * dir;
    const auto step1 = graspopt::make_step1(s);
    graspopt::FingerWorkspace ws(s.hand.fingers[0]);
    const auto t = step1->track_finger(0, graspopt::palm_pose(base, Eigen::Matrix3d::Identity()), 0, ws);
    return t.rejection;
  };
  const Vector3d in_prong(0.8, 0.6, 0), in_notch(-0.6, 0.8, 0);
  ASSERT_TRUE(geometry::SimplePolygon(u_shape()).contains((corner + l * in_prong).head<2>()));
  EXPECT_EQ(verdict(in_prong), Rejection::LinkObject);
  EXPECT_EQ(verdict(in_notch), Rejection::None);
}

// The palm through the notch is clear; across a prong it touches.
TEST(PolygonStep1, BaseInTheNotchIsClear) {
  Scenario s = one_finger(0.03, 0.03, true, {kNotchBottom});
  s.hand.base_segments = {{Vector3d(-0.005, 0.0, 0), Vector3d(0.005, 0.01, 0)}};
  EXPECT_TRUE(graspopt::make_step1(s)->base_clear(graspopt::Pose::Identity()));
  s.hand.base_segments = {{Vector3d(-0.02, 0.01, 0), Vector3d(0.0, 0.01, 0)}};
  EXPECT_FALSE(graspopt::make_step1(s)->base_clear(graspopt::Pose::Identity()));
}

// ---------------------------------------------------------------- searches

// A two-finger hand under an object (its first joints 0.03 apart), fingers
// curling inward, a 3 × 3 base grid, S_B: rotations about a point.
Scenario two_finger_scenario(std::mt19937& rng, std::vector<Vector3d> vertices, int per_edge, double gap = 0.02) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Scenario s;
  s.name = "polygon-random";
  const graspopt::SpacedBase base = graspopt::spaced_base(2, 0.03);
  const double l = 0.04 + 0.02 * U(rng), m = 0.025;
  s.hand.fingers.emplace_back(std::vector<graspopt::Link>{graspopt::rod_link(l, m, 0.0, kPi), graspopt::rod_link(l, m, -kPi, 0.0)},
                              base.mounts[0], "finger 1");
  s.hand.fingers.emplace_back(std::vector<graspopt::Link>{graspopt::rod_link(l, m, 0.0, kPi), graspopt::rod_link(l, m, 0.0, kPi)},
                              base.mounts[1], "finger 2");
  s.hand.base_segments.push_back(base.segment);
  const double mass = 0.1 + 0.3 * U(rng);
  s.object.vertices = std::move(vertices);
  s.object.mass = mass;
  s.object.inertia = graspopt::polygon_inertia(s.object.vertices, mass);
  s.object.friction = 0.4 + 0.5 * U(rng);
  s.object.candidates = graspopt::per_edge_candidates(s.object.vertices, per_edge);
  const Vector3d pivot(0.01 * (U(rng) - 0.5), -0.02, 0.0);
  const double a = 0.05 + 0.1 * U(rng);
  s.poses = graspopt::rotation_workspace(pivot, {-a, 0.0, a});
  s.sets.accelerations = graspopt::rotation_accelerations(s.poses, pivot, {0.5, -0.5});
  s.sets.wrenches.assign(s.poses.size(), graspopt::half_circle_wrenches(0.5 + U(rng), 5, mass));
  double ymin = 0.0;
  for (const auto& v : s.object.vertices) ymin = std::min(ymin, v.y());
  const double bx = 0.01 * (U(rng) - 0.5), by = ymin - gap - 0.02 * U(rng);
  for (double dx : {-0.01, 0.0, 0.01})
    for (double dy : {-0.01, 0.0, 0.01}) s.search.bases.push_back({bx + dx, by + dy, 0.0});
  s.search.grid_nx = s.search.grid_ny = 3;
  return s;
}

// A U opening down (toward the hand), random proportions, centroid at the origin.
std::vector<Vector3d> random_u(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  // The notch wider than the fingers' first joints are apart (0.03): they can reach into it.
  const double nw = 0.035 + 0.01 * U(rng), w = nw + 0.024 + 0.016 * U(rng), h = 0.04 + 0.02 * U(rng),
               nd = (0.5 + 0.3 * U(rng)) * h;
  std::vector<Vector3d> v = u_shape(w, h, nw, nd);
  for (auto& x : v) x = Vector3d(-x.x(), -x.y(), 0);  // turned half a turn: still counter-clockwise, opening down
  const double area = w * h - nw * nd;
  const double cy = (-(nw * nd) * (-(h / 2 - nd / 2))) / area;  // the notch's centre was at +(h/2 − nd/2) before the turn
  for (auto& x : v) x.y() -= cy;
  return v;
}

TEST(PolygonSearch, BranchAndBoundEqualsExhaustiveOnUShapes) {
  int with_feasible = 0, with_notch_tip = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    std::mt19937 rng(seed);
    const Scenario s = two_finger_scenario(rng, random_u(rng), 3, 0.0);
    ASSERT_NO_THROW(graspopt::validate(s));
    // The centroid is at the origin (the first moments vanish).
    Eigen::Vector2d first = Eigen::Vector2d::Zero();
    double area2 = 0;
    const auto& v = s.object.vertices;
    for (size_t i = 0; i < v.size(); ++i) {
      const auto &p = v[i], &q = v[(i + 1) % v.size()];
      const double c = p.x() * q.y() - q.x() * p.y();
      area2 += c;
      first += c * (p + q).head<2>();
    }
    ASSERT_NEAR(first.norm() / (3 * area2), 0.0, 1e-15);
    graspopt::SearchOptions o;
    o.threads = 1;
    o.keep_values = true;
    const auto bb = graspopt::solve(s, o);
    // Feasible candidates with a fingertip on the notch's sides (edges 3, 4, 5).
    for (const auto& v : bb.values)
      for (int pt : graspopt::candidate_at(s, v.index).points) with_notch_tip += pt / 3 >= 3 && pt / 3 <= 5;
    o.exhaustive = true;
    const auto ex = graspopt::solve(s, o);
    EXPECT_EQ(bb.status, ex.status) << "seed " << seed;
    EXPECT_EQ(bb.stats.feasible, ex.stats.feasible);
    EXPECT_EQ(bb.optimum_index, ex.optimum_index) << "seed " << seed;
    if (bb.status == graspopt::SearchStatus::Optimal) {
      EXPECT_NEAR(bb.rho, ex.rho, 1e-12) << "seed " << seed;
      ++with_feasible;
    }
  }
  EXPECT_GE(with_feasible, 5) << "the family must give searches to compare";
  EXPECT_GT(with_notch_tip, 0) << "fingertips in the notch must be among the feasible candidates";
  std::printf("U-shaped searches with an optimum: %d, feasible fingertips in the notch: %d\n", with_feasible, with_notch_tip);
}

// Convex objects: the general rules give step 1's every answer exactly as
// the convex rules do (tracks, contacts, base and finger tests).
TEST(PolygonSearch, GeneralRulesEqualConvexRulesOnConvexObjects) {
  long feasible = 0, enveloping = 0, tracks = 0;
  for (unsigned seed = 1; seed <= 8; ++seed) {
    std::mt19937 rng(100 + seed);
    std::vector<Vector3d> v = random_convex(rng, 3 + seed % 5, 0.025 + 0.01 * (seed % 3), 0.04);
    if (!geometry::simple_polygon_problem(v).empty()) continue;
    Scenario s = two_finger_scenario(rng, v, 5);
    // A paper-like enveloping chance: the rectangle for every other seed.
    if (seed % 2 == 0) {
      s.object.vertices = graspopt::rectangle_object(0.05, 0.1, 1.0, 0.5).vertices;
      s.object.inertia = graspopt::polygon_inertia(s.object.vertices, s.object.mass);
      s.object.candidates = graspopt::side_candidates(0.05, 0.1, 10, 0);
      s.search.bases.clear();
      for (double bx : {0.0, 0.005, 0.01, 0.015, 0.02})
        for (double by : {-0.075, -0.07, -0.065, -0.06, -0.055}) s.search.bases.push_back({bx, by, 0.0});
      s.search.grid_nx = s.search.grid_ny = 5;
      s.hand = graspopt::Hand{};
      const graspopt::SpacedBase base = graspopt::spaced_base(2, 0.03);
      s.hand.fingers.emplace_back(std::vector<graspopt::Link>{graspopt::rod_link(0.05, 0.025, kPi / 2, kPi), graspopt::rod_link(0.05, 0.025, -kPi, 0.0)},
                                  base.mounts[0], "finger 1");
      s.hand.fingers.emplace_back(std::vector<graspopt::Link>{graspopt::rod_link(0.05, 0.025, 0.0, kPi / 2), graspopt::rod_link(0.05, 0.025, 0.0, kPi)},
                                  base.mounts[1], "finger 2");
      s.hand.base_segments.push_back(base.segment);
      s.poses = graspopt::rotation_workspace({-0.005, -0.065, 0}, {-0.2, -0.1, 0.0, 0.1, 0.2});
      s.sets.accelerations = graspopt::rotation_accelerations(s.poses, {-0.005, -0.065, 0}, {0.5, -0.5});
      s.sets.wrenches.assign(s.poses.size(), graspopt::half_circle_wrenches(4.0, 5, s.object.mass));
    }
    ASSERT_NO_THROW(graspopt::validate(s));
    ASSERT_TRUE(geometry::SimplePolygon(s.object.vertices).convex);
    const auto convex = graspopt::detail::make_planar_step1(s, false);
    const auto general = graspopt::detail::make_planar_step1(s, true);
    const int P = static_cast<int>(s.object.candidates.size());
    for (size_t b = 0; b < s.search.bases.size(); ++b) {
      const graspopt::Pose palm = s.search.palm(b);
      ASSERT_EQ(convex->base_clear(palm), general->base_clear(palm));
      std::vector<std::vector<graspopt::FingerTrack>> tc(2), tg(2);
      for (int f = 0; f < 2; ++f) {
        graspopt::FingerWorkspace ws(s.hand.fingers[f]);
        for (int pt = 0; pt < P; ++pt) {
          auto a = convex->track_finger(f, palm, pt, ws), g = general->track_finger(f, palm, pt, ws);
          ++tracks;
          ASSERT_EQ(a.rejection, g.rejection) << "seed " << seed << " base " << b << " finger " << f << " point " << pt;
          ASSERT_EQ(a.failed_pose, g.failed_pose);
          if (a.feasible()) {
            ++feasible;
            enveloping += a.enveloping();
            convex->add_mechanics(ws, a);
            general->add_mechanics(ws, g);
            for (size_t i = 0; i <= a.poses.size(); ++i) {
              const auto& fa = i == 0 ? a.reference : a.poses[i - 1];
              const auto& fg = i == 0 ? g.reference : g.poses[i - 1];
              ASSERT_EQ(fa.q, fg.q);
              ASSERT_EQ(fa.enveloping, fg.enveloping);
              ASSERT_EQ(fa.state->contacts.size(), fg.state->contacts.size());
              for (size_t c = 0; c < fa.state->contacts.size(); ++c) {
                ASSERT_EQ(fa.state->contacts[c].point, fg.state->contacts[c].point);
                ASSERT_EQ(fa.state->contacts[c].normal, fg.state->contacts[c].normal);
              }
            }
          }
          tc[f].push_back(std::move(a));
          tg[f].push_back(std::move(g));
        }
      }
      for (int p1 = 0; p1 < P; ++p1)
        for (int p2 = 0; p2 < P; ++p2) {
          if (p1 == p2 || !tc[0][p1].feasible() || !tc[1][p2].feasible()) continue;
          ASSERT_EQ(convex->fingers_clear({&tc[0][p1], &tc[1][p2]}), general->fingers_clear({&tg[0][p1], &tg[1][p2]}));
        }
    }
  }
  EXPECT_GT(feasible, 200) << "of " << tracks << " tracks";
  EXPECT_GE(enveloping, 10);
  std::printf("tracks %ld, feasible %ld, enveloping %ld\n", tracks, feasible, enveloping);
}

}  // namespace
