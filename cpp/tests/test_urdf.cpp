// Tests of URDF hands and the general inverse kinematics, against references
// written here: the planar finger of tests/data/three_finger_hand.urdf
// derived by hand, central differences, the closed-form two-link IK.
// (Pinocchio on the same URDFs, the Allegro hand included: tests/test_urdf.py.)
#include "graspopt/finger.hpp"
#include "graspopt/general_ik.hpp"
#include "graspopt/inverse_kinematics.hpp"
#include "graspopt/urdf_hand.hpp"

#include <gtest/gtest.h>

#include <kdl/chain.hpp>

#include <cmath>
#include <random>
#include <string>
#include <utility>

using namespace graspopt;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

const std::string kHand = std::string(GRASPOPT_TEST_DATA_DIR) + "/three_finger_hand.urdf";

std::mt19937& rng() {
  static std::mt19937 engine(14u);
  return engine;
}
double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng()); }

std::vector<Finger> hand() { return load_urdf_fingers(kHand, "palm", {"a_tip", "b3_link", "c3_link"}); }

VectorXd random_q(const Finger& f) {
  VectorXd q(f.joints());
  for (int k = 0; k < f.joints(); ++k) {
    const double lo = std::isfinite(f.lower_limits()[k]) ? f.lower_limits()[k] : -kPi;
    const double hi = std::isfinite(f.upper_limits()[k]) ? f.upper_limits()[k] : kPi;
    q[k] = uniform(lo, hi);
  }
  return q;
}

// The tip link's origin and frame from the chain (palm frame).
Vector3d tip_point(const Finger& f, FingerWorkspace& ws, const VectorXd& q) {
  return link_points(f, ws, Pose::Identity(), q).back();
}

Matrix3d rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Vector3d::UnitZ()) * Eigen::AngleAxisd(p, Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Vector3d::UnitX()))
      .toRotationMatrix();
}

// Finger a by hand: joints on z at (0.02, 0, 0.01), links 0.05, 0.04, tip 0.03.
struct PlanarA {
  static constexpr double l[3] = {0.05, 0.04, 0.03};
  VectorXd q;
  // Joint k's position and the angle of link k.
  Vector3d joint(int k) const {
    Vector3d p(0.02, 0.0, 0.01);
    double a = 0.0;
    for (int i = 0; i < k; ++i) a += q[i], p += l[i] * Vector3d(std::cos(a), std::sin(a), 0);
    return p;
  }
  double angle(int k) const { return q.head(k + 1).sum(); }
  // A point given in link k's frame, in the palm frame.
  Vector3d at(int k, const Vector3d& local) const {
    return joint(k) + Eigen::AngleAxisd(angle(k), Vector3d::UnitZ()) * local;
  }
  // Linear Jacobian of a point attached to link k.
  MatrixXd jacobian(int k, const Vector3d& p) const {
    MatrixXd J = MatrixXd::Zero(3, 3);
    for (int i = 0; i <= k; ++i) J.col(i) = Vector3d::UnitZ().cross(p - joint(i));
    return J;
  }
};

}  // namespace

