// Tests of the mechanics model: finger kinematics and dynamics, planar
// inverse kinematics, the grasp matrix, the contact Jacobian, friction cones
// and the argument checks. Everything is checked against an independent
// computation written here (forward kinematics by hand, finite differences,
// closed forms, Jacobian sums), never against the library itself.
#include "gtest_support.hpp"

#include "graspopt/contact.hpp"
#include "graspopt/finger.hpp"
#include "graspopt/inverse_kinematics.hpp"
#include "graspopt/object.hpp"
#include "graspopt/types.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace graspopt;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr unsigned kSeed = 20030527u;
std::mt19937& rng() {
  static std::mt19937 engine(kSeed);
  return engine;
}
// Every case draws from the same seed, whichever cases run and in what
// order: ctest runs each case alone, and `ctest -R` must reproduce it.
class Mechanics : public ::testing::Test {
 protected:
  void SetUp() override { rng().seed(kSeed); }
};
double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng()); }
int uniform_int(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng()); }
Vector3d random_vector(double scale) { return Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)) * scale; }
Vector3d random_unit() {
  Vector3d v;
  do v = random_vector(1.0);
  while (v.norm() < 0.1);
  return v.normalized();
}
Matrix3d random_rotation() {
  Eigen::Quaterniond q(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
  q.normalize();
  return q.toRotationMatrix();
}
Pose random_pose(bool planar) {
  if (planar) return planar_pose(uniform(-0.1, 0.1), uniform(-0.1, 0.1), uniform(-kPi, kPi));
  Pose p = Pose::Identity();
  p.linear() = random_rotation();
  p.translation() = random_vector(0.1);
  return p;
}
double max_abs(const MatrixXd& m) { return m.size() == 0 ? 0.0 : m.cwiseAbs().maxCoeff(); }

// A random link: planar ones rotate about z with tip and com in the x-y plane.
Link random_link(bool planar) {
  Link l;
  l.axis = planar ? Vector3d(Vector3d::UnitZ()) : Vector3d(random_unit() * uniform(0.5, 2.0));  // not unit: the finger normalises it
  l.tip = random_vector(0.06);
  l.com = random_vector(0.04);
  if (planar) {
    l.tip.z() = 0.0;
    l.com.z() = 0.0;
  }
  if (l.tip.norm() < 0.005) l.tip.x() += 0.01;
  l.mass = uniform(0.01, 0.1);
  Matrix3d a = Matrix3d::Random() * 1e-3;
  l.inertia = a * a.transpose() + 1e-7 * Matrix3d::Identity();
  l.lower = -kPi;
  l.upper = kPi;
  return l;
}
Finger random_finger(bool planar, int links) {
  std::vector<Link> ls;
  for (int k = 0; k < links; ++k) ls.push_back(random_link(planar));
  return Finger(ls, random_pose(planar), planar ? "planar" : "spatial");
}
VectorXd random_q(int n) {
  VectorXd q(n);
  for (int k = 0; k < n; ++k) q[k] = uniform(-kPi, kPi);
  return q;
}

// Forward kinematics written out here: link frame k is the end of link k-1
// rotated by q_k about axis_k; link k ends at (link frame k) * tip_k.
struct Kinematics {
  std::vector<Pose> frames;      // link frames, hand frame
  std::vector<Vector3d> points;  // joint origins, then the fingertip
};
Kinematics forward(const Finger& f, const Pose& base, const VectorXd& q) {
  Kinematics out;
  Pose t = base * f.mount();
  out.points.push_back(t.translation());
  for (int k = 0; k < f.joints(); ++k) {
    const Link& l = f.links()[k];
    Pose frame = t * Eigen::AngleAxisd(q[k], l.axis.normalized());
    out.frames.push_back(frame);
    t = frame * Eigen::Translation3d(l.tip);
    out.points.push_back(t.translation());
  }
  return out;
}

// The 3 × n linear Jacobian of a point attached to `link`, by hand: column j
// (j ≤ link) is ω_j × (p − o_j).
MatrixXd hand_point_jacobian(const Finger& f, const Pose& base, const VectorXd& q, int link, const Vector3d& p) {
  const Kinematics k = forward(f, base, q);
  MatrixXd J = MatrixXd::Zero(3, f.joints());
  for (int j = 0; j <= link; ++j)
    J.col(j) = (k.frames[j].linear() * f.links()[j].axis.normalized()).cross(p - k.points[j]);
  return J;
}

// M_r = Σ m Jcᵀ Jc + Jωᵀ (R I Rᵀ) Jω and g_r = −Σ m Jcᵀ g, by hand.
MatrixXd hand_inertia(const Finger& f, const VectorXd& q) {
  const Pose base = Pose::Identity();
  const Kinematics k = forward(f, base, q);
  const int n = f.joints();
  MatrixXd M = MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const Link& l = f.links()[i];
    const Vector3d c = k.frames[i] * l.com;
    const MatrixXd Jc = hand_point_jacobian(f, base, q, i, c);
    MatrixXd Jw = MatrixXd::Zero(3, n);
    for (int j = 0; j <= i; ++j) Jw.col(j) = k.frames[j].linear() * f.links()[j].axis.normalized();
    const Matrix3d R = k.frames[i].linear();
    M += l.mass * Jc.transpose() * Jc + Jw.transpose() * (R * l.inertia * R.transpose()) * Jw;
  }
  return M;
}
VectorXd hand_gravity(const Finger& f, const Pose& base, const VectorXd& q, const Vector3d& g) {
  const Kinematics k = forward(f, base, q);
  VectorXd tau = VectorXd::Zero(f.joints());
  for (int i = 0; i < f.joints(); ++i) {
    const Link& l = f.links()[i];
    tau -= l.mass * hand_point_jacobian(f, base, q, i, k.frames[i] * l.com).transpose() * g;
  }
  return tau;
}

// ---------------------------------------------------------------- kinematics

