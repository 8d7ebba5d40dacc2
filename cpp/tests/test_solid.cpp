// Tests of the spatial foundations: 3-D shapes, their mass properties,
// their candidate contact points and the spatial workspace / required-set
// generators. Values come from closed forms, sums of boxes, the
// parallel-axis theorem and hand derivations written here.
#include "gtest_support.hpp"

#include "graspopt/errors.hpp"
#include "graspopt/generators.hpp"
#include "graspopt/solid.hpp"
#include "graspopt/spatial_generators.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace graspopt;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// The box [lo, hi] as 8 corners and 12 outward triangles, written independently of box_polyhedron.
TriangleMesh box_mesh(const Vector3d& lo, const Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  // quads (CCW from outside) split in two
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  return m;
}

TriangleMesh merged(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  const int off = static_cast<int>(a.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles) m.triangles.push_back(t + Eigen::Vector3i::Constant(off));
  return m;
}

// Inertia of a uniform box of `mass` with half-extents h about its centre.
Matrix3d box_inertia(const Vector3d& h, double mass) {
  return Vector3d(mass * (h.y() * h.y() + h.z() * h.z()) / 3.0, mass * (h.z() * h.z() + h.x() * h.x()) / 3.0,
                  mass * (h.x() * h.x() + h.y() * h.y()) / 3.0)
      .asDiagonal();
}

// Parallel-axis theorem: the inertia about a point at −d from the centre of mass.
Matrix3d shifted_inertia(const Matrix3d& about_com, double mass, const Vector3d& d) {
  return about_com + mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
}

template <class F>
void expect_invalid(F&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument containing '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// Distance from x to the triangle's plane, and whether its projection lies inside the triangle.
bool on_triangle(const TriangleMesh& m, const Eigen::Vector3i& t, const Vector3d& x, double tol) {
  const Vector3d a = m.vertices[t(0)], b = m.vertices[t(1)], c = m.vertices[t(2)];
  const Vector3d n = (b - a).cross(c - a).normalized();
  if (std::abs(n.dot(x - a)) > tol) return false;
  return n.dot((b - a).cross(x - a)) >= -tol && n.dot((c - b).cross(x - b)) >= -tol && n.dot((a - c).cross(x - c)) >= -tol;
}

}  // namespace

// ------------------------------------------------------------ mass properties

TEST(SolidMass, BoxMeshEqualsClosedForm) {
  const Vector3d h(0.03, 0.05, 0.02);
  const double density = 700.0;
  const MassProperties closed = mass_properties(Box{h}, density);
  EXPECT_NEAR(closed.volume, 8 * 0.03 * 0.05 * 0.02, 1e-18);
  EXPECT_NEAR(closed.mass, density * closed.volume, 1e-15);
  EXPECT_LT((closed.inertia - box_inertia(h, closed.mass)).norm(), 1e-18);
  for (const TriangleMesh& mesh : {box_mesh(-h, h), surface_mesh(Box{h})}) {
    const MassProperties m = mass_properties(mesh, density);
    EXPECT_NEAR(m.volume, closed.volume, 1e-15);
    EXPECT_LT(m.centroid.norm(), 1e-15);
    EXPECT_LT((m.inertia - closed.inertia).norm(), 1e-12 * closed.inertia.norm());
  }
}

TEST(SolidMass, CylinderTessellationConvergesToClosedForm) {
  const Cylinder cyl{0.02, 0.1};
  const MassProperties closed = mass_properties(cyl, 1000.0);
  EXPECT_NEAR(closed.volume, kPi * 0.02 * 0.02 * 0.1, 1e-15);
  const double m = closed.mass;
  EXPECT_NEAR(closed.inertia(0, 0), m * (3 * 0.0004 + 0.01) / 12, 1e-15);
  EXPECT_NEAR(closed.inertia(2, 2), m * 0.0004 / 2, 1e-15);
  for (int sides : {64, 1024}) {
    const MassProperties t = mass_properties(surface_mesh(cyl, sides), 1000.0);
    // The inscribed n-gon has area (n/2) r² sin(2π/n): the volume is exact for it.
    EXPECT_NEAR(t.volume, sides / 2.0 * 0.0004 * std::sin(2 * kPi / sides) * 0.1, 1e-16);
    const double rel = 2 * kPi * kPi / (3.0 * sides * sides) * 2;  // O(1/n²) polygon error, with margin
    EXPECT_NEAR(t.volume, closed.volume, rel * closed.volume);
    EXPECT_LT(t.centroid.norm(), 1e-15);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(t.inertia(k, k), closed.inertia(k, k), 2 * rel * closed.inertia(k, k));
    EXPECT_LT(std::abs(t.inertia(0, 1)) + std::abs(t.inertia(0, 2)) + std::abs(t.inertia(1, 2)), 1e-12 * m * 0.01);
  }
}

