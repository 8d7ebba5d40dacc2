// Tests of meshes, FCL collision geometry and the hand model, against closed
// forms derived here: sphere–box, capsule–capsule (segment distance by a
// separate 1-D minimisation), box–box, a mesh cube against a sphere, and the
// URDF hands of tests/data with distances worked out by hand.
#include "graspopt/collision.hpp"
#include "graspopt/errors.hpp"
#include "graspopt/hand_model.hpp"
#include "graspopt/mesh.hpp"
#include "graspopt/urdf_hand.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <random>
#include <string>
#include <tuple>

#include <unistd.h>

using namespace graspopt;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

constexpr double kGjk = 1e-6;  // FCL's GJK tolerance, as collision.hpp states
const std::string kData = GRASPOPT_TEST_DATA_DIR;

std::mt19937& rng() {
  static std::mt19937 engine(15u);
  return engine;
}
double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng()); }

Pose random_pose(double spread) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::Quaterniond(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)).normalized().toRotationMatrix();
  p.translation() = Vector3d(uniform(-spread, spread), uniform(-spread, spread), uniform(-spread, spread));
  return p;
}

Pose at(const Vector3d& t) {
  Pose p = Pose::Identity();
  p.translation() = t;
  return p;
}

// Distance from point p to the solid box of half sides h centred at the origin.
double point_box(const Vector3d& p, const Vector3d& h) {
  return (p.cwiseAbs() - h).cwiseMax(0.0).norm();
}

double point_segment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (a + t * (b - a) - p).norm();
}

// Segment–segment distance: the point-to-segment distance is convex along the
// other segment, so a golden-section search finds its minimum.
double segment_segment(const Vector3d& a0, const Vector3d& a1, const Vector3d& b0, const Vector3d& b1) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = 0.0, hi = 1.0;
  auto f = [&](double s) { return point_segment(a0 + s * (a1 - a0), b0, b1); };
  for (int i = 0; i < 200; ++i) {
    const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    if (f(x1) < f(x2)) hi = x2; else lo = x1;
  }
  return f(0.5 * (lo + hi));
}

TriangleMesh cube_mesh(double side) {
  TriangleMesh m;
  const double h = side / 2;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h);
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  return m;
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("graspopt_test_collision_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

void write(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

const char* kCubeObj =
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 1 5 8 4\nf 2 3 7 6\n";

}  // namespace

TEST(Collision, SphereBoxMatchesClosedForm) {
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3d sides(uniform(0.01, 0.2), uniform(0.01, 0.2), uniform(0.01, 0.2));
    const double r = uniform(0.005, 0.05);
    const Pose box_pose = random_pose(0.1), frame = random_pose(0.1);
    const Vector3d centre_in_box(uniform(-0.3, 0.3), uniform(-0.3, 0.3), uniform(-0.3, 0.3));
    const Vector3d centre = frame * box_pose * centre_in_box;
    const double expected = point_box(centre_in_box, sides / 2) - r;
    const Clearance c = shape_clearance(Shape::box(sides, box_pose), frame, Shape::sphere(r), at(centre));
    if (expected > 1e-9) {
      EXPECT_FALSE(c.colliding);
      EXPECT_NEAR(c.distance, expected, 1e-9) << trial;  // FCL's sphere–box is a closed form
    } else if (expected < -1e-9) {
      EXPECT_TRUE(c.colliding);
      EXPECT_EQ(c.distance, 0.0);
    }
  }
}