TEST_F(Mechanics, LinkPointsMatchForwardKinematics) {
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const bool planar = trial % 2 == 0;
    const Finger f = random_finger(planar, uniform_int(1, 6));
    FingerWorkspace ws(f);
    const Pose base = random_pose(planar);
    const VectorXd q = random_q(f.joints());
    const auto pts = link_points(f, ws, base, q);
    const Kinematics k = forward(f, base, q);
    EXPECT_EQ(static_cast<int>(pts.size()), f.joints() + 1);
    for (size_t i = 0; i < pts.size() && i < k.points.size(); ++i) {
      EXPECT_LT((pts[i] - k.points[i]).norm(), 1e-13);
      if (planar) EXPECT_LT(std::abs(pts[i].z()), 1e-15);
    }
    EXPECT_EQ(f.planar(), planar);
  }
}

TEST_F(Mechanics, PointJacobianFiniteDifferences) {
  const double h = 1e-6;
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const bool planar = trial % 3 == 0;
    const Finger f = random_finger(planar, uniform_int(1, 6));
    FingerWorkspace ws(f);
    const Pose base = random_pose(planar);
    const VectorXd q = random_q(f.joints());
    const int link = uniform_int(0, f.joints() - 1);
    const Kinematics k = forward(f, base, q);
    Vector3d p = k.points[link] + random_vector(0.05);  // anywhere, rigidly attached to `link`
    if (planar) p.z() = 0.0;
    const Vector3d local = k.frames[link].inverse() * p;
    const MatrixXd J = point_jacobian(f, ws, base, q, link, p);
    EXPECT_EQ(J.rows(), 3);
    EXPECT_EQ(J.cols(), f.joints());
    MatrixXd fd = MatrixXd::Zero(3, f.joints());
    for (int j = 0; j < f.joints(); ++j) {
      VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      fd.col(j) = (forward(f, base, qp).frames[link] * local - forward(f, base, qm).frames[link] * local) / (2 * h);
    }
    EXPECT_LT(max_abs(J - fd), 1e-8);
    EXPECT_LT(max_abs(J - hand_point_jacobian(f, base, q, link, p)), 1e-13);
    for (int j = link + 1; j < f.joints(); ++j) EXPECT_EQ(J.col(j).norm(), 0.0);
    if (planar) EXPECT_LT(J.row(2).norm(), 1e-15);
  }
}

// The fingertip's Jacobian against finite differences of link_points itself.
TEST_F(Mechanics, FingertipJacobianVsLinkPoints) {
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const bool planar = trial % 2 == 1;
    const Finger f = random_finger(planar, uniform_int(1, 6));
    FingerWorkspace ws(f);
    const Pose base = random_pose(planar);
    const VectorXd q = random_q(f.joints());
    const int n = f.joints();
    const MatrixXd J = point_jacobian(f, ws, base, q, n - 1, link_points(f, ws, base, q).back());
    MatrixXd fd(3, n);
    for (int j = 0; j < n; ++j) {
      VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      fd.col(j) = (link_points(f, ws, base, qp).back() - link_points(f, ws, base, qm).back()) / (2 * h);
    }
    EXPECT_LT(max_abs(J - fd), 1e-8);
  }
}

// --------------------------------------------------------------- dynamics

TEST_F(Mechanics, JointInertiaSpdAndByHand) {
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const bool planar = trial % 2 == 0;
    const Finger f = random_finger(planar, uniform_int(1, 6));
    FingerWorkspace ws(f);
    const VectorXd q = random_q(f.joints());
    const MatrixXd M = joint_inertia(f, ws, q);
    EXPECT_EQ(M.rows(), f.joints());
    EXPECT_EQ(M.cols(), f.joints());
    EXPECT_LE(max_abs(M - M.transpose()), 1e-14 * max_abs(M));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(M).eigenvalues().minCoeff(), 0.0);
    EXPECT_EQ(M.llt().info(), Eigen::Success);
    const MatrixXd Mh = hand_inertia(f, q);
    EXPECT_LT(max_abs(M - Mh), 1e-12 * (1.0 + max_abs(Mh)));
    // Rotating the whole chain about its first axis changes nothing.
    VectorXd q2 = q;
    q2[0] += 0.7;
    EXPECT_LT(max_abs(joint_inertia(f, ws, q2) - M), 1e-14 + 1e-12 * max_abs(M));
  }
}

TEST_F(Mechanics, GravityBasisAndByHand) {
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const bool planar = trial % 2 == 1;
    const Finger f = random_finger(planar, uniform_int(1, 6));
    FingerWorkspace ws(f);
    const Pose base = random_pose(planar);
    const VectorXd q = random_q(f.joints());
    const MatrixXd B = gravity_basis(f, ws, base, q);
    EXPECT_EQ(B.rows(), f.joints());
    EXPECT_EQ(B.cols(), 3);
    for (int s = 0; s < 3; ++s) {
      const Vector3d g = random_vector(10.0);
      const VectorXd tau = gravity_torques(f, ws, base, q, g);
      EXPECT_LT((B * g - tau).norm(), 1e-14);
      EXPECT_LT((tau - hand_gravity(f, base, q, g)).norm(), 1e-13);
    }
    if (planar) EXPECT_LT(B.col(2).norm(), 1e-15);  // gravity along z does no work on a planar finger
  }
}