TEST(SolidMass, ShiftedAndRotatedMeshFollowsParallelAxisAndRotation) {
  const Vector3d h(0.04, 0.01, 0.025);
  const double density = 2.0;
  const MassProperties at_origin = mass_properties(Box{h}, density);
  const Matrix3d R = Eigen::AngleAxisd(0.7, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Vector3d t(0.3, -0.1, 0.2);
  TriangleMesh mesh = box_mesh(-h, h);
  for (auto& v : mesh.vertices) v = R * v + t;
  const MassProperties m = mass_properties(mesh, density);
  EXPECT_NEAR(m.volume, at_origin.volume, 1e-15);
  EXPECT_LT((m.centroid - t).norm(), 1e-14);
  const Matrix3d expected = R * at_origin.inertia * R.transpose();
  EXPECT_LT((m.inertia - expected).norm(), 1e-10 * expected.norm());
  // The same mesh about the frame origin: the parallel-axis theorem (from the second moments).
  const Matrix3d about_origin = shifted_inertia(m.inertia, m.mass, m.centroid);
  const Matrix3d by_hand = shifted_inertia(expected, at_origin.mass, t);
  EXPECT_LT((about_origin - by_hand).norm(), 1e-10 * by_hand.norm());
}

TEST(SolidMass, NonConvexLShapeIsTheSumOfItsBoxes) {
  // L in x-y, depth 1: box A [0,2]×[0,1]×[0,1] and box B [0,1]×[1,3]×[0,1], as one closed surface.
  const std::vector<Eigen::Vector2d> outline = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  TriangleMesh L;
  for (double z : {0.0, 1.0})
    for (const auto& p : outline) L.vertices.emplace_back(p.x(), p.y(), z);
  const int n = 6;
  // Caps: the outline split into convex pieces (0,1,2,3), (0,3,4,5); bottom reversed.
  const int caps[4][3] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
  for (const auto& c : caps) {
    L.triangles.emplace_back(n + c[0], n + c[1], n + c[2]);
    L.triangles.emplace_back(c[0], c[2], c[1]);
  }
  for (int k = 0; k < n; ++k) {
    const int a = k, b = (k + 1) % n;
    L.triangles.emplace_back(a, b, n + b);
    L.triangles.emplace_back(a, n + b, n + a);
  }
  const MassProperties m = mass_properties(L, 1.0);
  // Two unit-density boxes: volumes 2 and 2, centres (1, .5, .5) and (.5, 2, .5).
  const Vector3d ca(1, 0.5, 0.5), cb(0.5, 2, 0.5);
  const double va = 2, vb = 2;
  const Vector3d c = (va * ca + vb * cb) / (va + vb);
  const Matrix3d I = shifted_inertia(box_inertia({1, 0.5, 0.5}, va), va, ca - c) +
                     shifted_inertia(box_inertia({0.5, 1, 0.5}, vb), vb, cb - c);
  EXPECT_NEAR(m.volume, 4.0, 1e-13);
  EXPECT_LT((m.centroid - c).norm(), 1e-13);
  EXPECT_LT((m.inertia - I).norm(), 1e-12);
  EXPECT_GT(std::abs(m.inertia(0, 1)), 0.1);  // the product of inertia is there, not only the diagonal
  // with_mass rescales the same solid.
  const MassProperties heavy = with_mass(m, 8.0);
  EXPECT_NEAR(heavy.mass, 8.0, 1e-15);
  EXPECT_LT((heavy.inertia - 2.0 * I).norm(), 1e-12);
}

TEST(SolidMass, BadMeshesAreNamed) {
  const Vector3d h(1, 1, 1);
  TriangleMesh open = box_mesh(-h, h);
  open.triangles.pop_back();
  expect_invalid([&] { check_closed_mesh(open); }, "not closed");
  TriangleMesh flipped = box_mesh(-h, h);
  std::swap(flipped.triangles[0](1), flipped.triangles[0](2));
  expect_invalid([&] { check_closed_mesh(flipped); }, "not consistently oriented");
  TriangleMesh inward = box_mesh(-h, h);
  for (auto& t : inward.triangles) std::swap(t(1), t(2));
  expect_invalid([&] { check_closed_mesh(inward); }, "inward facing");
  TriangleMesh out_of_range = box_mesh(-h, h);
  out_of_range.triangles[3](2) = 8;
  expect_invalid([&] { check_closed_mesh(out_of_range); }, "mesh.triangles[3]: vertex index 8 out of range");
  TriangleMesh flat = box_mesh(-h, h);
  flat.triangles[5] = Eigen::Vector3i(0, 0, 1);
  expect_invalid([&] { check_closed_mesh(flat); }, "mesh.triangles[5]: has zero area");
  expect_invalid([&] { check_closed_mesh(TriangleMesh{}); }, "no triangles");
  expect_invalid([&] { mass_properties(box_mesh(-h, h), 0.0); }, "density");
  // The same surface twice over the same vertices: every edge has four triangles.
  TriangleMesh doubled = box_mesh(-h, h);
  const auto once = doubled.triangles;
  doubled.triangles.insert(doubled.triangles.end(), once.begin(), once.end());
  expect_invalid([&] { check_closed_mesh(doubled); }, "both traverse edge");
  // Two separate closed shells are one solid of both volumes.
  const TriangleMesh two = merged(box_mesh(-h, h), box_mesh(Vector3d(2, 2, 2), Vector3d(3, 4, 5)));
  EXPECT_NEAR(mass_properties(two, 1.0).volume, 8.0 + 6.0, 1e-12);
}

// --------------------------------------------------------------------- hull

TEST(SolidHull, CubeWithInteriorAndDuplicatePointsGivesSixSquares) {
  std::vector<Vector3d> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  pts.emplace_back(0.1, 0.2, -0.3);  // inside
  pts.emplace_back(1, 0, 0);         // middle of the +x face
  pts.emplace_back(1, 1, 0);         // middle of an edge
  pts.push_back(pts[3]);             // duplicate
  const ConvexPolyhedron hull = convex_hull(pts);
  EXPECT_EQ(hull.vertices.size(), 8u);
  ASSERT_EQ(hull.faces.size(), 6u);
  for (const PolyhedronFace& f : hull.faces) {
    EXPECT_EQ(f.vertices.size(), 4u);
    EXPECT_NEAR(f.normal.norm(), 1.0, 1e-15);
    EXPECT_NEAR(f.normal.cwiseAbs().maxCoeff(), 1.0, 1e-12);  // axis aligned
    EXPECT_NEAR(f.offset, 1.0, 1e-12);
    for (size_t k = 0; k < f.vertices.size(); ++k) {
      const Vector3d a = hull.vertices[f.vertices[k]], b = hull.vertices[f.vertices[(k + 1) % 4]],
                     c = hull.vertices[f.vertices[(k + 2) % 4]];
      EXPECT_GT((b - a).cross(c - b).dot(f.normal), 0.0);  // counter-clockwise seen from outside
    }
  }
  const MassProperties m = mass_properties(hull, 1.0);
  EXPECT_NEAR(m.volume, 8.0, 1e-12);
  EXPECT_LT((m.inertia - box_inertia({1, 1, 1}, 8.0)).norm(), 1e-11);
}

TEST(SolidHull, TetrahedronMassByHand) {
  // Unit right tetrahedron: volume 1/6, centroid (1/4, 1/4, 1/4),
  // ∫x² dV = 1/60, ∫xy dV = 1/120 (about the origin).
  const ConvexPolyhedron t = convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  EXPECT_EQ(t.faces.size(), 4u);
  const MassProperties m = mass_properties(t, 1.0);
  EXPECT_NEAR(m.volume, 1.0 / 6, 1e-15);
  EXPECT_LT((m.centroid - Vector3d::Constant(0.25)).norm(), 1e-15);
  const double xx = 2.0 / 60 - m.volume * 2 * 0.0625, xy = -(1.0 / 120 - m.volume * 0.0625);
  EXPECT_NEAR(m.inertia(0, 0), xx, 1e-15);
  EXPECT_NEAR(m.inertia(0, 1), xy, 1e-15);
  EXPECT_NEAR(m.inertia(1, 2), xy, 1e-15);
}

TEST(SolidHull, DegenerateInputIsRefused) {
  expect_invalid([] { convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}); }, "at least 4 vertices");
  expect_invalid([] { convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}}); }, "coplanar");
  expect_invalid([] { convex_hull({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}}); }, "collinear");
  expect_invalid([] { convex_hull({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}); }, "coincide");
  expect_invalid([] { convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, NAN}}); }, "vertices[3]");
}