TEST(UrdfHand, LoadsFingersWithLimitsAndEfforts) {
  const auto f = hand();
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(f[0].name(), "a_tip");
  EXPECT_EQ(f[0].joints(), 3);
  EXPECT_EQ(joint_names(f[1]), (std::vector<std::string>{"b1", "b2", "b3"}));
  EXPECT_EQ(f[0].lower_limits(), (VectorXd(3) << -0.8, 0.0, 0.0).finished());
  EXPECT_EQ(f[0].upper_limits(), (VectorXd(3) << 1.2, 1.6, 1.5).finished());
  EXPECT_EQ(f[0].effort_limits(), (VectorXd(3) << 1.5, 1.0, 0.5).finished());
  EXPECT_TRUE(f[0].links().empty());
  // The continuous joint is unbounded.
  EXPECT_EQ(f[2].lower_limits()[0], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(f[2].upper_limits()[0], std::numeric_limits<double>::infinity());
  EXPECT_TRUE(f[2].within_limits((VectorXd(3) << 40.0, 0.1, 0.1).finished(), 0.0));
  EXPECT_FALSE(f[0].planar());  // mounted 0.01 above the palm's plane
  // Link-built fingers have no effort limits.
  const Finger rods({rod_link(0.1, 0.1, -1, 1), rod_link(0.1, 0.1, -1, 1)});
  EXPECT_TRUE(std::isinf(rods.effort_limits()[0]) && std::isinf(rods.effort_limits()[1]));
}

TEST(UrdfHand, PlanarFingerByHand) {
  const Finger a = hand()[0];
  FingerWorkspace ws(a);
  // q = 0: everything along x.
  const VectorXd q0 = VectorXd::Zero(3);
  EXPECT_LT((tip_point(a, ws, q0) - Vector3d(0.14, 0.0, 0.01)).norm(), 1e-15);
  const MatrixXd J0 = point_jacobian(a, ws, Pose::Identity(), q0, 2, Vector3d(0.14, 0.0, 0.01));
  EXPECT_LT((J0.col(0) - Vector3d(0.0, 0.12, 0.0)).norm(), 1e-15);  // e_z × (0.12, 0, 0)
  EXPECT_LT((J0.col(2) - Vector3d(0.0, 0.03, 0.0)).norm(), 1e-15);

  for (int trial = 0; trial < 50; ++trial) {
    PlanarA h{random_q(a)};
    const auto pts = link_points(a, ws, Pose::Identity(), h.q);
    for (int k = 0; k < 3; ++k) EXPECT_LT((pts[k] - h.joint(k)).norm(), 1e-15);
    const Vector3d tip = h.at(2, Vector3d(0.03, 0, 0));
    EXPECT_LT((pts[3] - tip).norm(), 1e-15);
    const Vector3d p = h.at(1, Vector3d(0.01, 0.02, -0.003));
    EXPECT_LT((point_jacobian(a, ws, Pose::Identity(), h.q, 1, p) - h.jacobian(1, p)).norm(), 1e-15);

    // M_r = Σ_bodies m Jcᵀ Jc + I_zz (rotation about z only); g_r = −Σ m Jcᵀ g.
    struct BodyA {
      int link;
      double m;
      Vector3d com;
      double izz;
    };
    const Matrix3d R2 = rpy(0.3, 0.2, 0.1);
    const double izz2 = (R2 * Vector3d(1.5e-6, 6e-6, 5.5e-6).asDiagonal() * R2.transpose())(2, 2);
    const BodyA bodies[] = {{0, 0.05, {0.025, 0, 0}, 1.1e-5},
                            {1, 0.04, {0.02, 0.004, 0.003}, izz2},
                            {2, 0.02, {0.012, 0, 0}, 2e-6},
                            {2, 0.01, {0.03, 0, 0}, 2e-7}};  // a_tip, folded through the fixed joint
    MatrixXd M = MatrixXd::Zero(3, 3);
    VectorXd g = VectorXd::Zero(3);
    const Vector3d gravity(0.3, -9.81, 0.0);
    for (const BodyA& b : bodies) {
      const MatrixXd Jc = h.jacobian(b.link, h.at(b.link, b.com));
      M += b.m * Jc.transpose() * Jc;
      M.topLeftCorner(b.link + 1, b.link + 1).array() += b.izz;
      g -= b.m * Jc.transpose() * gravity;
    }
    EXPECT_LT((joint_inertia(a, ws, h.q) - M).norm(), 1e-12 * M.norm());
    EXPECT_LT((gravity_torques(a, ws, Pose::Identity(), h.q, gravity) - g).norm(), 1e-12 * g.norm());
  }
}

TEST(UrdfHand, JacobianMatchesCentralDifferences) {
  for (const Finger& f : hand()) {
    FingerWorkspace ws(f);
    for (int trial = 0; trial < 200; ++trial) {
      const VectorXd q = random_q(f);
      const Vector3d tip = tip_point(f, ws, q);
      const MatrixXd J = point_jacobian(f, ws, Pose::Identity(), q, f.joints() - 1, tip);
      const double h = 1e-6;
      for (int k = 0; k < f.joints(); ++k) {
        VectorXd qp = q, qm = q;
        qp[k] += h, qm[k] -= h;
        const Vector3d d = (tip_point(f, ws, qp) - tip_point(f, ws, qm)) / (2 * h);
        EXPECT_LT((J.col(k) - d).norm(), 1e-8) << f.name() << " joint " << k;
      }
    }
  }
}

// ≥ 1,000 reachable targets per finger: made by FK of random in-limit q.
TEST(GeneralIk, ReachesRandomTargetsWithinLimits) {
  for (const Finger& f : hand()) {
    const GeneralIk ik(f);
    const Vector3d point(0.002, -0.001, 0.004);  // fixed in the tip link
    int ok = 0, n = 1000;
    for (int trial = 0; trial < n; ++trial) {
      const VectorXd q = random_q(f);
      // The point in the palm frame: the tip frame (segment poses multiplied
      // out here, not by KDL's solver) applied to `point`, then the mount.
      KDL::Frame F = KDL::Frame::Identity();
      for (int k = 0; k < f.joints(); ++k) F = F * f.chain().getSegment(k).pose(q[k]);
      const Pose mount = f.mount();
      const Vector3d target =
          mount * (Vector3d(F.p.x(), F.p.y(), F.p.z()) +
                   Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(F.M.data) * point);
      const GeneralIkResult r = ik.solve(Pose::Identity(), point, target);
      if (r.status != IkStatus::Ok) {
        ADD_FAILURE() << f.name() << ": " << to_string(r.status) << " " << r.reason;
        continue;
      }
      EXPECT_TRUE(f.within_limits(r.q, 0.0));
      EXPECT_LE(r.error, 1e-9);
      ++ok;
    }
    std::printf("general IK, finger %s: %d/%d reached\n", f.name().c_str(), ok, n);
    EXPECT_EQ(ok, n);
    // Far away: unreachable, with the reason.
    const GeneralIkResult far = ik.solve(Pose::Identity(), point, Vector3d(1.0, 0.0, 0.0));
    EXPECT_EQ(far.status, IkStatus::Unreachable);
    EXPECT_NE(far.reason.find("reach"), std::string::npos) << far.reason;
  }
}

TEST(GeneralIk, RedundantPlanarFingerNearestRest) {
  // Planar 3-link (redundant in the plane): the answer reaches the target and
  // is (to first order) the nearest point to q_rest on its solution set.
  const Finger f({rod_link(0.05, 0.1, -1.5, 1.5), rod_link(0.04, 0.1, 0.0, 2.0), rod_link(0.03, 0.1, 0.0, 2.0)});
  ASSERT_TRUE(f.planar());
  FingerWorkspace ws(f);
  const GeneralIk ik(f);
  EXPECT_EQ(ik.redundancy(), 1);
  int interior = 0, optimal = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const VectorXd q = random_q(f);
    const Vector3d target = link_points(f, ws, Pose::Identity(), q).back();
    const GeneralIkResult r = ik.solve(Pose::Identity(), Vector3d::Zero(), target);
    ASSERT_EQ(r.status, IkStatus::Ok) << r.reason;
    EXPECT_LE((link_points(f, ws, Pose::Identity(), r.q).back() - target).norm(), 1e-10);
    EXPECT_TRUE(f.within_limits(r.q, 0.0));
    // First-order optimality on the solution set: q − q_rest ⟂ the null space of J.
    const MatrixXd J = point_jacobian(f, ws, Pose::Identity(), r.q, 2, target).topRows(2);
    const VectorXd null = Eigen::FullPivLU<MatrixXd>(J).kernel().col(0).normalized();
    const VectorXd rest = (f.lower_limits() + f.upper_limits()) / 2;
    const bool at_bound = ((r.q - f.lower_limits()).minCoeff() < 1e-6) || ((f.upper_limits() - r.q).minCoeff() < 1e-6);
    // Interior answers: first-order optimal to 1e-5 rad in nearly all cases;
    // near-straight fingers by a bound stop short (the worst is printed).
    if (!at_bound) {
      ++interior;
      const double off = std::abs(null.dot(r.q - rest));
      worst = std::max(worst, off);
      if (off <= 1e-5) ++optimal;
    }
  }
  std::printf("redundant planar finger: %d/%d interior answers optimal to 1e-5 rad, worst %.2g rad\n", optimal,
              interior, worst);
  EXPECT_GE(optimal, 0.95 * interior);
}