// The paper's planar two-rod finger: closed forms.
TEST_F(Mechanics, TwoRodClosedForms) {
  const double l = 0.05, m = 0.025, I = m * l * l / 12.0, g = 9.8;
  const Finger f({rod_link(l, m, -kPi, kPi), rod_link(l, m, -kPi, kPi)});
  FingerWorkspace ws(f);
  EXPECT_TRUE(f.planar());
  for (int trial = 0; trial < 25; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const VectorXd q = random_q(2);
    const double c2 = std::cos(q[1]);
    const MatrixXd M = joint_inertia(f, ws, q);
    EXPECT_NEAR(M(0, 0), 2 * I + m * l * l / 4 + m * (l * l + l * l / 4 + l * l * c2), 1e-16);
    EXPECT_NEAR(M(0, 1), I + m * (l * l / 4 + l * l / 2 * c2), 1e-16);
    EXPECT_NEAR(M(1, 0), I + m * (l * l / 4 + l * l / 2 * c2), 1e-16);
    EXPECT_NEAR(M(1, 1), I + m * l * l / 4, 1e-16);
    const VectorXd tau = gravity_torques(f, ws, Pose::Identity(), q, Vector3d(0, -g, 0));
    EXPECT_NEAR(tau[0], m * g * (1.5 * l * std::cos(q[0]) + 0.5 * l * std::cos(q[0] + q[1])), 1e-15);
    EXPECT_NEAR(tau[1], 0.5 * m * g * l * std::cos(q[0] + q[1]), 1e-15);
    const auto pts = link_points(f, ws, Pose::Identity(), q);
    EXPECT_LT((pts[1] - Vector3d(l * std::cos(q[0]), l * std::sin(q[0]), 0)).norm(), 1e-16);
    EXPECT_LT((pts[2] - pts[1] - Vector3d(l * std::cos(q[0] + q[1]), l * std::sin(q[0] + q[1]), 0)).norm(), 1e-16);
  }
  const Link rod = rod_link(l, m, -1.0, 2.0);
  EXPECT_EQ((rod.tip - Vector3d(l, 0, 0)).norm(), 0.0);
  EXPECT_EQ((rod.com - Vector3d(l / 2, 0, 0)).norm(), 0.0);
  EXPECT_NEAR(rod.inertia(2, 2), I, 1e-20);
  EXPECT_EQ(rod.lower, -1.0);
  EXPECT_EQ(rod.upper, 2.0);
}

// A mounted finger on a moved base equals base * mount applied to the
// unmounted one, for positions, Jacobians, inertia and gravity.
TEST_F(Mechanics, MountAndBaseConsistency) {
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const bool planar = trial % 2 == 0;
    const Finger bare(random_finger(planar, uniform_int(1, 5)).links());  // mount = identity
    const Pose mount = random_pose(planar), base = random_pose(planar);
    const Finger mounted(bare.links(), mount);
    EXPECT_EQ(mounted.planar(), planar);
    FingerWorkspace wb(bare), wm(mounted);
    const Pose T = base * mount;
    const VectorXd q = random_q(bare.joints());
    const auto pb = link_points(bare, wb, Pose::Identity(), q);
    const auto pm = link_points(mounted, wm, base, q);
    for (size_t i = 0; i < pb.size(); ++i) EXPECT_LT((pm[i] - T * pb[i]).norm(), 1e-14);
    const int link = uniform_int(0, bare.joints() - 1);
    Vector3d p = random_vector(0.1);
    if (planar) p.z() = 0.0;
    const MatrixXd Jb = point_jacobian(bare, wb, Pose::Identity(), q, link, p);
    const MatrixXd Jm = point_jacobian(mounted, wm, base, q, link, T * p);
    EXPECT_LT(max_abs(Jm - T.linear() * Jb), 1e-14);
    EXPECT_LT(max_abs(joint_inertia(mounted, wm, q) - joint_inertia(bare, wb, q)), 1e-16);
    const Vector3d g = random_vector(10.0);
    const VectorXd tm = gravity_torques(mounted, wm, base, q, g);
    const VectorXd tb = gravity_torques(bare, wb, Pose::Identity(), q, T.linear().transpose() * g);
    EXPECT_LT((tm - tb).norm(), 1e-14);
    // The base argument alone moves the finger the same way.
    const auto pbase = link_points(bare, wb, T, q);
    for (size_t i = 0; i < pb.size(); ++i) EXPECT_LT((pbase[i] - pm[i]).norm(), 1e-14);
  }
}

TEST_F(Mechanics, WorkspaceIndependentOfHistory) {
  const Finger f = random_finger(false, 4);
  FingerWorkspace ws(f);
  const VectorXd q = random_q(4);
  const MatrixXd J0 = point_jacobian(f, ws, Pose::Identity(), q, 1, Vector3d(0.01, 0.02, 0.03));
  (void)point_jacobian(f, ws, Pose::Identity(), random_q(4), 3, Vector3d(0.1, 0, 0));
  (void)joint_inertia(f, ws, random_q(4));
  EXPECT_EQ(max_abs(point_jacobian(f, ws, Pose::Identity(), q, 1, Vector3d(0.01, 0.02, 0.03)) - J0), 0.0);
  // A copied finger and a moved workspace still work (the chain is shared).
  Finger copy = f;
  FingerWorkspace moved(std::move(ws));
  EXPECT_EQ(max_abs(point_jacobian(copy, moved, Pose::Identity(), q, 1, Vector3d(0.01, 0.02, 0.03)) - J0), 0.0);
}

TEST_F(Mechanics, Limits) {
  const Finger f({rod_link(0.05, 0.025, kPi / 2, kPi), rod_link(0.05, 0.025, -kPi, 0.0)});
  EXPECT_EQ((f.lower_limits() - Eigen::Vector2d(kPi / 2, -kPi)).norm(), 0.0);
  EXPECT_EQ((f.upper_limits() - Eigen::Vector2d(kPi, 0.0)).norm(), 0.0);
  EXPECT_TRUE(f.within_limits(Eigen::Vector2d(2.0, -1.0), 0.0));
  EXPECT_TRUE(f.within_limits(Eigen::Vector2d(kPi / 2 - 1e-10, -1.0), 1e-9));
  EXPECT_FALSE(f.within_limits(Eigen::Vector2d(kPi / 2 - 1e-8, -1.0), 1e-9));
  EXPECT_FALSE(f.within_limits(Eigen::Vector2d(2.0, 0.1), 1e-9));
  EXPECT_FALSE(f.within_limits(Eigen::Vector3d(2.0, -1.0, 0.0), 1e-9));
  EXPECT_FALSE(f.within_limits(Eigen::Vector2d(kNaN, -1.0), 1e-9));  // NaN is within no limits
  EXPECT_FALSE(f.within_limits(Eigen::Vector2d(2.0, kNaN), 1e-9));
}