TEST(Collision, CapsuleCapsuleMatchesSegmentDistance) {
  int apart = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double ra = uniform(0.002, 0.02), rb = uniform(0.002, 0.02), la = uniform(0.01, 0.1), lb = uniform(0.01, 0.1);
    const Pose pa = random_pose(0.08), pb = random_pose(0.08);
    const Vector3d a0 = pa * Vector3d(0, 0, -la / 2), a1 = pa * Vector3d(0, 0, la / 2);
    const Vector3d b0 = pb * Vector3d(0, 0, -lb / 2), b1 = pb * Vector3d(0, 0, lb / 2);
    const double expected = segment_segment(a0, a1, b0, b1) - ra - rb;
    const Clearance c = shape_clearance(Shape::capsule(ra, la), pa, Shape::capsule(rb, lb), pb);
    if (expected > 1e-8) {
      ++apart;
      EXPECT_FALSE(c.colliding);
      EXPECT_NEAR(c.distance, expected, 1e-8) << trial;
    } else if (expected < -1e-8) {
      EXPECT_TRUE(c.colliding) << trial;
    }
  }
  EXPECT_GT(apart, 50);
}

TEST(Collision, BoxBoxWithinGjkTolerance) {
  // Two boxes, the second turned about z, beside each other along x: the gap
  // is between the first's face x = 0.05 and the second's nearest corner.
  for (double theta : {0.0, 0.3, 0.7}) {
    Pose p = at(Vector3d(0.2, 0.01, 0.0));
    p.linear() = Eigen::AngleAxisd(theta, Vector3d::UnitZ()).toRotationMatrix();
    const double reach = 0.03 * std::cos(theta) + 0.02 * std::sin(theta);  // half sides 0.03, 0.02
    const Clearance c = shape_clearance(Shape::box(Vector3d(0.1, 0.1, 0.1)), Pose::Identity(),
                                        Shape::box(Vector3d(0.06, 0.04, 0.02)), p);
    EXPECT_NEAR(c.distance, 0.2 - reach - 0.05, kGjk) << theta;
  }
}

TEST(Collision, MeshCubeAgainstSphere) {
  const Shape cube = Shape::mesh(cube_mesh(0.2));
  const Pose frame = random_pose(0.5);
  // Face region, edge region, corner region, and overlapping a face.
  for (const Vector3d& p : {Vector3d(0.3, 0.01, -0.02), Vector3d(0.2, 0.25, 0.0), Vector3d(0.25, -0.3, 0.2),
                            Vector3d(0.11, 0.0, 0.0)}) {
    const double r = 0.03, expected = point_box(p, Vector3d::Constant(0.1)) - r;
    const Clearance c = shape_clearance(cube, frame, Shape::sphere(r), frame * at(p));
    if (expected > 0) {
      EXPECT_NEAR(c.distance, expected, kGjk) << p.transpose();
      EXPECT_FALSE(c.colliding);
    } else {
      EXPECT_TRUE(c.colliding);
    }
  }
}