// The hull against a brute force written here: every plane through three of the points that leaves all the
// points on one side (within the tolerance) is a face plane, each face once; a hull vertex is a point on three
// face planes or more. Plain doubles: the tests compile without optimisation.
struct ReferencePlane {
  std::array<double, 3> n;
  double d;
  double area;  // twice the area of the triangle through three points it was found by
};

std::vector<ReferencePlane> brute_force_face_planes(const std::vector<Vector3d>& pts, double tol) {
  const size_t n = pts.size();
  std::vector<double> flat;
  for (const Vector3d& x : pts) flat.insert(flat.end(), {x.x(), x.y(), x.z()});
  const double* p = flat.data();  // point m at p[3m]: raw pointers (std::array's [] is a call at -O0)
  double extent = 0.0;
  for (size_t i = 0; i < n; ++i) extent = std::max(extent, (pts[i] - pts[0]).norm());
  std::vector<ReferencePlane> planes;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const double u0 = p[3 * j] - p[3 * i], u1 = p[3 * j + 1] - p[3 * i + 1], u2 = p[3 * j + 2] - p[3 * i + 2];
      for (size_t k = j + 1; k < n; ++k) {
        const double v0 = p[3 * k] - p[3 * i], v1 = p[3 * k + 1] - p[3 * i + 1], v2 = p[3 * k + 2] - p[3 * i + 2];
        const double c0 = u1 * v2 - u2 * v1, c1 = u2 * v0 - u0 * v2, c2 = u0 * v1 - u1 * v0;
        const double len = std::sqrt(c0 * c0 + c1 * c1 + c2 * c2);
        if (len <= 1e-6 * extent * extent) continue;  // (nearly) collinear: no plane of its own
        const double d = c0 * p[3 * i] + c1 * p[3 * i + 1] + c2 * p[3 * i + 2], margin = tol * len;
        bool above = false, below = false;
        for (size_t m = 0; m < n && !(above && below); ++m) {
          const double s = c0 * p[3 * m] + c1 * p[3 * m + 1] + c2 * p[3 * m + 2] - d;
          above = above || s > margin;
          below = below || s < -margin;
        }
        if (above && below) continue;
        const double sign = above ? -1.0 : 1.0;
        ReferencePlane q{{sign * c0 / len, sign * c1 / len, sign * c2 / len}, sign * d / len, len};
        // The same face as a known plane when its three points lie within tol of that plane; the face's plane
        // is then the one through its largest triangle (the best determined where points stand out by < tol).
        auto near = [&](const ReferencePlane& r, size_t m) {
          return std::abs(r.n[0] * p[3 * m] + r.n[1] * p[3 * m + 1] + r.n[2] * p[3 * m + 2] - r.d) <= tol;
        };
        bool known = false;
        for (ReferencePlane& r : planes)
          if (near(r, i) && near(r, j) && near(r, k)) {
            known = true;
            if (q.area > r.area) r = q;
            break;
          }
        if (!known) planes.push_back(q);
      }
    }
  return planes;
}