// ------------------------------------------------------ inverse kinematics

Finger paper_finger(int which) {
  const double l = 0.05, m = 0.025;
  if (which == 1)
    return Finger({rod_link(l, m, kPi / 2, kPi), rod_link(l, m, -kPi, 0.0)}, planar_pose(-0.015, 0, 0), "finger1");
  return Finger({rod_link(l, m, 0.0, kPi / 2), rod_link(l, m, 0.0, kPi)}, planar_pose(0.015, 0, 0), "finger2");
}

TEST_F(Mechanics, IkRoundTripPaperFingers) {
  for (int which = 1; which <= 2; ++which) {
    const Finger f = paper_finger(which);
    FingerWorkspace ws(f);
    for (int trial = 0; trial < 100; ++trial) {
      SCOPED_TRACE("trial " + std::to_string(trial));
      const Pose base = trial < 50 ? Pose::Identity() : random_pose(true);
      Eigen::Vector2d q(uniform(f.links()[0].lower, f.links()[0].upper), uniform(f.links()[1].lower, f.links()[1].upper));
      const Vector3d x = link_points(f, ws, base, q).back();
      const IkResult r = inverse_kinematics_planar(f, base, x);
      EXPECT_EQ(r.status, IkStatus::Ok);
      if (r.status != IkStatus::Ok) continue;
      EXPECT_EQ(r.q.size(), 2);
      EXPECT_TRUE(f.within_limits(r.q, kJointLimitTolerance));
      EXPECT_LT((link_points(f, ws, base, r.q).back() - x).norm(), 1e-12);
      EXPECT_FALSE(r.solutions.empty());
      EXPECT_LE(r.solutions.size(), 2u);
      bool found = false;
      for (const VectorXd& s : r.solutions) {
        EXPECT_TRUE(f.within_limits(s, kJointLimitTolerance));
        EXPECT_LT((link_points(f, ws, base, s).back() - x).norm(), 1e-12);
        found = found || (s - q).norm() < 1e-7;
      }
      EXPECT_TRUE(found);  // the configuration we started from is among the solutions
      EXPECT_EQ((r.q - r.solutions.front()).norm(), 0.0);
      for (size_t i = 1; i < r.solutions.size(); ++i) EXPECT_LE(r.solutions[i - 1][1], r.solutions[i][1]);
    }
  }
}

TEST_F(Mechanics, IkGeneralLinksRoundTrip) {
  // Links with tips off the x axis and different lengths, full limits: both
  // elbows appear and both reach the target.
  for (int trial = 0; trial < 30; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Link a = random_link(true), b = random_link(true);
    const Finger f({a, b}, random_pose(true));
    FingerWorkspace ws(f);
    const Pose base = random_pose(true);
    const VectorXd q = random_q(2);
    if (std::abs(std::sin(q[1] + std::atan2(b.tip.y(), b.tip.x()) - std::atan2(a.tip.y(), a.tip.x()))) < 1e-3)
      continue;  // too near the straight elbow
    const Vector3d x = link_points(f, ws, base, q).back();
    const IkResult r = inverse_kinematics_planar(f, base, x);
    EXPECT_EQ(r.status, IkStatus::Ok);
    EXPECT_EQ(r.solutions.size(), 2);
    for (const VectorXd& s : r.solutions) EXPECT_LT((link_points(f, ws, base, s).back() - x).norm(), 1e-12);
  }
}

TEST_F(Mechanics, IkUnreachableAndOutsideLimits) {
  const Finger f1 = paper_finger(1), f2 = paper_finger(2);
  const Pose I = Pose::Identity();
  // Too far: beyond l1 + l2 = 0.1 from the first joint.
  EXPECT_EQ(inverse_kinematics_planar(f1, I, Vector3d(-0.015 - 0.1001, 0, 0)).status, IkStatus::Unreachable);
  EXPECT_EQ(inverse_kinematics_planar(f2, I, Vector3d(0.015, 0.2, 0)).status, IkStatus::Unreachable);
  {
    const IkResult r = inverse_kinematics_planar(f1, I, Vector3d(1.0, 1.0, 0));
    EXPECT_EQ(r.status, IkStatus::Unreachable);
    EXPECT_TRUE(r.solutions.empty());
    EXPECT_EQ(r.q.size(), 0);
  }
  // Too near with unequal links: inside |l1 - l2| = 0.02.
  const Finger uneq({rod_link(0.05, 0.02, -kPi, kPi), rod_link(0.03, 0.01, -kPi, kPi)});
  EXPECT_EQ(inverse_kinematics_planar(uneq, I, Vector3d(0.01, 0.005, 0)).status, IkStatus::Unreachable);
  EXPECT_EQ(inverse_kinematics_planar(uneq, I, Vector3d(0.0, 0.0, 0)).status, IkStatus::Unreachable);
  EXPECT_EQ(inverse_kinematics_planar(uneq, I, Vector3d(0.0, 0.021, 0)).status, IkStatus::Ok);
  // Reachable but outside the limits: finger 1 (q1 in [π/2, π]) cannot reach
  // to its right, finger 2 (q1 in [0, π/2]) cannot reach to its left.
  {
    const IkResult r = inverse_kinematics_planar(f1, I, Vector3d(-0.015 + 0.07, 0.0, 0));
    EXPECT_EQ(r.status, IkStatus::OutsideLimits);
    EXPECT_TRUE(r.solutions.empty());
  }
  EXPECT_EQ(inverse_kinematics_planar(f2, I, Vector3d(0.015 - 0.07, 0.0, 0)).status, IkStatus::OutsideLimits);
  EXPECT_EQ(inverse_kinematics_planar(f2, I, Vector3d(0.015, -0.07, 0)).status, IkStatus::OutsideLimits);
  // Finger 2 bends only one way, so of a target's two elbows only one fits.
  {
    FingerWorkspace ws(f2);
    const Vector3d x = link_points(f2, ws, I, Eigen::Vector2d(0.3, 1.2)).back();
    const IkResult r = inverse_kinematics_planar(f2, I, x);
    EXPECT_EQ(r.status, IkStatus::Ok);
    EXPECT_EQ(r.solutions.size(), 1u);
    EXPECT_LT((r.q - Eigen::Vector2d(0.3, 1.2)).norm(), 1e-10);
  }
  // Fully stretched (boundary of the workspace) is reachable.
  {
    FingerWorkspace ws(f1);
    const Vector3d x = link_points(f1, ws, I, Eigen::Vector2d(2.0, 0.0)).back();
    const IkResult r = inverse_kinematics_planar(f1, I, x);
    EXPECT_EQ(r.status, IkStatus::Ok);
    if (r.status == IkStatus::Ok) EXPECT_LT((link_points(f1, ws, I, r.q).back() - x).norm(), 1e-9);
  }
  EXPECT_EQ(std::string(to_string(IkStatus::Ok)), "ok");
  EXPECT_EQ(std::string(to_string(IkStatus::Unreachable)), "unreachable");
  EXPECT_EQ(std::string(to_string(IkStatus::OutsideLimits)), "outside_limits");
}