TEST(Collision, ShapesRefuseBadSizes) {
  EXPECT_THROW(Shape::sphere(0.0), std::invalid_argument);
  EXPECT_THROW(Shape::box(Vector3d(0.1, -1, 0.1)), std::invalid_argument);
  EXPECT_THROW(Shape::cylinder(0.1, std::nan("")), std::invalid_argument);
  TriangleMesh bad = cube_mesh(1);
  bad.triangles[3] = Eigen::Vector3i(0, 1, 8);
  try {
    Shape::mesh(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Shape::mesh(TriangleMesh{}), std::invalid_argument);
}

TEST(Mesh, LoadsObjAndStlMergedAndScaled) {
  const auto obj = scratch("cube.obj");
  write(obj, kCubeObj);
  const TriangleMesh m = load_mesh(obj.string(), Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  Eigen::AlignedBox3d box;
  for (const auto& v : m.vertices) box.extend(v);
  EXPECT_TRUE(box.max().isApprox(Vector3d(0.1, 0.2, 0.3), 1e-12));
  EXPECT_TRUE(box.min().isApprox(-Vector3d(0.1, 0.2, 0.3), 1e-12));
  // Outward triangles: each normal points away from the centre.
  for (const auto& t : m.triangles) {
    const Vector3d n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    EXPECT_GT(n.dot(m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]), 0.0);
  }

  const auto stl = scratch("tri.stl");
  write(stl, "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
             "facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  const TriangleMesh s = load_mesh(stl.string());
  EXPECT_EQ(s.triangles.size(), 2u);
  EXPECT_EQ(s.vertices.size(), 4u);  // joined
}

TEST(Mesh, ErrorsNameTheFile) {
  const std::string missing = scratch("nothere.obj").string();
  try {
    load_mesh(missing);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const auto points = scratch("points.obj");
  write(points, "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n");
  try {
    load_mesh(points.string());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(points.string()), std::string::npos) << e.what();
  }
  const auto junk = scratch("junk.stl");
  write(junk, "this is not a mesh at all");
  EXPECT_THROW(load_mesh(junk.string()), std::invalid_argument);
  EXPECT_THROW(load_mesh(scratch("cube.obj").string(), Vector3d(1, 0, 1)), std::invalid_argument);
}

// tests/data/three_finger_hand.urdf, finger a at q = 0 points along +x in the
// plane z = 0.01: link 0 a cylinder r 0.008 over x ∈ [0.02, 0.07]; link 1 a
// box 0.04 x 0.014 x 0.014 over x ∈ [0.07, 0.11]; link 2 a sphere r 0.007 at
// x = 0.125 and a_tip's sphere r 0.008 at x = 0.14 (fixed, folded in).
TEST(HandCollision, FingerObjectOnTheThreeFingerHand) {
  const UrdfHandParts hand = load_urdf_hand_parts(kData + "/three_finger_hand.urdf", "palm", {"a_tip", "b3_link", "c3_link"});
  ASSERT_EQ(hand.geometry.links[0].size(), 3u);
  EXPECT_EQ(hand.geometry.links[0][2].size(), 2u);  // a3_link's sphere and a_tip's
  EXPECT_EQ(hand.geometry.link_names[0][1], "a2_link");
  EXPECT_EQ(hand.geometry.palm.size(), 1u);
  const std::vector<Shape> ball{Shape::sphere(0.01)};
  const Pose object = at(Vector3d(0.17, 0.0, 0.01));
  const auto c = finger_object_clearances(hand.fingers, hand.geometry, 0, VectorXd::Zero(3), Pose::Identity(), ball, object);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[0].distance, 0.17 - 0.07 - 0.01, kGjk);        // the cylinder's end face
  EXPECT_NEAR(c[1].distance, 0.17 - 0.11 - 0.01, kGjk);        // the box's end face
  EXPECT_NEAR(c[2].distance, 0.17 - 0.14 - 0.008 - 0.01, 1e-9);  // sphere–sphere: exact
  EXPECT_EQ(c[2].first, "a_tip/a3_link");
  EXPECT_EQ(c[2].second, "object");

  // Turned by a palm pose: the same distances with the object carried along.
  const Pose base = random_pose(0.2);
  const auto moved = finger_object_clearances(hand.fingers, hand.geometry, 0, VectorXd::Zero(3), base, ball, base * object);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(moved[k].distance, c[k].distance, kGjk);

  // Finger a bent by q = (pi/2, 0, 0): along +y; the ball at (0.02, 0.15, 0.01) is 0.03 from the tip sphere's centre.
  const auto bent = finger_object_clearances(hand.fingers, hand.geometry, 0, Vector3d(kPi / 2, 0, 0), Pose::Identity(),
                                             ball, at(Vector3d(0.02, 0.15, 0.01)));
  EXPECT_NEAR(bent[2].distance, 0.03 - 0.018, 1e-9);

  // The palm's box (0.08 x 0.08 x 0.02 centred at z = -0.01) and a ball below it.
  EXPECT_NEAR(palm_object_clearance(hand.geometry, Pose::Identity(), ball, at(Vector3d(0, 0, -0.05))).distance,
              0.05 - 0.02 - 0.01, kGjk);
}

// tests/data/planar_two_finger_hand.urdf: spheres at link middles; centres by
// planar forward kinematics, distances centre to centre minus radii.
TEST(HandCollision, FingerFingerAndPalmOnThePlanarHand) {
  const UrdfHandParts hand = load_urdf_hand_parts(kData + "/planar_two_finger_hand.urdf", "palm", {"l_tip", "r_tip"});
  EXPECT_TRUE(hand.fingers[0].planar());
  auto centres = [](double mount_x, double q1, double q2) {
    const Vector3d j2(mount_x + 0.04 * std::cos(q1), 0.04 * std::sin(q1), 0);
    return std::array<Vector3d, 2>{Vector3d(mount_x + 0.02 * std::cos(q1), 0.02 * std::sin(q1), 0),
                                   j2 + 0.015 * Vector3d(std::cos(q1 + q2), std::sin(q1 + q2), 0)};
  };
  const double radius[2] = {0.008, 0.006};
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector2d ql(uniform(-0.5, 0.5), uniform(-1, 1)), qr(uniform(kPi - 0.5, kPi + 0.5), uniform(-1, 1));
    const auto l = centres(-0.03, ql[0], ql[1]), r = centres(0.03, qr[0], qr[1]);
    double expected = 1e9;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) expected = std::min(expected, (l[a] - r[b]).norm() - radius[a] - radius[b]);
    const Clearance c = finger_finger_clearance(hand.fingers, hand.geometry, {VectorXd(ql), VectorXd(qr)});
    if (expected > 0) {
      EXPECT_NEAR(c.distance, expected, 1e-9) << trial;
    } else {
      EXPECT_TRUE(c.colliding) << trial;
    }
  }
  // Palm top at z = -0.01; link 1 spheres (r 0.006) over it 0.004 away; link 0's
  // (r 0.008, 0.002 away) are not checked: a first link sits on the palm.
  const Clearance palm = finger_palm_clearance(hand.fingers, hand.geometry, {VectorXd::Zero(2), Eigen::Vector2d(kPi, 0)});
  EXPECT_NEAR(palm.distance, 0.004, kGjk);
  EXPECT_EQ(palm.first, "palm");
  EXPECT_THROW(finger_palm_clearance(hand.fingers, hand.geometry, {VectorXd::Zero(2)}), std::invalid_argument);
}