// The hull of `pts` is the brute force's: the same face planes, each once, and as vertices exactly the points
// (the first of repeats, in input order) on three planes or more; each face lists those of its plane,
// counter-clockwise about its outward unit normal, its offset the normal · each of them.
void expect_hull_matches_brute_force(const std::vector<Vector3d>& pts, const std::string& what) {
  SCOPED_TRACE(what + ", " + std::to_string(pts.size()) + " points");
  double extent = 0.0;
  for (const auto& q : pts) extent = std::max(extent, (q - pts.front()).norm());
  const double tol = 1e-9 * extent;
  const ConvexPolyhedron hull = convex_hull(pts);
  const std::vector<ReferencePlane> planes = brute_force_face_planes(pts, tol);
  auto on = [&](const Vector3d& x, const ReferencePlane& q) {
    return std::abs(q.n[0] * x.x() + q.n[1] * x.y() + q.n[2] * x.z() - q.d) <= tol;
  };
  std::vector<Vector3d> vertices;
  for (size_t i = 0; i < pts.size(); ++i) {
    bool repeat = false;
    for (size_t j = 0; j < i; ++j) repeat = repeat || (pts[j] - pts[i]).norm() <= tol;
    if (repeat) continue;
    int through = 0;  // distinct face planes through the point: 1 inside a face, 2 on an edge, 3 or more a corner
    for (const ReferencePlane& q : planes) through += on(pts[i], q);
    if (through >= 3) vertices.push_back(pts[i]);
  }
  ASSERT_EQ(hull.vertices.size(), vertices.size());
  for (size_t i = 0; i < vertices.size(); ++i) EXPECT_EQ(hull.vertices[i], vertices[i]) << "vertex " << i;
  ASSERT_EQ(hull.faces.size(), planes.size());
  std::vector<bool> matched(planes.size(), false);
  for (size_t f = 0; f < hull.faces.size(); ++f) {
    const PolyhedronFace& face = hull.faces[f];
    size_t r = 0;  // the reference plane of this face
    while (r < planes.size() && !(Vector3d(planes[r].n[0], planes[r].n[1], planes[r].n[2]).dot(face.normal) > 1 - 1e-9 &&
                                  std::abs(planes[r].d - face.offset) <= 10 * tol))
      ++r;
    ASSERT_LT(r, planes.size()) << "face " << f << " is no face plane of the brute force";
    EXPECT_FALSE(matched[r]) << "face " << f << ": its plane twice";
    matched[r] = true;
    EXPECT_NEAR(face.normal.norm(), 1.0, 1e-15);
    std::vector<int> expected;
    for (size_t v = 0; v < vertices.size(); ++v)
      if (on(vertices[v], planes[r])) expected.push_back(static_cast<int>(v));
    std::vector<int> listed = face.vertices;
    std::sort(listed.begin(), listed.end());
    EXPECT_EQ(listed, expected) << "face " << f;
    const size_t m = face.vertices.size();
    for (size_t k = 0; k < m; ++k) {
      const Vector3d a = hull.vertices[face.vertices[k]], b = hull.vertices[face.vertices[(k + 1) % m]],
                     c = hull.vertices[face.vertices[(k + 2) % m]];
      EXPECT_GT((b - a).cross(c - b).dot(face.normal), 0.0) << "face " << f << " turns clockwise at " << k;
      EXPECT_NEAR(face.normal.dot(a), face.offset, tol);
    }
  }
}