// -------------------------------------------------- grasp matrix and Jacobian

TEST_F(Mechanics, GraspMatrixBlocks) {
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Vector3d p = random_vector(0.1), o = random_vector(0.1);
    const MatrixXd Gp = grasp_matrix_block(Space::Planar, p, o);
    MatrixXd want_p(3, 2);
    want_p << 1, 0, 0, 1, -(p.y() - o.y()), p.x() - o.x();
    EXPECT_EQ(Gp.rows(), 3);
    EXPECT_EQ(Gp.cols(), 2);
    EXPECT_LT(max_abs(Gp - want_p), 1e-16);
    const MatrixXd Gs = grasp_matrix_block(Space::Spatial, p, o);
    const Vector3d r = p - o;
    MatrixXd want_s(6, 3);
    want_s << 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    EXPECT_LT(max_abs(Gs - want_s), 1e-16);
  }
}

TEST_F(Mechanics, GraspMatrixResultant) {
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    for (Space space : {Space::Planar, Space::Spatial}) {
      const bool planar = space == Space::Planar;
      const int L = uniform_int(1, 5), d = point_dim(space);
      Vector3d o = random_vector(0.1);
      if (planar) o.z() = 0.0;
      std::vector<Contact> contacts;
      VectorXd f(L * d);
      Vector3d force = Vector3d::Zero(), moment = Vector3d::Zero();
      for (int j = 0; j < L; ++j) {
        Contact c;
        c.point = random_vector(0.1);
        Vector3d fj = random_vector(5.0);
        if (planar) c.point.z() = fj.z() = 0.0;
        contacts.push_back(c);
        f.segment(j * d, d) = fj.head(d);
        force += fj;
        moment += (c.point - o).cross(fj);
      }
      const MatrixXd G = grasp_matrix(space, contacts, o);
      EXPECT_EQ(G.rows(), wrench_dim(space));
      EXPECT_EQ(G.cols(), L * d);
      const VectorXd w = G * f;
      VectorXd want(wrench_dim(space));
      if (planar)
        want << force.x(), force.y(), moment.z();
      else
        want << force, moment;
      EXPECT_LT((w - want).norm(), 1e-13);
    }
  }
  EXPECT_EQ(grasp_matrix(Space::Spatial, {}, Vector3d::Zero()).cols(), 0);
}

TEST_F(Mechanics, ContactJacobianStructure) {
  for (int trial = 0; trial < 10; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    for (Space space : {Space::Planar, Space::Spatial}) {
      const bool planar = space == Space::Planar;
      const int d = point_dim(space);
      std::vector<Finger> fingers;
      std::vector<VectorXd> q;
      std::vector<Contact> contacts;
      const Pose base = random_pose(planar);
      for (int i = 0; i < 3; ++i) {
        fingers.push_back(random_finger(planar, uniform_int(1, 4)));
        q.push_back(random_q(fingers.back().joints()));
        for (int c = 0; c <= i; ++c) {  // 1, 2, 3 contacts on fingers 0, 1, 2
          Contact k;
          k.finger = i;
          k.link = uniform_int(0, fingers.back().joints() - 1);
          k.point = random_vector(0.1);
          if (planar) k.point.z() = 0.0;
          k.normal = Vector3d::UnitX();
          k.friction = 0.5;
          contacts.push_back(k);
        }
      }
      const MatrixXd J = contact_jacobian(space, fingers, base, q, contacts);
      int rows = 0, cols = 0;
      for (const auto& f : fingers) cols += f.joints();
      rows = static_cast<int>(contacts.size()) * d;
      EXPECT_EQ(J.rows(), rows);
      EXPECT_EQ(J.cols(), cols);
      if (J.rows() != rows || J.cols() != cols) continue;
      // Row block of contact j: its finger's columns hold the point Jacobian;
      // every other finger's columns are zero.
      for (size_t j = 0; j < contacts.size(); ++j) {
        int col = 0;
        for (int i = 0; i < 3; ++i) {
          const int n = fingers[i].joints();
          const MatrixXd block = J.block(static_cast<int>(j) * d, col, d, n);
          if (i == contacts[j].finger) {
            FingerWorkspace ws(fingers[i]);
            const MatrixXd Jp = point_jacobian(fingers[i], ws, base, q[i], contacts[j].link, contacts[j].point);
            EXPECT_LT(max_abs(block - Jp.topRows(d)), 1e-15);
            EXPECT_LT(max_abs(block - hand_point_jacobian(fingers[i], base, q[i], contacts[j].link, contacts[j].point)
                                      .topRows(d)), 1e-13);
          } else {
            EXPECT_EQ(block.norm(), 0.0);
          }
          col += n;
        }
      }
    }
  }
  // A finger with no contacts contributes columns but no rows.
  {
    std::vector<Finger> fingers{random_finger(true, 2), random_finger(true, 3)};
    std::vector<VectorXd> q{random_q(2), random_q(3)};
    Contact c;
    c.finger = 1;
    c.link = 2;
    c.point = Vector3d(0.01, 0.02, 0);
    const MatrixXd J = contact_jacobian(Space::Planar, fingers, Pose::Identity(), q, {c});
    EXPECT_EQ(J.rows(), 2);
    EXPECT_EQ(J.cols(), 5);
    EXPECT_EQ(J.leftCols(2).norm(), 0.0);
  }
}