// The general IK finds the closed form's solutions on planar two-link fingers:
// the same status, and the closed-form solution nearest q_rest (the midpoint).
TEST(GeneralIk, MatchesClosedFormTwoLink) {
  const Finger fingers[] = {Finger({rod_link(0.1, 0.1, kPi / 2, kPi), rod_link(0.1, 0.1, -kPi, 0.0)}),
                            Finger({rod_link(0.1, 0.1, -2.5, 2.5), rod_link(0.07, 0.1, -2.8, 2.8)},
                                   planar_pose(0.03, -0.01, 0.4))};
  int compared = 0, same = 0, statuses = 0, total = 0;
  for (const Finger& f : fingers) {
    const GeneralIk ik(f);
    const PlanarTwoLinkIk closed(f);
    const VectorXd rest = (f.lower_limits() + f.upper_limits()) / 2;
    for (int trial = 0; trial < 1500; ++trial) {
      // Over the reach and a little beyond it, in the plane.
      const double r = 0.19 * std::sqrt(uniform(0, 1)), a = uniform(-kPi, kPi);
      const Vector3d target(r * std::cos(a), r * std::sin(a), 0.0);
      Eigen::Vector2d sol[2];
      int count = 0;
      const IkStatus cs = closed.solve(Pose::Identity(), target, sol, count);
      const GeneralIkResult g = ik.solve(Pose::Identity(), Vector3d::Zero(), target);
      ++total;
      if (g.status == cs) ++statuses;
      EXPECT_EQ(g.status, cs) << "target " << target.transpose() << ": " << g.reason;
      if (cs != IkStatus::Ok || g.status != IkStatus::Ok) continue;
      const VectorXd expected =
          count == 2 && (VectorXd(sol[1]) - rest).norm() < (VectorXd(sol[0]) - rest).norm() ? sol[1] : sol[0];
      ++compared;
      if ((g.q - expected).norm() <= 1e-9) ++same;
      EXPECT_LE((g.q - expected).norm(), 1e-9) << "target " << target.transpose();
    }
  }
  std::printf("closed form vs general IK: status equal %d/%d, q equal %d/%d\n", statuses, total, same, compared);
  EXPECT_GE(compared, 1000);
}