TEST(SolidHull, RandomPointSetsMatchABruteForce) {
  std::mt19937 gen(24);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto on_sphere = [&] { return Vector3d(normal(gen), normal(gen), normal(gen)).normalized(); };
  const Matrix3d turn = Eigen::AngleAxisd(0.7, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  for (int trial = 0; trial < 24; ++trial) {
    // The last round the largest sets (the prism's 150 points on its two caps: the brute force's slowest).
    const int n = trial >= 20 ? (trial % 4 == 3 ? 150 : 300) : 5 + static_cast<int>(gen() % 80);
    std::vector<Vector3d> pts;
    std::string what;
    switch (trial % 4) {
      case 0:
        what = "on a sphere";
        for (int i = 0; i < n; ++i) pts.push_back(0.05 * on_sphere() + Vector3d(0.1, -0.2, 0.3));
        break;
      case 1:
        what = "in a ball";
        while (static_cast<int>(pts.size()) < n) {
          const Vector3d x(u(gen), u(gen), u(gen));
          if (x.norm() <= 1.0) pts.push_back(x);
        }
        break;
      case 2: {
        // A turned cube: its corners, and points on its faces, on its edges, inside, and repeated ones.
        what = "a cube with points on its faces and edges";
        for (int i = 0; i < 8; ++i) pts.push_back(turn * Vector3d(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
        while (static_cast<int>(pts.size()) < n + 8) {
          Vector3d x(u(gen), u(gen), u(gen));
          const int axis = static_cast<int>(gen() % 3), kind = static_cast<int>(gen() % 4);
          if (kind <= 1) x(axis) = gen() % 2 ? 1.0 : -1.0;                                     // a face
          if (kind == 1) x((axis + 1) % 3) = gen() % 2 ? 1.0 : -1.0;                           // an edge
          if (kind == 3) {  // a repeat of an earlier point, exact or within the tolerance
            const Vector3d earlier = pts[gen() % pts.size()];
            pts.push_back(gen() % 2 ? earlier : Vector3d(earlier + 1e-11 * Vector3d(u(gen), u(gen), u(gen))));
          } else {
            pts.push_back(turn * x);
          }
        }
        std::shuffle(pts.begin(), pts.end(), gen);
        break;
      }
      default: {
        // Many coplanar points: a prism on a random convex polygon, points on its caps and sides.
        what = "a prism with many coplanar points";
        const int sides = 3 + static_cast<int>(gen() % 9);
        std::vector<double> angles;
        for (int k = 0; k < sides; ++k) angles.push_back(2 * kPi * (k + 0.8 * (u(gen) + 1) / 2) / sides);
        for (double z : {-0.5, 0.5})
          for (double a : angles) pts.emplace_back(std::cos(a), std::sin(a), z);
        const size_t corners = pts.size();
        while (pts.size() < static_cast<size_t>(n) + corners) {
          const int k = static_cast<int>(gen() % sides);
          Vector3d x;
          if (gen() % 3 == 0) {  // on an edge of the polygon: on a side of the prism
            x = pts[k] + (u(gen) + 1) / 2 * (pts[(k + 1) % sides] - pts[k]);
          } else {  // inside the polygon: a convex combination of three corners
            const double wa = u(gen) + 1, wb = u(gen) + 1, wc = u(gen) + 1;
            x = (wa * pts[k] + wb * pts[gen() % sides] + wc * pts[gen() % sides]) / (wa + wb + wc);
          }
          const int level = static_cast<int>(gen() % 3);  // the top cap, the bottom cap, or between
          x.z() = level == 0 ? 0.5 : level == 1 ? -0.5 : u(gen) / 2;
          pts.push_back(x);
        }
        std::shuffle(pts.begin(), pts.end(), gen);
        for (auto& x : pts) x = turn * x + Vector3d(3.0, -1.0, 2.0);
      }
    }
    expect_hull_matches_brute_force(pts, what);
  }
}

// The largest signed distance of any point above any face's plane: every pair, 20,000 × 40,000 in the test
// below, so compiled optimised (GCC) even where the tests are not.
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("O2")))
#endif
double highest_above_a_face(const std::vector<Vector3d>& pts, const ConvexPolyhedron& hull) {
  std::vector<double> p, n, o;
  for (const Vector3d& x : pts) p.insert(p.end(), {x.x(), x.y(), x.z()});
  for (const PolyhedronFace& f : hull.faces) n.insert(n.end(), {f.normal.x(), f.normal.y(), f.normal.z()}), o.push_back(f.offset);
  const double *P = p.data(), *N = n.data(), *O = o.data();
  const size_t faces = o.size(), points = pts.size();  // no calls in the loop: they would stay unoptimised
  double worst = -1e300;
  for (size_t f = 0; f < faces; ++f)
    for (size_t i = 0; i < points; ++i) {
      const double above = N[3 * f] * P[3 * i] + N[3 * f + 1] * P[3 * i + 1] + N[3 * f + 2] * P[3 * i + 2] - O[f];
      if (above > worst) worst = above;
    }
  return worst;
}

TEST(SolidHull, TwentyThousandPointsOnASphereGiveAValidHull) {
  // Issue 24: before Qhull (every triple of points, then every point: O(n⁴)) 400 points took 10 s and 1,000
  // did not finish in a minute. A closed surface: each edge traversed once each way, V − E + F = 2; every
  // point inside every face's plane within the tolerance; each face counter-clockwise about its unit normal.
  std::mt19937 gen(5);
  std::normal_distribution<double> normal;
  std::vector<Vector3d> pts;
  for (int i = 0; i < 20000; ++i) pts.push_back(0.04 * Vector3d(normal(gen), normal(gen), normal(gen)).normalized());
  double extent = 0.0;
  for (const auto& q : pts) extent = std::max(extent, (q - pts.front()).norm());
  const double tol = 1e-9 * extent;
  const ConvexPolyhedron hull = convex_hull(pts);
  ASSERT_EQ(hull.vertices.size(), pts.size());  // on a sphere every point is a vertex, in input order
  for (size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(hull.vertices[i], pts[i]);
  std::vector<std::pair<int, int>> edges;
  for (const PolyhedronFace& f : hull.faces) {
    ASSERT_GE(f.vertices.size(), 3u);
    ASSERT_NEAR(f.normal.norm(), 1.0, 1e-15);
    const size_t m = f.vertices.size();
    for (size_t k = 0; k < m; ++k) {
      edges.emplace_back(f.vertices[k], f.vertices[(k + 1) % m]);
      const Vector3d a = pts[f.vertices[k]], b = pts[f.vertices[(k + 1) % m]], c = pts[f.vertices[(k + 2) % m]];
      ASSERT_GT((b - a).cross(c - b).dot(f.normal), 0.0);
      ASSERT_NEAR(f.normal.dot(a), f.offset, tol);
    }
  }
  std::sort(edges.begin(), edges.end());
  EXPECT_EQ(std::adjacent_find(edges.begin(), edges.end()), edges.end()) << "an edge traversed twice one way";
  for (const auto& [a, b] : edges) ASSERT_TRUE(std::binary_search(edges.begin(), edges.end(), std::make_pair(b, a)));
  EXPECT_EQ(static_cast<long>(pts.size()) - static_cast<long>(edges.size() / 2) + static_cast<long>(hull.faces.size()), 2);
  EXPECT_LE(highest_above_a_face(pts, hull), tol);
  const MassProperties m = mass_properties(hull, 1.0);  // its surface a closed, outward mesh
  EXPECT_NEAR(m.volume, 4.0 / 3.0 * kPi * std::pow(0.04, 3), 0.001 * m.volume);
}

// --------------------------------------------------------------- candidates

TEST(SolidCandidates, BoxFaceGridByHand) {
  const Vector3d h(0.03, 0.02, 0.01);
  const auto c = box_face_candidates(Box{h}, 3);
  ASSERT_EQ(c.size(), 6u * 9u);
  // Face +x first, y outer then z inner, at the midpoints of thirds.
  EXPECT_LT((c[0].point - Vector3d(0.03, -0.02 + 0.02 / 3, -0.01 + 0.01 / 3)).norm(), 1e-15);
  EXPECT_LT((c[1].point - Vector3d(0.03, -0.02 + 0.02 / 3, 0.0)).norm(), 1e-15);
  EXPECT_LT((c[3].point - Vector3d(0.03, 0.0, -0.01 + 0.01 / 3)).norm(), 1e-15);
  EXPECT_EQ(c[0].normal, Vector3d(-1, 0, 0));
  EXPECT_EQ(c[9].normal, Vector3d(1, 0, 0));    // −x
  EXPECT_EQ(c[18].normal, Vector3d(0, -1, 0));  // +y
  EXPECT_EQ(c[45].normal, Vector3d(0, 0, 1));   // −z
  for (const auto& p : c) {
    // On the surface, strictly inside a face: one coordinate at ±h, the others strictly within.
    int on = 0;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(p.point(k)) - h(k)) < 1e-15) ++on;
      else EXPECT_LT(std::abs(p.point(k)), h(k) - 1e-6);
    }
    EXPECT_EQ(on, 1);
    EXPECT_NEAR(p.normal.norm(), 1.0, 1e-15);
    const Vector3d in = p.point + 1e-6 * p.normal, out = p.point - 1e-6 * p.normal;
    EXPECT_TRUE((in.cwiseAbs() - h).maxCoeff() < 0);
    EXPECT_TRUE((out.cwiseAbs() - h).maxCoeff() > 0);
  }
  expect_invalid([&] { box_face_candidates(Box{h}, 0); }, "per_side");
}