TEST(HandCollision, PackageMeshesAreFoundUpward) {
  const auto root = scratch("ws");
  write(root / "my_hand" / "meshes" / "cube.obj", kCubeObj);
  const std::string urdf =
      "<robot name='m'><link name='palm'><collision><geometry><mesh filename='package://my_hand/meshes/cube.obj' "
      "scale='0.05 0.05 0.05'/></geometry></collision></link>"
      "<joint name='j' type='revolute'><parent link='palm'/><child link='f'/><origin xyz='0.1 0 0'/><axis xyz='0 0 1'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
      "<link name='f'><inertial><mass value='0.01'/><inertia ixx='1e-6' ixy='0' ixz='0' iyy='1e-6' iyz='0' izz='1e-6'/>"
      "</inertial><collision><geometry><mesh filename='../meshes/cube.obj' scale='0.01 0.01 0.01'/></geometry></collision>"
      "</link></robot>";
  write(root / "my_hand" / "urdf" / "hand.urdf", urdf);
  const UrdfHandParts hand = load_urdf_hand_parts((root / "my_hand" / "urdf" / "hand.urdf").string(), "palm", {"f"});
  ASSERT_EQ(hand.geometry.palm.size(), 1u);
  EXPECT_EQ(hand.geometry.palm[0].kind(), Shape::Kind::Mesh);
  // The palm cube has half side 0.05: a ball of radius 0.01 at z = 0.1 is 0.04 away.
  EXPECT_NEAR(palm_object_clearance(hand.geometry, Pose::Identity(), {Shape::sphere(0.01)}, at(Vector3d(0, 0, 0.1))).distance,
              0.04, kGjk);

  // A package nowhere above, and a missing relative mesh: errors naming link and file.
  auto error_of = [&](const std::string& from, const std::string& to, const std::string& name) {
    std::string text = urdf;
    text.replace(text.find(from), from.size(), to);
    write(root / "my_hand" / "urdf" / name, text);
    try {
      load_urdf_hand_parts((root / "my_hand" / "urdf" / name).string(), "palm", {"f"});
    } catch (const UrdfHandError& e) {
      return std::make_tuple(e.part(), e.finger(), std::string(e.what()));
    }
    return std::make_tuple(UrdfHandError::Part::File, -2, std::string("no error"));
  };
  const auto [part, finger, message] = error_of("package://my_hand", "package://no_such_pkg", "bad.urdf");
  EXPECT_EQ(part, UrdfHandError::Part::Palm);
  EXPECT_NE(message.find("no_such_pkg"), std::string::npos) << message;
  const auto [part2, finger2, message2] = error_of("../meshes/cube.obj", "../meshes/gone.obj", "bad2.urdf");
  EXPECT_EQ(part2, UrdfHandError::Part::Finger);
  EXPECT_EQ(finger2, 0);
  EXPECT_NE(message2.find("gone.obj"), std::string::npos) << message2;
  EXPECT_NE(message2.find("'f'"), std::string::npos) << message2;
  (void)finger;
}