// ------------------------------------------------------------- friction cones

double angle_between(const Vector3d& a, const Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

TEST_F(Mechanics, ConeGeneratorsPlanar) {
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const double mu = uniform(0.0, 1.5), th = uniform(-kPi, kPi);
    const Vector3d n(std::cos(th), std::sin(th), 0.0);
    const MatrixXd E = friction_cone_generators(Space::Planar, n * uniform(0.5, 3.0), mu);
    EXPECT_EQ(E.rows(), 2);
    EXPECT_EQ(E.cols(), 2);
    const Vector3d e0(E(0, 0), E(1, 0), 0), e1(E(0, 1), E(1, 1), 0);
    EXPECT_NEAR(angle_between(e0, n), std::atan(mu), 1e-14);
    EXPECT_NEAR(angle_between(e1, n), std::atan(mu), 1e-14);
    if (mu > 0.01) {
      EXPECT_LT(n.cross(e0).z() * n.cross(e1).z(), 0.0);  // one on each side of the normal
      EXPECT_NEAR(angle_between(e0, e1), 2 * std::atan(mu), 1e-14);
    }
  }
}

TEST_F(Mechanics, ConeGeneratorsSpatial) {
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const double mu = uniform(0.05, 1.5);
    const Vector3d n = random_unit();
    const int m = uniform_int(3, 12);
    const MatrixXd Ei = friction_cone_generators(Space::Spatial, 2.5 * n, mu, m, ConeApproximation::Inscribed);
    const MatrixXd Ec = friction_cone_generators(Space::Spatial, 2.5 * n, mu, m, ConeApproximation::Circumscribed);
    EXPECT_EQ(Ei.rows(), 3);
    EXPECT_EQ(Ei.cols(), m);
    EXPECT_EQ(Ec.rows(), 3);
    EXPECT_EQ(Ec.cols(), m);
    for (int k = 0; k < m; ++k) {
      // Inscribed: every edge lies on the cone.
      EXPECT_NEAR(angle_between(Ei.col(k), n), std::atan(mu), 1e-13);
      // Circumscribed: at unit height along n, the face through edges k and
      // k+1 is a line at distance μ from the axis, touching the circle.
      const Vector3d a = Ec.col(k) / Ec.col(k).dot(n), b = Ec.col((k + 1) % m) / Ec.col((k + 1) % m).dot(n);
      const Vector3d ab = (b - a).normalized();
      const Vector3d off = (n - a) - (n - a).dot(ab) * ab;
      EXPECT_NEAR(off.norm(), mu, 1e-13);
      EXPECT_GT(Ec.col(k).dot(n), 0.0);
      // The edges themselves lie outside the cone (a pyramid about it).
      EXPECT_GT(angle_between(Ec.col(k), n), std::atan(mu));
    }
    // Successive edges go round the normal, all the way round once.
    double turn = 0.0;
    for (int k = 0; k < m; ++k) {
      const Vector3d a = Ei.col(k) - Ei.col(k).dot(n) * n, b = Ei.col((k + 1) % m) - Ei.col((k + 1) % m).dot(n) * n;
      turn += std::atan2(n.dot(a.cross(b)), a.dot(b));
    }
    EXPECT_NEAR(std::abs(turn), 2 * kPi, 1e-12);
  }
  // Axis-aligned normals (unitOrthogonal edge cases).
  for (const Vector3d& n : {Vector3d(0, 0, 1), Vector3d(0, 0, -1), Vector3d(1, 0, 0), Vector3d(0, -1, 0)}) {
    const MatrixXd E = friction_cone_generators(Space::Spatial, n, 0.4, 4);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(angle_between(E.col(k), n), std::atan(0.4), 1e-14);
  }
  // μ = 0: every generator is the normal.
  const MatrixXd E0 = friction_cone_generators(Space::Spatial, Vector3d(0, 0, 2), 0.0, 5);
  for (int k = 0; k < 5; ++k) EXPECT_LT((E0.col(k).normalized() - Vector3d::UnitZ()).norm(), 1e-15);
}

// -------------------------------------------------------------- the object