TEST(SolidCandidates, PolyhedronLatticeOnFacesInsideAndSpaced) {
  // An octahedron-like hull: 6 points on the axes, a little uneven.
  const ConvexPolyhedron poly = convex_hull({{0.05, 0, 0}, {-0.04, 0, 0}, {0, 0.06, 0}, {0, -0.05, 0}, {0, 0, 0.07}, {0, 0, -0.05}});
  ASSERT_EQ(poly.faces.size(), 8u);
  const double spacing = 0.006;
  const auto c = face_lattice_candidates(poly, spacing);
  EXPECT_GT(c.size(), 8u * 5u);
  size_t start = 0;
  for (const PolyhedronFace& f : poly.faces) {
    // Count this face's points: those on its plane with its inward normal.
    size_t end = start;
    while (end < c.size() && (c[end].normal + f.normal).norm() < 1e-12) ++end;
    ASSERT_GT(end, start) << "a face without points";
    for (size_t i = start; i < end; ++i) {
      EXPECT_NEAR(f.normal.dot(c[i].point), f.offset, 1e-15);
      // Inside the face, at least spacing/2 from every edge.
      for (size_t k = 0; k < f.vertices.size(); ++k) {
        const Vector3d a = poly.vertices[f.vertices[k]], b = poly.vertices[f.vertices[(k + 1) % f.vertices.size()]];
        EXPECT_GE(f.normal.cross((b - a).normalized()).dot(c[i].point - a), spacing / 2 - 1e-12);
      }
      for (size_t j = start; j < i; ++j) EXPECT_GE((c[i].point - c[j].point).norm(), spacing * (1 - 1e-12));
      // Convex: inside along the normal, outside against it (every face's half-space).
      const Vector3d in = c[i].point + 1e-6 * c[i].normal, out = c[i].point - 1e-6 * c[i].normal;
      bool in_all = true, out_any = false;
      for (const PolyhedronFace& g : poly.faces) {
        in_all = in_all && g.normal.dot(in) < g.offset;
        out_any = out_any || g.normal.dot(out) > g.offset;
      }
      EXPECT_TRUE(in_all && out_any);
    }
    start = end;
  }
  EXPECT_EQ(start, c.size());
  // A spacing larger than the face: its centroid.
  EXPECT_EQ(face_lattice_candidates(poly, 1.0).size(), 8u);
}

TEST(SolidCandidates, CylinderSideAndCapsByHand) {
  const Cylinder cyl{0.02, 0.06};
  const auto c = cylinder_candidates(cyl, 8, 3, 0.008);
  // Side 24; each cap: lattice points (0.008 i, 0.008 j) with radius ≤ 0.016: i, j ∈ −2..2 minus 4 corners (r = 0.0226)
  // and minus the four (±2, ±1)/(±1, ±2) at r = 0.0179: 25 − 4 − 8 = 13.
  ASSERT_EQ(c.size(), 24u + 2u * 13u);
  EXPECT_LT((c[0].point - Vector3d(0.02, 0, -0.02)).norm(), 1e-15);
  EXPECT_LT((c[4].point - Vector3d(0.02 * std::cos(kPi / 4), 0.02 * std::sin(kPi / 4), 0.0)).norm(), 1e-15);
  for (size_t i = 0; i < c.size(); ++i) {
    const auto& p = c[i];
    EXPECT_NEAR(p.normal.norm(), 1.0, 1e-15);
    auto inside = [&](const Vector3d& x) { return std::hypot(x.x(), x.y()) < 0.02 && std::abs(x.z()) < 0.03; };
    EXPECT_TRUE(inside(p.point + 1e-7 * p.normal));
    EXPECT_FALSE(inside(p.point - 1e-7 * p.normal));
    if (i < 24) EXPECT_NEAR(std::hypot(p.point.x(), p.point.y()), 0.02, 1e-15);
    else EXPECT_NEAR(std::abs(p.point.z()), 0.03, 1e-15);
  }
  EXPECT_EQ(c[24].normal, Vector3d(0, 0, -1));  // top cap first
  EXPECT_EQ(cylinder_candidates(cyl, 8, 3, 0.0).size(), 24u);
}

TEST(SolidCandidates, MeshSamplerCountsOnSurfaceInwardAndCovering) {
  const Vector3d h(0.02, 0.01, 0.015);
  const TriangleMesh mesh = box_mesh(-h, h);
  const double spacing = 0.007;
  const auto c = mesh_surface_candidates(mesh, spacing);
  // Count by hand: k = ⌈longest edge / spacing⌉ per triangle, k(k+1)/2 points.
  std::vector<int> per_triangle;
  size_t expected = 0;
  for (const auto& t : mesh.triangles) {
    const Vector3d a = mesh.vertices[t(0)], b = mesh.vertices[t(1)], d = mesh.vertices[t(2)];
    const int k = static_cast<int>(std::ceil(std::max({(b - a).norm(), (d - a).norm(), (d - b).norm()}) / spacing));
    per_triangle.push_back(k);
    expected += k * (k + 1) / 2;
  }
  ASSERT_EQ(c.size(), expected);
  size_t index = 0;
  for (size_t ti = 0; ti < mesh.triangles.size(); ++ti) {
    const auto& t = mesh.triangles[ti];
    const Vector3d a = mesh.vertices[t(0)], e1 = mesh.vertices[t(1)] - a, e2 = mesh.vertices[t(2)] - a;
    const Vector3d n = e1.cross(e2).normalized();
    const int k = per_triangle[ti];
    // Deterministic order: each triangle's block starts at the corner by v0 and ends by v1 (i outer).
    EXPECT_LT((c[index].point - (a + (e1 + e2) / (3.0 * k))).norm(), 1e-15);
    const size_t end = index + k * (k + 1) / 2;
    EXPECT_LT((c[end - 1].point - (a + (k - 1 + 1.0 / 3) / k * e1 + e2 / (3.0 * k))).norm(), 1e-15);
    for (; index < end; ++index) {
      EXPECT_TRUE(on_triangle(mesh, t, c[index].point, 1e-15));
      EXPECT_LT((c[index].normal + n).norm(), 1e-15);
    }
  }
  for (const auto& p : c) {
    const Vector3d in = p.point + 1e-7 * p.normal, out = p.point - 1e-7 * p.normal;
    EXPECT_LT((in.cwiseAbs() - h).maxCoeff(), 0.0);
    EXPECT_GT((out.cwiseAbs() - h).maxCoeff(), 0.0);
  }
  // Covering: random surface points each have a sample within `spacing`.
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const auto& t = mesh.triangles[trial % mesh.triangles.size()];
    double a = u(gen), b = u(gen);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vector3d x = mesh.vertices[t(0)] + a * (mesh.vertices[t(1)] - mesh.vertices[t(0)]) + b * (mesh.vertices[t(2)] - mesh.vertices[t(0)]);
    double nearest = 1e9;
    for (const auto& p : c) nearest = std::min(nearest, (p.point - x).norm());
    EXPECT_LE(nearest, spacing);
  }
}