TEST(HandModel, SphereTipIkPutsTheCentreOffTheSurface) {
  FingerSpec a{"a_tip", TipContact{Vector3d(0.002, 0.001, 0.0), 0.008}, std::nullopt};
  FingerSpec b{"b3_link", TipContact{Vector3d(0.03, 0, 0), 0.0}, std::nullopt};
  const HandModel hand = load_hand(kData + "/three_finger_hand.urdf", "palm", {a, b});
  const Pose base = random_pose(0.1);
  int ok = 0;
  for (int trial = 0; trial < 20; ++trial) {
    // A reachable target: where the contact point is at some q, for some normal.
    VectorXd q(3);
    for (int k = 0; k < 3; ++k) q[k] = uniform(hand.finger(0).lower_limits()[k], hand.finger(0).upper_limits()[k]);
    const Vector3d n = Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)).normalized();
    const Vector3d target = hand.contact_centre(0, q, base) + 0.008 * n;
    const GeneralIkResult r = hand.inverse_kinematics(0, target, n, base);
    if (r.status != IkStatus::Ok) continue;
    ++ok;
    EXPECT_LE((hand.contact_centre(0, r.q, base) - (target - 0.008 * n)).norm(), 1e-9);
    EXPECT_LE((hand.contact_point(0, r.q, n, base) - target).norm(), 1e-9);
  }
  EXPECT_GE(ok, 15);
  // The tip frame agrees with link_points' last point (the Finger functions).
  FingerWorkspace ws(hand.finger(1));
  const VectorXd q = Vector3d(0.1, 0.5, 0.3);
  EXPECT_LE((hand.tip_frame(1, q, base).translation() - link_points(hand.finger(1), ws, base, q).back()).norm(), 1e-12);
  EXPECT_THROW(hand.inverse_kinematics(0, Vector3d::Zero(), Vector3d(0, 0, 2)), std::invalid_argument);
  EXPECT_THROW(load_hand(kData + "/three_finger_hand.urdf", "palm", {FingerSpec{"a_tip", TipContact{Vector3d::Zero(), -1}, {}}}),
               std::invalid_argument);
  EXPECT_THROW(load_hand(kData + "/three_finger_hand.urdf", "palm", {FingerSpec{"a_tip", {}, VectorXd::Zero(2)}}),
               std::invalid_argument);
}

// ------------------------------------------------------------------ issue 25: the contact's shape, the whole finger