TEST_F(Mechanics, Object) {
  const Object o = rectangle_object(0.04, 0.02, 0.1, 0.6);
  EXPECT_EQ(o.vertices.size(), 4);
  const MatrixXd Mp = object_mass_matrix(o, Space::Planar);
  EXPECT_EQ(Mp.rows(), 3);
  EXPECT_EQ(Mp.cols(), 3);
  EXPECT_NEAR(Mp(0, 0), 0.1, 1e-16);
  EXPECT_NEAR(Mp(1, 1), 0.1, 1e-16);
  EXPECT_NEAR(Mp(2, 2), 0.1 * (0.04 * 0.04 + 0.02 * 0.02) / 12, 1e-18);
  EXPECT_EQ(std::abs(Mp(0, 1)) + std::abs(Mp(0, 2)) + std::abs(Mp(1, 2)), 0.0);
  const MatrixXd Ms = object_mass_matrix(o, Space::Spatial);
  EXPECT_EQ(Ms.rows(), 6);
  EXPECT_EQ(Ms.cols(), 6);
  EXPECT_NEAR(Ms(3, 3), 0.1 * 0.02 * 0.02 / 12, 1e-18);
  EXPECT_NEAR(Ms(4, 4), 0.1 * 0.04 * 0.04 / 12, 1e-18);
  // Counter-clockwise, centred, of the right size.
  Vector3d c = Vector3d::Zero();
  double area = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    c += o.vertices[i] / 4.0;
    area += 0.5 * o.vertices[i].cross(o.vertices[(i + 1) % 4]).z();
  }
  EXPECT_LT(c.norm(), 1e-16);
  EXPECT_NEAR(area, 0.04 * 0.02, 1e-16);
  Object copy = o;
  copy.candidates.push_back({Vector3d(0.02, 0, 0), Vector3d(-3, 0, 0)});
  normalize_normals(copy);  // validate only checks
  validate(copy);
  EXPECT_LT((copy.candidates[0].normal - Vector3d(-1, 0, 0)).norm(), 1e-16);
  const Pose pose = planar_pose(0.1, 0.2, kPi / 2);
  const auto placed = placed_vertices(o, pose);
  EXPECT_LT((placed[1] - Vector3d(0.1 + 0.01, 0.2 + 0.02, 0)).norm(), 1e-15);
}

// -------------------------------------------------------------- bad input