TEST(GeneralIk, NeverOkWithNonFiniteAngles) {
  // A point in the tip link at 1e155 m made every squared distance overflow: "ok" with NaN angles.
  const std::string xml =
      "<robot name='r'><link name='palm'/>"
      "<link name='l1'><inertial><mass value='0.1'/><inertia ixx='1e-5' ixy='0' ixz='0' iyy='1e-5' iyz='0' izz='1e-5'/></inertial></link>"
      "<link name='l2'><inertial><mass value='0.1'/><inertia ixx='1e-5' ixy='0' ixz='0' iyy='1e-5' iyz='0' izz='1e-5'/></inertial></link>"
      "<joint name='j1' type='revolute'><parent link='palm'/><child link='l1'/><axis xyz='0 0 1'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
      "<joint name='j2' type='revolute'><parent link='l1'/><child link='l2'/><origin xyz='0.05 0 0'/><axis xyz='0 1 0'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>";
  const Finger f = urdf_fingers_from_string(xml, "palm", {"l2"}).front();
  for (const double big : {1e155, 1e300}) {
    const Eigen::Vector3d far(big, 0.0, 0.0);
    for (const auto& [point, target] : {std::pair{far, far}, std::pair{far, Eigen::Vector3d::Zero().eval()},
                                        std::pair{Eigen::Vector3d::Zero().eval(), far}}) {
      const GeneralIkResult r = inverse_kinematics(f, Pose::Identity(), point, target);
      EXPECT_EQ(r.status, IkStatus::Unreachable) << r.reason;
      EXPECT_TRUE(r.q.allFinite());
    }
  }
}

// ---- what the URDF reader refuses --------------------------------------

namespace {

std::string robot(const std::string& body) {
  return "<?xml version=\"1.0\"?><robot name=\"r\">"
         "<link name=\"palm\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" "
         "izz=\"1\"/></inertial></link>" +
         body + "</robot>";
}
std::string link(const std::string& name, bool inertial = true) {
  return "<link name=\"" + name + "\">" +
         (inertial ? "<inertial><mass value=\"0.1\"/><inertia ixx=\"1e-5\" ixy=\"0\" ixz=\"0\" iyy=\"1e-5\" iyz=\"0\" "
                     "izz=\"1e-5\"/></inertial>"
                   : "") +
         "</link>";
}
std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><origin xyz=\"0.05 0 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
         "velocity=\"1\"/>" +
         extra + "</joint>";
}