TEST(SolidCandidates, CountedBeforeMadeAndRefusedBeyondTheLimit) {
  // Issue 24: each generator counts its points from its parameters (exactly for the box and the mesh, the
  // lattice it walks for the polyhedron and the caps) and refuses more than kMaxCandidatePoints before making one.
  const Vector3d h(0.02, 0.01, 0.015);
  const TriangleMesh mesh = box_mesh(-h, h);
  const ConvexPolyhedron poly = box_polyhedron(Box{h});
  const Cylinder cyl{0.02, 0.06};
  EXPECT_EQ(box_face_candidate_count(7), static_cast<double>(box_face_candidates(Box{h}, 7).size()));
  for (double spacing : {0.007, 0.002, 0.5})
    EXPECT_EQ(mesh_surface_candidate_count(mesh, spacing), static_cast<double>(mesh_surface_candidates(mesh, spacing).size()));
  for (double spacing : {0.006, 0.001})
    EXPECT_GE(face_lattice_candidate_count(poly, spacing), static_cast<double>(face_lattice_candidates(poly, spacing).size()));
  for (double cap : {0.0, 0.008, 0.001})
    EXPECT_GE(cylinder_candidate_count(cyl, 8, 3, cap), static_cast<double>(cylinder_candidates(cyl, 8, 3, cap).size()));
  auto expect_refused = [](auto&& make, const std::string& field, const std::string& fragment) {
    try {
      make();
      ADD_FAILURE() << "expected a FieldError on " << field;
    } catch (const FieldError& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_NE(e.detail().find("expected at most 10000000 candidate points, " + fragment), std::string::npos) << e.what();
    }
  };
  // 12 triangles, 4 each of longest edge (a face's diagonal) √0.002, √0.0025, √0.0013: Σ k²/2 with k = ℓ / 1e-9
  // is 2 (0.002 + 0.0025 + 0.0013) 1e18 = 1.16e16 points.
  expect_refused([&] { mesh_surface_candidates(mesh, 1e-9); }, "spacing", "spacing 1e-09 over 12 triangles would need 1.16e+16");
  // 1e-21: k ≈ 5e19 overflows an int (it gave one point per triangle); the smallest double: the ratio is +inf.
  expect_refused([&] { mesh_surface_candidates(mesh, 1e-21); }, "spacing", "spacing 1e-21 over 12 triangles would need 1.16e+40");
  expect_refused([&] { mesh_surface_candidates(mesh, 5e-324); }, "spacing",
                 "spacing 5e-324 over 12 triangles would need more than 1e308");
  expect_refused([&] { face_lattice_candidates(poly, 1e-9); }, "spacing", "spacing 1e-09 (the lattice");
  expect_refused([&] { cylinder_candidates(cyl, 8, 3, 1e-9); }, "cap_spacing", "cap_spacing 1e-09 (the side's 24 and");
  expect_refused([&] { cylinder_candidates(cyl, 5000, 5000, 0.0); }, "around", "around x along = 5000 x 5000 would need 25000000");
  expect_refused([&] { box_face_candidates(Box{h}, 1300); }, "per_side", "per_side 1300 would need 10140000");
  EXPECT_EQ(box_face_candidates(Box{h}, 1290).size(), 9984600u);  // just under the limit: made
}

TEST(SolidSurfaces, MeshesOfShapesAreClosedAndBoundTheShape) {
  const Vector3d h(0.03, 0.02, 0.01);
  const TriangleMesh box = surface_mesh(Box{h});
  EXPECT_NO_THROW(check_closed_mesh(box));
  EXPECT_EQ(box.triangles.size(), 12u);
  const TriangleMesh cyl = surface_mesh(Cylinder{0.02, 0.05}, 12);
  EXPECT_NO_THROW(check_closed_mesh(cyl));
  EXPECT_EQ(cyl.vertices.size(), 26u);
  EXPECT_EQ(cyl.triangles.size(), 48u);
  for (const auto& v : cyl.vertices) {
    const double r = std::hypot(v.x(), v.y());
    EXPECT_TRUE(std::abs(r - 0.02) < 1e-15 || r == 0.0);
    EXPECT_NEAR(std::abs(v.z()), 0.025, 1e-15);
  }
  expect_invalid([] { surface_mesh(Cylinder{0.02, 0.05}, 2); }, "sides");
  expect_invalid([] { surface_mesh(Cylinder{-1.0, 0.05}, 8); }, "cylinder.radius");
  expect_invalid([] { surface_mesh(Box{Vector3d(1, 0, 1)}); }, "box.half_extents[1]");
}