// signed_distance against closed forms: a box's, a sphere's, a cylinder's, a
// capsule's, and a cube mesh's (parity and distance to the surface), inside and out.
TEST(Collision, SignedDistanceMatchesClosedForms) {
  const Vector3d h(0.02, 0.01, 0.03);
  const Pose pose = random_pose(0.05);
  const Shape box = Shape::box(2 * h, pose), ball = Shape::sphere(0.02, pose);
  const Shape cyl = Shape::cylinder(0.01, 0.04, pose), cap = Shape::capsule(0.01, 0.04, pose);
  const Shape cube = Shape::mesh(cube_mesh(0.04), pose);
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3d local(uniform(-0.05, 0.05), uniform(-0.05, 0.05), uniform(-0.05, 0.05));
    const Vector3d p = pose * local;
    const Vector3d q = local.cwiseAbs() - h;
    const double box_sd = q.maxCoeff() > 0 ? point_box(local, h) : q.maxCoeff();
    EXPECT_NEAR(signed_distance(box, p), box_sd, 1e-12) << trial;
    EXPECT_NEAR(signed_distance(ball, p), local.norm() - 0.02, 1e-12) << trial;
    const double radial = std::hypot(local.x(), local.y()) - 0.01, axial = std::abs(local.z()) - 0.02;
    const double cyl_sd = std::max(radial, axial) > 0 ? Eigen::Vector2d(std::max(radial, 0.0), std::max(axial, 0.0)).norm()
                                                      : std::max(radial, axial);
    EXPECT_NEAR(signed_distance(cyl, p), cyl_sd, 1e-12) << trial;
    EXPECT_NEAR(signed_distance(cap, p), point_segment(local, Vector3d(0, 0, -0.02), Vector3d(0, 0, 0.02)) - 0.01, 1e-12);
    const Vector3d c = local.cwiseAbs() - Vector3d::Constant(0.02);
    const double cube_sd = c.maxCoeff() > 0 ? point_box(local, Vector3d::Constant(0.02)) : c.maxCoeff();
    EXPECT_NEAR(signed_distance(cube, p), cube_sd, 1e-12) << trial;
  }
}

// plane_height (a shape over a table top): the lowest of the points that
// bound the solid, enumerated here: a box's corners, a cylinder's two rims
// (sampled every 0.5°: within r(1 − cos 0.25°) ≈ 1e-7 m), a capsule's and a
// sphere's centres less the radius, a mesh cube's corners; carried by a frame.
TEST(Collision, PlaneHeightIsTheLowestPoint) {
  const Vector3d h(0.02, 0.01, 0.03);
  for (int trial = 0; trial < 20; ++trial) {
    const Pose frame = random_pose(0.1), pose = random_pose(0.05);
    const Vector3d n = Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)).normalized();
    const Vector3d point(uniform(-0.1, 0.1), uniform(-0.1, 0.1), uniform(-0.1, 0.1));
    const Pose at_world = frame * pose;
    auto height = [&](const Vector3d& local) { return n.dot(at_world * local - point); };
    double box = std::numeric_limits<double>::infinity(), cube = box, rims = box;
    for (int c = 0; c < 8; ++c) {
      const Vector3d sign(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
      box = std::min(box, height(sign.cwiseProduct(h)));
      cube = std::min(cube, height(0.02 * sign));
    }
    for (int k = 0; k < 720; ++k) {
      const double a = 2 * kPi * k / 720;
      for (double z : {-0.02, 0.02}) rims = std::min(rims, height(Vector3d(0.01 * std::cos(a), 0.01 * std::sin(a), z)));
    }
    EXPECT_NEAR(plane_height(Shape::box(2 * h, pose), frame, point, n), box, 1e-12) << trial;
    EXPECT_NEAR(plane_height(Shape::mesh(cube_mesh(0.04), pose), frame, point, n), cube, 1e-12) << trial;
    EXPECT_NEAR(plane_height(Shape::sphere(0.02, pose), frame, point, n), height(Vector3d::Zero()) - 0.02, 1e-12);
    EXPECT_NEAR(plane_height(Shape::cylinder(0.01, 0.04, pose), frame, point, n), rims, 1e-7) << trial;
    EXPECT_LE(plane_height(Shape::cylinder(0.01, 0.04, pose), frame, point, n), rims + 1e-12) << trial;
    EXPECT_NEAR(plane_height(Shape::capsule(0.01, 0.04, pose), frame, point, n),
                std::min(height(Vector3d(0, 0, -0.02)), height(Vector3d(0, 0, 0.02))) - 0.01, 1e-12) << trial;
  }
}