// The error message for loading palm → tip from `xml`.
std::string error_of(const std::string& xml, const std::string& palm = "palm", const std::string& tip = "l2") {
  try {
    urdf_fingers_from_string(xml, palm, {tip});
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_MESSAGE(message, part1, part2)                                        \
  do {                                                                               \
    const std::string m_ = (message);                                                \
    EXPECT_NE(m_.find(part1), std::string::npos) << m_;                              \
    EXPECT_NE(m_.find(part2), std::string::npos) << m_;                              \
  } while (0)

}  // namespace

// One test per refused joint kind: palm → l1 → l2 with the second joint of `type`.
namespace {
std::string second_joint_error(const std::string& name, const std::string& type) {
  return error_of(robot(link("l1") + link("l2") + joint("j1", "revolute", "palm", "l1") + joint(name, type, "l1", "l2")));
}
}  // namespace
TEST(UrdfErrors, Floating) { EXPECT_MESSAGE(second_joint_error("free", "floating"), "'free'", "floating"); }
TEST(UrdfErrors, Planar) { EXPECT_MESSAGE(second_joint_error("slab", "planar"), "'slab'", "planar"); }
// A <mimic> of a joint that is not on the finger's path (here: on no finger) is refused.
TEST(UrdfErrors, MimicOffThePath) {
  EXPECT_MESSAGE(error_of(robot(link("l1") + link("l2") + joint("j1", "revolute", "palm", "l1") +
                                joint("j2", "revolute", "l1", "l2", "<mimic joint=\"j9\" multiplier=\"1\"/>"))),
                 "'j2' mimics joint 'j9', which is on neither this finger's palm-to-tip path",
                 "nor another listed finger's");
}

// Couplings the Finger constructor refuses, each naming the joint: a leader off the chain, a leader that
// is coupled itself, a multiplier that is not finite, and one per segment or none.
TEST(UrdfHand, BadCouplingsAreRefused) {
  const std::string xml = robot(link("l1") + link("l2") + joint("j1", "revolute", "palm", "l1") +
                                joint("j2", "revolute", "l1", "l2"));
  const Finger f = urdf_fingers_from_string(xml, "palm", {"l2"})[0];
  const VectorXd lo = f.lower_limits(), hi = f.upper_limits(), effort = f.effort_limits();
  auto refusal = [&](const std::vector<JointCoupling>& c) {
    try {
      Finger(f.chain(), lo, hi, effort, f.mount(), "f", c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_MESSAGE(refusal({{}, {5, 1.0, 0.0}}), "'j2'", "must follow an independent joint of the same chain");
  EXPECT_MESSAGE(refusal({{1, 1.0, 0.0}, {0, 1.0, 0.0}}), "'j1'", "must follow an independent joint");
  EXPECT_MESSAGE(refusal({{}, {0, std::nan(""), 0.0}}), "'j2'", "must be finite");
  EXPECT_MESSAGE(refusal({{}}), "couplings", "one per segment");
  // m = 0 holds the joint at its offset: within its limits [-1, 1] it loads, outside it does not.
  EXPECT_EQ(refusal({{}, {0, 0.0, 0.5}}), "(no error)");
  EXPECT_MESSAGE(refusal({{}, {0, 0.0, 1.5}}), "'j2'", "held at its offset");
}

// A telescoping finger: two prismatic joints along z, the second mimicking the first 1:1, each link
// 0.1 kg with its centre at its origin. By hand, with q̇_1 = q̇_2 = q̇: the tip moves 2 q̇ along z
// (J = 2 e_z); kinetic energy ½ m1 q̇² + ½ m2 (2 q̇)², so M_r = m1 + 4 m2; joint 1 holds both links and
// joint 2 the outer one against g = −9.81 e_z, and the actuator drives both: g_r = (m1 + 2 m2) 9.81.
TEST(UrdfHand, TelescopingMimicFingerByHand) {
  const std::string xml = robot(link("l1") + link("l2") + joint("j1", "prismatic", "palm", "l1") +
                                joint("j2", "prismatic", "l1", "l2", "<mimic joint=\"j1\"/>"));
  const std::vector<Finger> f = urdf_fingers_from_string(xml, "palm", {"l2"});
  ASSERT_EQ(f[0].joints(), 1);
  ASSERT_EQ(f[0].segments(), 2);
  EXPECT_EQ(f[0].joint_kinds()[0], JointKind::Prismatic);
  EXPECT_EQ(joint_names(f[0]), std::vector<std::string>{"j1"});
  EXPECT_FALSE(f[0].planar());
  FingerWorkspace ws(f[0]);
  for (double q : {-0.4, 0.0, 0.7}) {
    const VectorXd qv = VectorXd::Constant(1, q);
    const std::vector<Vector3d> p = link_points(f[0], ws, Pose::Identity(), qv);
    ASSERT_EQ(p.size(), 3u);
    EXPECT_LT((p[2] - Vector3d(0.1, 0.0, 2.0 * q)).norm(), 1e-15);
    const MatrixXd J = point_jacobian(f[0], ws, Pose::Identity(), qv, 1, p[2]);
    EXPECT_LT((J - Vector3d(0.0, 0.0, 2.0)).norm(), 1e-14) << J;
    EXPECT_NEAR(joint_inertia(f[0], ws, qv)(0, 0), 0.1 + 4 * 0.1, 1e-14);
    EXPECT_NEAR(gravity_torques(f[0], ws, Pose::Identity(), qv, Vector3d(0, 0, -9.81))[0], 0.3 * 9.81, 1e-13);
  }
}
TEST(UrdfErrors, MissingInertialOnMovingLink) {
  EXPECT_MESSAGE(error_of(robot(link("l1", false) + link("l2") + joint("j1", "revolute", "palm", "l1") +
                                joint("j2", "revolute", "l1", "l2"))),
                 "'l1'", "no <inertial>");
}
TEST(UrdfErrors, TipAbovePalm) {
  EXPECT_MESSAGE(error_of(robot(link("l1") + link("l2") + joint("j1", "revolute", "palm", "l1") +
                                joint("j2", "revolute", "l1", "l2")),
                          "l2", "palm"),
                 "above palm", "'l2'");
}
TEST(UrdfErrors, PalmNotAncestorOfTip) {
  EXPECT_MESSAGE(error_of(robot(link("l1") + link("l2") + joint("j1", "revolute", "palm", "l1") +
                                joint("j2", "revolute", "palm", "l2")),
                          "l1", "l2"),
                 "not an ancestor", "'l1'");
}
TEST(UrdfErrors, LinkNotThere) {
  const std::string xml = robot(link("l1") + joint("j1", "revolute", "palm", "l1"));
  EXPECT_MESSAGE(error_of(xml, "palm", "nope"), "no link 'nope'", "tip");
  EXPECT_MESSAGE(error_of(xml, "hand", "l1"), "no link 'hand'", "palm");
}
TEST(UrdfErrors, MovingJointOffThePath) {
  EXPECT_MESSAGE(error_of(robot(link("l1") + link("l2") + link("side") + joint("j1", "revolute", "palm", "l1") +
                                joint("j2", "revolute", "l1", "l2") + joint("js", "revolute", "l1", "side"))),
                 "'js'", "not on the palm-to-tip path");
}
TEST(UrdfErrors, MissingFileAndMalformedText) {
  try {
    load_urdf_fingers("/nonexistent/hand.urdf", "palm", {"tip"});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_MESSAGE(std::string(e.what()), "cannot open", "/nonexistent/hand.urdf");
  }
  EXPECT_MESSAGE(error_of("<robot name=\"r\"><link name=\"a\"></robot>"), "not a valid URDF", "urdf");
}
// Issue 24: what urdfdom dropped without a word, and trees that are not trees (docs/decisions.md,
// "URDF limits"); tests/test_urdf_limits.py has every attribute.
TEST(UrdfErrors, NonFiniteNumbersAreNamed) {
  const std::string nan_mass =
      "<link name=\"l1\"><inertial><mass value=\"nan\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
      "iyz=\"0\" izz=\"1\"/></inertial></link>";
  EXPECT_MESSAGE(error_of(robot(nan_mass + link("l2") + joint("j1", "revolute", "palm", "l1") +
                                joint("j2", "revolute", "l1", "l2"))),
                 "link 'l1' <inertial>", "<mass value=\"nan\">: expected a finite number");
  std::string j2 = joint("j2", "revolute", "l1", "l2");
  j2.replace(j2.find("0 0 1"), 5, "0 0 inf");
  EXPECT_MESSAGE(error_of(robot(link("l1") + link("l2") + joint("j1", "revolute", "palm", "l1") + j2)), "joint 'j2'",
                 "<axis xyz=\"0 0 inf\">");
}
TEST(UrdfErrors, SelfLoopsTwoParentsAndCycles) {
  const std::string base = link("l1") + link("l2") + joint("j1", "revolute", "palm", "l1") + joint("j2", "revolute", "l1", "l2");
  EXPECT_MESSAGE(error_of(robot(base + joint("self", "fixed", "l2", "l2"))), "joint 'self'",
                 "link 'l2' is both its parent and its child");
  EXPECT_MESSAGE(error_of(robot(base + joint("twice", "fixed", "palm", "l2"))), "joint 'twice'",
                 "already the child of joint 'j2'");
  EXPECT_MESSAGE(error_of(robot(base + link("b1") + link("b2") + joint("jb1", "fixed", "b2", "b1") +
                                joint("jb2", "fixed", "b1", "b2")),
                          "palm", "b1"),
                 "joints 'jb1', 'jb2' form a cycle", "link 'b1' is its own ancestor");
}