// ------------------------------------------------------------- generators

TEST(SpatialGenerators, TranslationGridOrderAndRotation) {
  const Matrix3d R = Eigen::AngleAxisd(0.3, Vector3d::UnitX()).toRotationMatrix();
  const auto poses = translation_grid_workspace({0.0, 0.1}, {-0.2, 0.0, 0.2}, {0.5, 0.6}, R);
  ASSERT_EQ(poses.size(), 12u);
  // index (ix · 3 + iy) · 2 + iz
  EXPECT_LT((poses[(1 * 3 + 2) * 2 + 0].translation() - Vector3d(0.1, 0.2, 0.5)).norm(), 1e-15);
  EXPECT_LT((poses[(0 * 3 + 1) * 2 + 1].translation() - Vector3d(0.0, 0.0, 0.6)).norm(), 1e-15);
  for (const Pose& p : poses) EXPECT_LT((p.linear() - R).norm(), 1e-15);
}

TEST(SpatialGenerators, RotationAboutAxisThroughPointFixesTheAxis) {
  const Vector3d u = Vector3d(1, 1, 0).normalized(), p(0.1, 0.0, 0.2);
  const auto poses = axis_rotation_workspace(Vector3d(2, 2, 0), p, {0.0, kPi / 2});
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_LT((poses[0].matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-15);
  // Points on the axis stay; a point off it turns by 90° about it (by hand: Rodrigues with θ = π/2).
  EXPECT_LT((poses[1] * (p + 0.3 * u) - (p + 0.3 * u)).norm(), 1e-15);
  const Vector3d x = p + Vector3d(0, 0, 1);  // offset e_z ⟂ u: turns to u × e_z
  EXPECT_LT((poses[1] * x - (p + u.cross(Vector3d::UnitZ()))).norm(), 1e-15);
  // With axis z it is the planar rotation about the point's (x, y).
  const auto planar = rotation_workspace(Vector3d(0.1, 0.05, 0), {0.4});
  const auto spatial = axis_rotation_workspace(Vector3d::UnitZ(), Vector3d(0.1, 0.05, 0), {0.4});
  EXPECT_LT((planar[0].matrix() - spatial[0].matrix()).norm(), 1e-15);
  expect_invalid([] { axis_rotation_workspace(Vector3d::Zero(), Vector3d::Zero(), {0.0}); }, "axis");
}

TEST(SpatialGenerators, GravityCapByHand) {
  const double cap = 0.4, m = 0.3, g = 9.8;
  const Vector3d up(0, 0, 2);
  const auto w = gravity_cap_wrenches(m, g, up, cap, 5);
  ASSERT_EQ(w.size(), 5u);
  const double golden = kPi * (3 - std::sqrt(5.0));
  Vector3d previous_tangent = Vector3d::Zero();
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(w[i].wrench.size(), 6);
    const Vector3d u = w[i].wrench.head<3>() / (m * g);
    EXPECT_NEAR(u.norm(), 1.0, 1e-15);
    EXPECT_LT(w[i].wrench.tail<3>().norm(), 1e-300);
    EXPECT_LT((w[i].gravity + g * u).norm(), 1e-14);  // g̃ = −w/m
    // Polar angle: cos θ_i = 1 − (1 − cos cap) i / 4.
    EXPECT_NEAR(u.z(), 1 - (1 - std::cos(cap)) * i / 4.0, 1e-15);
    // Consecutive azimuths advance by the golden angle.
    const Vector3d tangent(u.x(), u.y(), 0.0);
    if (i >= 2) {
      const double turn = std::atan2(previous_tangent.cross(tangent).z(), previous_tangent.dot(tangent));
      EXPECT_NEAR(std::remainder(turn - golden, 2 * kPi), 0.0, 1e-12);
    }
    previous_tangent = tangent;
  }
  EXPECT_LT((w[0].wrench.head<3>() - Vector3d(0, 0, m * g)).norm(), 1e-15);  // the centre
  const auto one = spherical_cap_directions(Vector3d(1, 0, 0), 1.0, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_LT((one[0] - Vector3d(1, 0, 0)).norm(), 1e-15);
  expect_invalid([] { spherical_cap_directions(Vector3d::UnitZ(), 4.0, 3); }, "cap_angle");
  expect_invalid([] { spherical_cap_directions(Vector3d::UnitZ(), 1.0, 0); }, "count");
}

TEST(SpatialGenerators, RotationAccelerationsByHand) {
  Pose pose = Pose::Identity();
  pose.translation() = Vector3d(0.1, 0.2, 0.3);
  const Vector3d p(0.0, 0.2, 0.0);
  const auto a = axis_rotation_accelerations({pose}, Vector3d(0, 2, 0), p, {2.0, -2.0});
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(a[0].size(), 2u);
  // u = y, c − p = (0.1, 0, 0.3): u × (c − p) = (0.3, 0, −0.1); α = 2: (0.6, 0, −0.2), angular (0, 2, 0).
  Eigen::VectorXd expected(6);
  expected << 0.6, 0, -0.2, 0, 2, 0;
  EXPECT_LT((a[0][0] - expected).norm(), 1e-15);
  EXPECT_LT((a[0][1] + expected).norm(), 1e-15);
  // Axis z: its planar rows are the planar generator's.
  const auto planar = rotation_accelerations({pose}, Vector3d(0.05, 0.1, 0), {1.5});
  const auto spatial = axis_rotation_accelerations({pose}, Vector3d::UnitZ(), Vector3d(0.05, 0.1, 0), {1.5});
  for (int k : {0, 1}) EXPECT_NEAR(spatial[0][0](k), planar[0][0](k), 1e-15);
  EXPECT_NEAR(spatial[0][0](5), planar[0][0](2), 1e-15);
  EXPECT_EQ(spatial[0][0](2), 0.0);
}