// shapes_apart: the same verdict as shapes_clearance's distance, with the
// bounding spheres' shortcut; a disabled pair of source links is not asked.
TEST(Collision, ShapesApartAgreesWithTheClearance) {
  const std::vector<Shape> a{Shape::box(Vector3d(0.02, 0.01, 0.03), random_pose(0.01)), Shape::sphere(0.01, at(Vector3d(0.03, 0, 0)))};
  const std::vector<Shape> b{Shape::capsule(0.005, 0.03, random_pose(0.01)), Shape::cylinder(0.01, 0.02, at(Vector3d(0, 0.02, 0)))};
  int apart = 0, near = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Pose fa = random_pose(0.03), fb = random_pose(0.03);
    const Clearance c = shapes_clearance(a, fa, b, fb);
    const bool expected = !c.colliding && c.distance > 1e-9;
    EXPECT_EQ(shapes_apart(a, fa, b, fb, 1e-9), expected) << trial;
    (expected ? apart : near)++;
    for (const Shape& s : a) EXPECT_LE((fa * s.bound_centre() - fa * s.pose().translation()).norm(), 1e-15);
  }
  EXPECT_GT(apart, 20);
  EXPECT_GT(near, 20);
  // A cube mesh's bounding sphere: about its vertices' box.
  const Shape cube = Shape::mesh(cube_mesh(0.04), at(Vector3d(1, 2, 3)));
  EXPECT_NEAR(cube.bound_radius(), std::sqrt(3.0) * 0.02, 1e-12);
  EXPECT_LT((cube.bound_centre() - Vector3d(1, 2, 3)).norm(), 1e-15);
  // Overlapping shapes from links "x" and "y": apart only when the pair is disabled.
  const std::vector<Shape> x{Shape::sphere(0.01).with_source({"x", 0, ""})}, y{Shape::sphere(0.01).with_source({"y", 0, ""})};
  DisabledPairs off;
  EXPECT_FALSE(shapes_apart(x, Pose::Identity(), y, Pose::Identity(), 1e-9, &off));
  off.add("y", "x");
  EXPECT_TRUE(off.contains("x", "y"));
  EXPECT_TRUE(shapes_apart(x, Pose::Identity(), y, Pose::Identity(), 1e-9, &off));
}

// Each URDF shape knows its link and <collision> index; the contact's shape by
// default is the tip link's own shape the centre lies deepest in.
TEST(HandModel, ContactShapeOfTheThreeFingerHand) {
  const std::string urdf = kData + "/three_finger_hand.urdf";
  const UrdfHandParts parts = load_urdf_hand_parts(urdf, "palm", {"a_tip", "b3_link", "c3_link"});
  const auto& last = parts.geometry.links[0].back();
  ASSERT_EQ(last.size(), 2u);
  EXPECT_EQ(last[0].source().link, "a3_link");
  EXPECT_EQ(last[0].source().index, 0);
  EXPECT_EQ(last[1].source().link, "a_tip");
  EXPECT_EQ(parts.geometry.palm[0].source().link, "palm");
  // a_tip's sphere (r 0.008) holds the centre at the tip's origin: it, not a3_link's sphere.
  FingerSpec a{"a_tip", {Vector3d::Zero(), 0.008, std::nullopt}, std::nullopt};
  FingerSpec b{"b3_link", {}, std::nullopt}, c{"c3_link", {}, std::nullopt};
  HandModel hand = load_hand(urdf, "palm", {a, b, c});
  EXPECT_EQ(hand.contact_shape(0), 1);
  // Named by index: a_tip's <collision> 0 is the same; a3_link's sphere is not a_tip's element.
  a.contact.shape = 0;
  EXPECT_EQ(load_hand(urdf, "palm", {a, b, c}).contact_shape(0), 1);
  a.contact.shape = 1;
  try {
    load_hand(urdf, "palm", {a, b, c});
    ADD_FAILURE() << "expected a FieldError";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "fingers[0].contact.shape");
    EXPECT_NE(std::string(e.detail()).find("has no <collision> element 1 (it has 1,"), std::string::npos) << e.detail();
  }
  // The contact's shape left out of the last link: +inf when it is the link's only other... here
  // a3_link's sphere stays, so the last link's clearance is that sphere's.
  a.contact.shape.reset();
  hand = load_hand(urdf, "palm", {a, b, c});
  const std::vector<Shape> ball{Shape::sphere(0.01)};
  const Pose object = at(Vector3d(0.17, 0.0, 0.01));
  const auto every = hand.finger_object(0, VectorXd::Zero(3), ball, object);
  const auto except = hand.finger_object_except_contact(0, VectorXd::Zero(3), ball, object);
  EXPECT_NEAR(every[2].distance, 0.17 - 0.14 - 0.008 - 0.01, 1e-9);          // a_tip's sphere nearest
  EXPECT_NEAR(except[2].distance, 0.17 - (0.11 + 0.015) - 0.007 - 0.01, 1e-9);  // a3_link's
  EXPECT_NEAR(except[0].distance, every[0].distance, 0.0);
}