TEST_F(Mechanics, BadInput) {
  const double l = 0.05, m = 0.025;
  auto rods = [&] { return std::vector<Link>{rod_link(l, m, -1, 1), rod_link(l, m, -1, 1)}; };
  EXPECT_INVALID(rod_link(0.0, m, -1, 1), "length");
  EXPECT_INVALID(rod_link(-0.1, m, -1, 1), "length");
  EXPECT_INVALID(rod_link(kNaN, m, -1, 1), "length");
  EXPECT_INVALID(rod_link(l, 0.0, -1, 1), "mass");
  EXPECT_INVALID(rod_link(l, -1.0, -1, 1), "mass");
  EXPECT_INVALID(Finger(std::vector<Link>{}), "links");
  {
    auto ls = rods();
    ls[1].mass = 0.0;
    EXPECT_INVALID(Finger{ls}, "links[1].mass");
    ls[1].mass = -2.0;
    EXPECT_INVALID(Finger{ls}, "links[1].mass");
  }
  {
    auto ls = rods();
    ls[0].tip = Vector3d::Zero();
    EXPECT_INVALID(Finger{ls}, "links[0].tip");
    ls[0].tip = Vector3d(kNaN, 0, 0);
    EXPECT_INVALID(Finger{ls}, "links[0].tip");
  }
  {
    auto ls = rods();
    ls[1].com = Vector3d(0, kNaN, 0);
    EXPECT_INVALID(Finger{ls}, "links[1].com");
  }
  {
    auto ls = rods();
    ls[0].lower = 1.0;
    ls[0].upper = 0.5;
    EXPECT_INVALID(Finger{ls}, "links[0].lower");
    ls[0].lower = kNaN;
    EXPECT_INVALID(Finger{ls}, "links[0].lower");
  }
  {
    auto ls = rods();
    ls[1].axis = Vector3d::Zero();
    EXPECT_INVALID(Finger{ls}, "links[1].axis");
  }
  {
    auto ls = rods();
    ls[0].inertia(0, 1) = 1e-3;  // not symmetric
    EXPECT_INVALID(Finger{ls}, "links[0].inertia");
    ls[0].inertia = -Matrix3d::Identity();
    EXPECT_INVALID(Finger{ls}, "links[0].inertia");
  }
  {
    auto ls = rods();
    ls[1].radius = -0.01;
    EXPECT_INVALID(Finger{ls}, "links[1].radius");
  }
  {
    Pose bad = Pose::Identity();
    bad.translation().x() = kNaN;
    EXPECT_INVALID(Finger(rods(), bad), "mount");
  }
  const Finger f(rods());
  FingerWorkspace ws(f);
  const Pose I = Pose::Identity();
  EXPECT_INVALID(link_points(f, ws, I, VectorXd::Zero(3)), "q:");
  EXPECT_INVALID(link_points(f, ws, I, VectorXd::Zero(1)), "q:");
  EXPECT_INVALID(joint_inertia(f, ws, VectorXd::Zero(3)), "q:");
  EXPECT_INVALID(gravity_basis(f, ws, I, VectorXd::Zero(1)), "q:");
  EXPECT_INVALID(gravity_torques(f, ws, I, VectorXd::Zero(3), Vector3d(0, -9.8, 0)), "q:");
  EXPECT_INVALID(point_jacobian(f, ws, I, VectorXd::Zero(3), 0, Vector3d::Zero()), "q:");
  EXPECT_INVALID(link_points(f, ws, I, Eigen::Vector2d(0.0, kNaN)), "q:");
  EXPECT_INVALID(point_jacobian(f, ws, I, VectorXd::Zero(2), 2, Vector3d::Zero()), "link:");
  EXPECT_INVALID(point_jacobian(f, ws, I, VectorXd::Zero(2), -1, Vector3d::Zero()), "link:");
  EXPECT_INVALID(point_jacobian(f, ws, I, VectorXd::Zero(2), 0, Vector3d(kNaN, 0, 0)), "point");
  EXPECT_INVALID(gravity_torques(f, ws, I, VectorXd::Zero(2), Vector3d(0, kNaN, 0)), "gravity");
  EXPECT_INVALID(inverse_kinematics_planar(f, I, Vector3d(kNaN, 0, 0)), "target");
  EXPECT_INVALID(inverse_kinematics_planar(Finger({rod_link(l, m, -1, 1)}), I, Vector3d(0.01, 0, 0)), "finger");
  EXPECT_INVALID(inverse_kinematics_planar(random_finger(false, 2), I, Vector3d(0.01, 0, 0)), "finger");
  EXPECT_INVALID(inverse_kinematics_planar(random_finger(true, 3), I, Vector3d(0.01, 0, 0)), "finger");
  // Contacts and cones.
  EXPECT_INVALID(friction_cone_generators(Space::Planar, Vector3d::Zero(), 0.5), "normal");
  EXPECT_INVALID(friction_cone_generators(Space::Spatial, Vector3d::Zero(), 0.5), "normal");
  EXPECT_INVALID(friction_cone_generators(Space::Spatial, Vector3d(kNaN, 0, 1), 0.5), "normal");
  EXPECT_INVALID(friction_cone_generators(Space::Planar, Vector3d::UnitX(), -0.1), "friction");
  EXPECT_INVALID(friction_cone_generators(Space::Spatial, Vector3d::UnitZ(), kNaN), "friction");
  EXPECT_INVALID(friction_cone_generators(Space::Spatial, Vector3d::UnitZ(), 0.5, 2), "sides");
  {
    std::vector<Finger> fingers{f};
    Contact c;
    c.link = 5;
    EXPECT_INVALID(contact_jacobian(Space::Planar, fingers, I, {VectorXd::Zero(2)}, {c}), "link:");
    c.link = 0;
    EXPECT_INVALID(contact_jacobian(Space::Planar, fingers, I, {}, {c}), "q:");
    EXPECT_INVALID(contact_jacobian(Space::Planar, fingers, I, {VectorXd::Zero(3)}, {c}), "q:");
    c.finger = 1;
    EXPECT_INVALID(contact_jacobian(Space::Planar, fingers, I, {VectorXd::Zero(2)}, {c}), "contacts");
    std::vector<Finger> two{f, f};
    Contact c0, c1;
    c1.finger = 1;
    EXPECT_INVALID(contact_jacobian(Space::Planar, two, I, {VectorXd::Zero(2), VectorXd::Zero(2)}, {c1, c0}),
                  "contacts");
  }
  // Objects and poses.
  EXPECT_INVALID(rectangle_object(0.0, 0.02, 0.1, 0.5), "width");
  EXPECT_INVALID(rectangle_object(0.04, -0.02, 0.1, 0.5), "height");
  EXPECT_INVALID(rectangle_object(0.04, 0.02, 0.0, 0.5), "mass");
  EXPECT_INVALID(rectangle_object(0.04, 0.02, 0.1, -0.5), "friction");
  {
    Object o = rectangle_object(0.04, 0.02, 0.1, 0.5);
    std::swap(o.vertices[1], o.vertices[3]);  // clockwise
    EXPECT_INVALID(validate(o), "object.vertices");
  }
  {
    Object o = rectangle_object(0.04, 0.02, 0.1, 0.5);
    o.candidates.push_back({Vector3d(0.02, 0, 0), Vector3d::Zero()});
    EXPECT_INVALID(validate(o), "object.candidates[0].normal");
    normalize_normals(o);  // a zero normal stays zero: still refused
    EXPECT_INVALID(validate(o), "object.candidates[0].normal");
  }
  {
    // validate only checks: a normal of length 2 is refused until
    // normalize_normals makes it (−1, 0, 0), which validate then accepts.
    Object o = rectangle_object(0.04, 0.02, 0.1, 0.5);
    o.candidates.push_back({Vector3d(0.02, 0, 0), Vector3d(-2, 0, 0)});
    EXPECT_INVALID(validate(o), "object.candidates[0].normal");
    EXPECT_EQ(o.candidates[0].normal, Vector3d(-2, 0, 0)) << "validate must not change what it checks";
    normalize_normals(o);
    EXPECT_EQ(o.candidates[0].normal, Vector3d(-1, 0, 0));
    EXPECT_NO_THROW(validate(o));
  }
  {
    Object o = rectangle_object(0.04, 0.02, 0.1, 0.5);
    o.mass = -1;
    EXPECT_INVALID(validate(o), "object.mass");
  }
  EXPECT_INVALID(planar_pose(kNaN, 0, 0), "pose x");
  EXPECT_INVALID(lift_point(VectorXd::Zero(4), "target"), "target");
  EXPECT_INVALID(lift_point(Eigen::Vector2d(kNaN, 0), "target"), "target");
}

}  // namespace

// A workspace serves the finger it was built for (and copies of it), and
// says so instead of computing with another finger's chain; planar inverse
// kinematics rejects a target off the finger's plane.
TEST_F(Mechanics, WorkspaceBelongsToItsFingerAndIkStaysInPlane) {
  Finger a({rod_link(0.05, 0.025, -kPi, kPi), rod_link(0.05, 0.025, -kPi, kPi)});
  Finger b({rod_link(0.04, 0.02, -kPi, kPi)});
  const Finger a_copy = a;
  FingerWorkspace ws(a);
  const VectorXd q2 = VectorXd::Zero(2), q1 = VectorXd::Zero(1);
  EXPECT_INVALID(link_points(b, ws, Pose::Identity(), q1), "ws:");
  EXPECT_INVALID(joint_inertia(b, ws, q1), "ws:");
  EXPECT_EQ(link_points(a_copy, ws, Pose::Identity(), q2).size(), 3);  // a copy shares its chain
  EXPECT_EQ(inverse_kinematics_planar(a, Pose::Identity(), Vector3d(0.05, 0.05, 0.0)).status, IkStatus::Ok);
  EXPECT_EQ(inverse_kinematics_planar(a, Pose::Identity(), Vector3d(0.05, 0.05, 0.3)).status, IkStatus::Unreachable);
}