TEST(Srdf, DisabledPairsAreRead) {
  const std::string xml = R"(<?xml version="1.0"?>
<robot name="hand">
  <group name="fingers"><chain base_link="palm" tip_link="a_tip"/></group>
  <disable_collisions link1="palm" link2="a1_link" reason="Adjacent"/>
  <disable_collisions reason='Never' link2 = 'b2_link' link1='a2_link' />
  <!-- <disable_collisions link1="palm" link2="c3_link" reason="commented out"/> -->
  <disable_collisions_extra link1="palm" link2="b3_link"/>
  <disable_collisions link1="a&amp;b" link2="c&#x41;"></disable_collisions>
</robot>)";
  const DisabledPairs pairs = srdf_disabled_pairs_from_string(xml);
  EXPECT_EQ(pairs.size(), 3u);
  EXPECT_TRUE(pairs.contains("a1_link", "palm"));
  EXPECT_TRUE(pairs.contains("b2_link", "a2_link"));
  EXPECT_TRUE(pairs.contains("a&b", "cA"));
  EXPECT_FALSE(pairs.contains("palm", "c3_link"));
  EXPECT_FALSE(pairs.contains("palm", "b3_link"));
  EXPECT_THROW(srdf_disabled_pairs_from_string("<disable_collisions link1=\"palm\"/>"), SrdfError);
  EXPECT_THROW(srdf_disabled_pairs_from_string("<disable_collisions link1=palm link2=\"x\"/>"), SrdfError);
  EXPECT_THROW(read_srdf_disabled_pairs(scratch("none.srdf").string()), SrdfError);

  // On the planar hand: the palm against link 1 of finger l (0.004 apart), then disabled.
  const std::string urdf = kData + "/planar_two_finger_hand.urdf";
  const auto srdf = scratch("planar.srdf");
  write(srdf, "<robot><disable_collisions link1=\"palm\" link2=\"l2_link\"/>"
              "<disable_collisions link1=\"palm\" link2=\"r2_link\"/></robot>");
  const std::vector<FingerSpec> tips{{"l_tip", {}, std::nullopt}, {"r_tip", {}, std::nullopt}};
  const std::vector<VectorXd> q{VectorXd::Zero(2), Eigen::Vector2d(kPi, 0)};
  EXPECT_NEAR(load_hand(urdf, "palm", tips).finger_palm(q).distance, 0.004, kGjk);
  const HandModel quiet = load_hand(urdf, "palm", tips, {}, srdf.string());
  EXPECT_EQ(quiet.geometry().disabled.size(), 2u);
  EXPECT_TRUE(std::isinf(quiet.finger_palm(q).distance));
}
