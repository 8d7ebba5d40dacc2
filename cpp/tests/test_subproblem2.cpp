// Tests of Subproblem 2 (the vertex LP of Watanabe & Yoshikawa 2003, eq. (8)-(10)):
// a symmetric fingertip grasp whose φ is derived by hand, infeasible vertices
// of each kind (no equilibrium, kinematically incompatible, cut off), an
// enveloping finger that can follow a rotation about its first joint but not a
// translation, warm starts against cold solves, and bad input.
// tests/test_subproblem2.py compares the LP with the paper's own form solved by HiGHS.
#include "gtest_support.hpp"

#include "graspopt/contact.hpp"
#include "graspopt/finger.hpp"
#include "graspopt/inverse_kinematics.hpp"
#include "graspopt/object.hpp"
#include "graspopt/subproblem2.hpp"
#include "graspopt/types.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <vector>

using namespace graspopt;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kL = 0.05, kM = 0.025, kG = 9.8, kW = 4.0, kMu = 0.5;
constexpr double kWidth = 0.05, kHeight = 0.10;

// The paper's two fingers (paper-examples.md), joints 0.03 apart.
std::vector<Finger> paper_fingers() {
  return {Finger({rod_link(kL, kM, kPi / 2, kPi), rod_link(kL, kM, -kPi, 0.0)}, planar_pose(-0.015, 0, 0), "finger 1"),
          Finger({rod_link(kL, kM, 0.0, kPi / 2), rod_link(kL, kM, 0.0, kPi)}, planar_pose(0.015, 0, 0), "finger 2")};
}

Object paper_object() { return rectangle_object(kWidth, kHeight, kW / kG, kMu); }

VectorXd vec(std::initializer_list<double> v) {
  VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double a : v) x[i++] = a;
  return x;
}

Contact contact(int finger, int link, Vector2d p, Vector2d n, double mu, ContactKind kind = ContactKind::Fingertip) {
  Contact c;
  c.finger = finger;
  c.link = link;
  c.point = Vector3d(p.x(), p.y(), 0.0);
  c.normal = Vector3d(n.x(), n.y(), 0.0).normalized();
  c.friction = mu;
  c.kind = kind;
  return c;
}

// Fingertip Jacobian of a two-rod finger, by hand.
Eigen::Matrix2d tip_jacobian(const VectorXd& q) {
  const double a1 = q[0], a12 = q[0] + q[1];
  Eigen::Matrix2d J;
  J << -kL * std::sin(a1) - kL * std::sin(a12), -kL * std::sin(a12), kL * std::cos(a1) + kL * std::cos(a12),
      kL * std::cos(a12);
  return J;
}

// g_r of two uniform rods against g̃ = (0, −g): m g [l c1 + (l/2)(c1 + c12), (l/2) c12].
Vector2d gravity_torque(const VectorXd& q) {
  const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
  return kM * kG * Vector2d(kL * c1 + kL / 2 * (c1 + c12), kL / 2 * c12);
}

// min over n ≥ n_min of max_k |a_k n + b_k| (convex piecewise linear: least at
// n_min, at a zero of one term, or where two terms' magnitudes cross).
double minimax_1d(const std::vector<double>& a, const std::vector<double>& b, double n_min) {
  std::vector<double> cands{n_min};
  const size_t K = a.size();
  for (size_t i = 0; i < K; ++i) {
    if (a[i] != 0) cands.push_back(-b[i] / a[i]);
    for (size_t j = i + 1; j < K; ++j) {
      if (a[i] != a[j]) cands.push_back((b[j] - b[i]) / (a[i] - a[j]));
      if (a[i] != -a[j]) cands.push_back(-(b[i] + b[j]) / (a[i] + a[j]));
    }
  }
  double best = std::numeric_limits<double>::infinity();
  for (double n : cands) {
    if (n < n_min) continue;
    double m = 0;
    for (size_t k = 0; k < K; ++k) m = std::max(m, std::abs(a[k] * n + b[k]));
    best = std::min(best, m);
  }
  return best;
}

struct Grasp {
  std::vector<FingerState> states;
  GraspInstance instance;
  std::vector<VectorXd> q;
};

Grasp build(const std::vector<Finger>& fingers, const Pose& base, const std::vector<VectorXd>& q,
            const std::vector<std::vector<Contact>>& contacts) {
  Grasp g;
  g.q = q;
  for (size_t i = 0; i < fingers.size(); ++i) {
    FingerWorkspace ws(fingers[i]);
    g.states.push_back(finger_state(Space::Planar, fingers[i], ws, base, q[i], contacts[i]));
  }
  std::vector<const FingerState*> ptrs;
  for (const auto& s : g.states) ptrs.push_back(&s);
  g.instance = assemble_grasp(Space::Planar, ptrs, paper_object(), Pose::Identity());
  return g;
}

// Two fingertips at (∓w/2, y0), normals ±x, base (0, by).
Grasp symmetric(double by, double y0, double mu) {
  const auto fingers = paper_fingers();
  const Pose base = planar_pose(0.0, by, 0.0);
  const Vector2d p1(-kWidth / 2, y0), p2(kWidth / 2, y0);
  const IkResult ik1 = inverse_kinematics_planar(fingers[0], base, Vector3d(p1.x(), p1.y(), 0));
  const IkResult ik2 = inverse_kinematics_planar(fingers[1], base, Vector3d(p2.x(), p2.y(), 0));
  EXPECT_EQ(ik1.status, IkStatus::Ok) << "finger 1 reaching (" << p1.transpose() << ")";
  EXPECT_EQ(ik2.status, IkStatus::Ok) << "finger 2 reaching (" << p2.transpose() << ")";
  return build(fingers, base, {ik1.q, ik2.q},
               {{contact(0, 1, p1, Vector2d(1, 0), mu)}, {contact(1, 1, p2, Vector2d(-1, 0), mu)}});
}

// The hand derivation (see tests/test_subproblem2.py, symmetric_phi_by_hand):
// eq. (9) gives f_1 = (n, W/2), f_2 = (−n, W/2); eq. (10) n ≥ W/(2μ); eq. (8)
// with r̈ = 0 and J nonsingular gives q̈ = 0, so τ_i = J_iᵀ f_i + g_r,i, linear
// in n: φ = min over n ≥ W/(2μ) of max_k |a_k n + b_k|.
double symmetric_phi(const std::vector<VectorXd>& q, double mu, bool gravity) {
  std::vector<double> a, b;
  for (int i = 0; i < 2; ++i) {
    const Eigen::Matrix2d J = tip_jacobian(q[i]);
    const Vector2d gr = gravity ? gravity_torque(q[i]) : Vector2d::Zero();
    const double sign = i == 0 ? 1.0 : -1.0;
    for (int k = 0; k < 2; ++k) {
      a.push_back(sign * J(0, k));
      b.push_back(kW / 2 * J(1, k) + gr[k]);
    }
  }
  return minimax_1d(a, b, kW / (2 * mu));
}

TEST(Subproblem2, SymmetricByHand) {
  const double cases[][2] = {{-0.08, 0.0025}, {-0.1, -0.0175}, {-0.07, 0.0225}};
  for (const auto& c : cases) {
    for (double mu : {0.25, 0.5, 1.0}) {
      Grasp g = symmetric(c[0], c[1], mu);
      // mirror image: finger 2 at (π − q11, −q12)
      EXPECT_NEAR(g.q[1][0], kPi - g.q[0][0], 1e-9);
      EXPECT_NEAR(g.q[1][1], -g.q[0][1], 1e-9);
      for (bool gravity : {false, true}) {
        const VectorXd grav = gravity ? vec({0, -kG}) : vec({0, 0});
        const VertexResult r = solve_vertex(g.instance, VectorXd::Zero(3), vec({0, kW, 0}), grav);
        EXPECT_EQ(r.status, VertexStatus::Optimal);
        const double expected = symmetric_phi(g.q, mu, gravity);
        EXPECT_NEAR(r.phi, expected, 1e-9 * expected);
        EXPECT_NEAR(r.force[1], kW / 2, 1e-9);
        EXPECT_NEAR(r.force[3], kW / 2, 1e-9);
        EXPECT_GE(r.force[0], kW / (2 * mu) - 1e-9);
        EXPECT_NEAR(r.force[0], -r.force[2], 1e-9);
        EXPECT_LT(r.qdd.cwiseAbs().maxCoeff(), 1e-9);
        EXPECT_NEAR(r.tau.cwiseAbs().maxCoeff(), r.phi, 1e-12 + 1e-9 * r.phi);
        // τ = J_iᵀ f_i + g_r,i
        for (int i = 0; i < 2; ++i) {
          const Vector2d gr = gravity ? gravity_torque(g.q[i]) : Vector2d::Zero();
          const Vector2d tau = tip_jacobian(g.q[i]).transpose() * r.force.segment<2>(2 * i) + gr;
          EXPECT_LT((tau - r.tau.segment<2>(2 * i)).cwiseAbs().maxCoeff(), 1e-10);
        }
      }
    }
  }
}

TEST(Subproblem2, NoEquilibrium) {
  // μ = 0 on the two vertical sides: contact forces horizontal, no f_y.
  Grasp g = symmetric(-0.08, 0.0025, 0.0);
  VertexResult r = solve_vertex(g.instance, VectorXd::Zero(3), vec({0, kW, 0}), vec({0, 0}));
  EXPECT_EQ(r.status, VertexStatus::NoEquilibrium);
  EXPECT_FALSE(r.feasible());
  // (W, 0, 0) at y0 ≠ 0: the moment −y0 (n_1 − n_2) = −y0 W ≠ 0
  r = solve_vertex(g.instance, VectorXd::Zero(3), vec({kW, 0, 0}), vec({0, 0}));
  EXPECT_EQ(r.status, VertexStatus::NoEquilibrium);
  // no wrench at all is feasible without friction
  r = solve_vertex(g.instance, VectorXd::Zero(3), VectorXd::Zero(3), vec({0, -kG}));
  EXPECT_EQ(r.status, VertexStatus::Optimal);
  // any μ > 0 gives an equilibrium (squeeze n ≥ W / (2μ))
  Grasp h = symmetric(-0.08, 0.0025, 1e-3);
  r = solve_vertex(h.instance, VectorXd::Zero(3), vec({0, kW, 0}), vec({0, 0}));
  EXPECT_EQ(r.status, VertexStatus::Optimal);
  EXPECT_NEAR(r.phi, symmetric_phi(h.q, 1e-3, false), 1e-9 * r.phi);
}

// Finger 1 with its first joint at the pivot (−0.005, −0.065) and link 1 through
// the corner v = (−0.025, −0.05), fingertip on the left side; finger 2's
// fingertip on the right side.
struct Enveloping {
  Grasp grasp;
  std::vector<std::vector<Contact>> contacts;
};

Enveloping enveloping() {
  const auto fingers = paper_fingers();
  const Pose base = planar_pose(0.01, -0.065, 0.0);
  const Vector2d j1(-0.005, -0.065), v(-kWidth / 2, -kHeight / 2);
  const Vector2d d = v - j1;
  const double q11 = std::atan2(d.y(), d.x());
  const Vector2d elbow = j1 + kL * Vector2d(std::cos(q11), std::sin(q11));
  const double a12 = std::acos((-kWidth / 2 - elbow.x()) / kL);
  const VectorXd q1 = vec({q11, a12 - q11});
  const Vector2d tip1 = elbow + kL * Vector2d(std::cos(a12), std::sin(a12));
  EXPECT_TRUE(fingers[0].within_limits(q1, 1e-12));
  Vector2d n(-d.y(), d.x());
  n.normalize();
  if (n.dot(-v) < 0) n = -n;
  const Vector2d tip2(kWidth / 2, 0.0025);
  const IkResult ik2 = inverse_kinematics_planar(fingers[1], base, Vector3d(tip2.x(), tip2.y(), 0));
  EXPECT_EQ(ik2.status, IkStatus::Ok);
  Enveloping e;
  e.contacts = {{contact(0, 1, tip1, Vector2d(1, 0), kMu), contact(0, 0, v, n, kMu, ContactKind::Enveloping)},
                {contact(1, 1, tip2, Vector2d(-1, 0), kMu)}};
  e.grasp = build(fingers, base, {q1, ik2.q}, e.contacts);
  // J row of the link-1 contact: [ẑ × (v − j1), 0]
  const MatrixXd& J = e.grasp.states[0].jacobian;
  EXPECT_EQ(J.rows(), 4);
  EXPECT_EQ(J.cols(), 2);
  EXPECT_NEAR(J(2, 0), -d.y(), 1e-12);
  EXPECT_NEAR(J(3, 0), d.x(), 1e-12);
  EXPECT_NEAR(J(2, 1), 0.0, 1e-12);
  EXPECT_NEAR(J(3, 1), 0.0, 1e-12);
  return e;
}

// r̈ of a rotation α about p: (α ẑ × (o − p), α), o = (0, 0).
VectorXd rotation_about(Vector2d p, double alpha) { return vec({alpha * p.y(), -alpha * p.x(), alpha}); }

// The centre of Case I's rotations, where the enveloping grasp's finger 1
// has its first joint.
const Vector2d kPivot(-0.005, -0.065);

// f(r̈, w, g) at the vertices the LP tests sweep: a rotation α about kPivot
// for each α, times a weight kW from `steps + 1` directions over a half
// turn, with the gravity g = −w / m_B that goes with it.
template <class F>
void for_each_vertex(std::initializer_list<double> alphas, int steps, const F& f) {
  const double m_b = kW / kG;
  for (double alpha : alphas) {
    const VectorXd acc = rotation_about(kPivot, alpha);
    for (int i = 0; i <= steps; ++i) {
      const VectorXd w = vec({kW * std::cos(i * kPi / steps), kW * std::sin(i * kPi / steps), 0});
      const VectorXd g = -w.head(2) / m_b;
      f(acc, w, g);
    }
  }
}

TEST(Subproblem2, EnvelopingPair) {
  Enveloping e = enveloping();
  const GraspInstance& inst = e.grasp.instance;
  const VectorXd w = vec({0, kW, 0}), g = vec({0, -kG});
  // follows a rotation about its own first joint: q̈_1 = (α, 0), the only one
  for (double alpha : {0.5, -0.5, 2.0}) {
    const VertexResult r = solve_vertex(inst, rotation_about(kPivot, alpha), w, g);
    EXPECT_EQ(r.status, VertexStatus::Optimal);
    EXPECT_NEAR(r.qdd[0], alpha, 1e-9);
    EXPECT_NEAR(r.qdd[1], 0.0, 1e-9);
    // J q̈ = Gᵀ r̈ holds exactly (overdetermined, compatible)
    const VectorXd acc = rotation_about(kPivot, alpha);
    EXPECT_LT((inst.J * r.qdd - inst.G.transpose() * acc).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((inst.G * r.force - inst.object_inertia * acc - w).cwiseAbs().maxCoeff(), 1e-9);
  }
  // cannot follow a translation, nor a rotation about the centre or the corner
  const VectorXd bad[] = {vec({0.5, 0, 0}), vec({0, 0.5, 0}), vec({0.5, -0.5, 0}), rotation_about(Vector2d(0, 0), 0.5),
                          rotation_about(Vector2d(-kWidth / 2, -kHeight / 2), 0.5)};
  for (const VectorXd& acc : bad) {
    const VertexResult r = solve_vertex(inst, acc, w, g);
    EXPECT_EQ(r.status, VertexStatus::KinematicallyIncompatible);
    EXPECT_FALSE(r.feasible());
  }
  // without its enveloping contact the same finger follows anything
  const auto fingers = paper_fingers();
  Grasp tips = build(fingers, planar_pose(0.01, -0.065, 0.0), e.grasp.q, {{e.contacts[0][0]}, e.contacts[1]});
  for (const VectorXd& acc : bad) EXPECT_EQ(solve_vertex(tips.instance, acc, w, g).status, VertexStatus::Optimal);
}

TEST(Subproblem2, WarmAndCutoff) {
  Enveloping e = enveloping();
  const GraspInstance& inst = e.grasp.instance;
  VertexLp lp;
  lp.prepare(inst);
  EXPECT_TRUE(lp.prepared());
  int warm = 0, cold = 0, n = 0;
  for_each_vertex({0.5, -0.5}, 32, [&](const VectorXd& acc, const VectorXd& w, const VectorXd& g) {
    const VertexResult rw = lp.solve(acc, w, g);
    const VertexResult rc = solve_vertex(inst, acc, w, g);
    EXPECT_EQ(rw.status, VertexStatus::Optimal);
    EXPECT_EQ(rc.status, VertexStatus::Optimal);
    EXPECT_NEAR(rw.phi, rc.phi, 1e-9 * rc.phi);
    warm += rw.iterations;
    cold += rc.iterations;
    ++n;
    // cut-off below φ: a lower bound above the cut-off; above φ: the optimum
    const VertexResult below = lp.solve(acc, w, g, 0.9 * rc.phi);
    EXPECT_EQ(below.status, VertexStatus::CutOff);
    EXPECT_TRUE(below.feasible());
    EXPECT_GT(below.phi, 0.9 * rc.phi) << "a cut-off solve's bound is above the cut-off";
    EXPECT_LE(below.phi, rc.phi * (1 + 1e-9)) << "and at most the optimum";
    const VertexResult above = solve_vertex(inst, acc, w, g, {}, 1.01 * rc.phi);
    EXPECT_EQ(above.status, VertexStatus::Optimal);
    EXPECT_NEAR(above.phi, rc.phi, 1e-9 * rc.phi);
    // an incompatible vertex in between does not spoil the next warm solve
    EXPECT_EQ(lp.solve(vec({0.5, 0, 0}), w, g).status, VertexStatus::KinematicallyIncompatible);
  });
  EXPECT_EQ(n, 66);
  EXPECT_LT(warm, cold);
}

TEST(Subproblem2, BadInput) {
  Grasp g = symmetric(-0.08, 0.0025, kMu);
  const VectorXd w = vec({0, kW, 0}), grav = vec({0, -kG});
  EXPECT_INVALID(solve_vertex(g.instance, VectorXd::Zero(2), w, grav), "acceleration");
  EXPECT_INVALID(solve_vertex(g.instance, VectorXd::Zero(6), w, grav), "acceleration");
  EXPECT_INVALID(solve_vertex(g.instance, VectorXd::Zero(3), VectorXd::Zero(2), grav), "wrench");
  EXPECT_INVALID(solve_vertex(g.instance, VectorXd::Zero(3), VectorXd::Zero(6), grav), "wrench");
  EXPECT_INVALID(solve_vertex(g.instance, vec({0, kNaN, 0}), w, grav), "acceleration");
  EXPECT_INVALID(solve_vertex(g.instance, VectorXd::Zero(3), vec({kNaN, 0, 0}), grav), "wrench");
  EXPECT_INVALID(solve_vertex(g.instance, VectorXd::Zero(3), vec({0, std::numeric_limits<double>::infinity(), 0}), grav),
                "wrench");
  EXPECT_INVALID(solve_vertex(g.instance, VectorXd::Zero(3), w, vec({kNaN, 0})), "gravity");
  EXPECT_INVALID(solve_vertex(g.instance, VectorXd::Zero(3), w, VectorXd::Zero(4)), "gravity");
  VertexLp lp;
  EXPECT_INVALID(lp.solve(VectorXd::Zero(3), w, grav), "prepare");
  GraspInstance broken = g.instance;
  broken.J = MatrixXd::Zero(3, 4);
  EXPECT_INVALID(lp.prepare(broken), "J");
  broken = g.instance;
  broken.G = MatrixXd::Zero(3, 5);
  EXPECT_INVALID(lp.prepare(broken), "G");
}

// The LP built from per-finger blocks (the search's path) is the LP built
// from the assembled instance: the same φ and τ at every vertex, the same
// status; value-only solves give the same φ; one VertexLp reused for grasps
// of other shapes (storage kept from the last prepare) gives what a fresh one
// does. The blocks themselves: J⁺ J = I and the residual I − J J⁺ annihilates J.
TEST(Subproblem2, BlocksPath) {
  Enveloping e = enveloping();
  Grasp tips = symmetric(-0.08, 0.0025, kMu);
  VertexLp reused;
  for (const Grasp* grasp : {&e.grasp, &tips, &e.grasp}) {
    std::vector<FingerLpBlocks> blocks;
    for (const FingerState& f : grasp->states)
      blocks.push_back(finger_lp_blocks(Space::Planar, f, grasp->instance.object_origin, ConeModel{}));
    for (size_t i = 0; i < blocks.size(); ++i) {
      const FingerLpBlocks& b = blocks[i];
      const FingerState& f = grasp->states[i];
      EXPECT_EQ((MatrixXd(b[FingerLpBlocks::Jacobian]) - f.jacobian).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_EQ((MatrixXd(b[FingerLpBlocks::Inertia]) - f.inertia).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_TRUE(b.determined());  // fingertip-only and enveloping planar fingers off a singularity
      const MatrixXd JpJ = MatrixXd(b[FingerLpBlocks::PseudoInverse]) * f.jacobian;
      EXPECT_LT((JpJ - MatrixXd::Identity(b.joints(), b.joints())).cwiseAbs().maxCoeff(), 1e-10);
      if (b.rows() > b.joints()) {
        EXPECT_LT((MatrixXd(b[FingerLpBlocks::Residual]) * f.jacobian).cwiseAbs().maxCoeff(), 1e-10);
      } else {
        EXPECT_EQ(b[FingerLpBlocks::Residual].size(), 0);
      }
      const MatrixXd GE = MatrixXd(b[FingerLpBlocks::GraspGenerators]);
      const MatrixXd G_i = MatrixXd(b[FingerLpBlocks::GraspTranspose]).transpose();
      EXPECT_LT((GE - G_i * MatrixXd(b[FingerLpBlocks::Generators])).cwiseAbs().maxCoeff(), 1e-15);
    }
    std::vector<const FingerLpBlocks*> pointers;
    for (const auto& b : blocks) pointers.push_back(&b);
    reused.prepare(Space::Planar, pointers, grasp->instance.object_inertia);
    VertexLp from_instance;
    from_instance.prepare(grasp->instance);
    for_each_vertex({0.5, -0.5, 3.0}, 8, [&](const VectorXd& acc, const VectorXd& w, const VectorXd& g) {
      const VertexResult a = reused.solve(acc, w, g);
      const VertexResult b = from_instance.solve(acc, w, g);
      const VertexResult v = solve_vertex(grasp->instance, acc, w, g, {}, lp::kInfinity);
      EXPECT_EQ(a.status, b.status) << "from blocks vs from the instance";
      EXPECT_EQ(a.status, v.status) << "from blocks vs solve_vertex";
      if (a.status != VertexStatus::Optimal) return;
      EXPECT_NEAR(a.phi, b.phi, 1e-12 * (1 + b.phi));
      EXPECT_LT((a.tau - b.tau).cwiseAbs().maxCoeff(), 1e-12 * (1 + b.tau.cwiseAbs().maxCoeff()));
      EXPECT_LT((a.force - b.force).cwiseAbs().maxCoeff(), 1e-12 * (1 + b.force.cwiseAbs().maxCoeff()));
      const VertexResult value = reused.solve(acc, w, g, lp::kInfinity, VertexOutput::ValueOnly);
      EXPECT_EQ(value.status, VertexStatus::Optimal);
      EXPECT_NEAR(value.phi, a.phi, 1e-12 * (1 + a.phi));  // re-solved warm: equal up to rounding
      EXPECT_EQ(value.tau.size(), 0);
      EXPECT_EQ(value.force.size(), 0);
      EXPECT_EQ(value.qdd.size(), 0);
    });
  }
  // blocks of another space are refused
  Grasp g = symmetric(-0.08, 0.0025, kMu);
  const FingerLpBlocks planar = finger_lp_blocks(Space::Planar, g.states[0], Vector3d::Zero(), ConeModel{});
  VertexLp lp;
  EXPECT_INVALID(lp.prepare(Space::Spatial, {&planar}, MatrixXd::Identity(6, 6)), "fingers[0]");
}

// complete() after a value-only solve forms exactly what a Full solve forms
// (two LPs with the same history, bit for bit), and refuses after a solve
// that was not optimal.
TEST(Subproblem2, Complete) {
  const double m_b = kW / kG;
  Enveloping e = enveloping();
  Grasp tips = symmetric(-0.08, 0.0025, kMu);
  for (const Grasp* grasp : {&e.grasp, &tips}) {
    VertexLp full, later;
    full.prepare(grasp->instance);
    later.prepare(grasp->instance);
    for_each_vertex({0.5, -0.5}, 16, [&](const VectorXd& acc, const VectorXd& w, const VectorXd& g) {
      const VertexResult a = full.solve(acc, w, g);
      VertexResult b = later.solve(acc, w, g, lp::kInfinity, VertexOutput::ValueOnly);
      EXPECT_EQ(a.status, b.status) << "Full vs ValueOnly";
      EXPECT_EQ(a.phi, b.phi) << "Full vs ValueOnly";
      if (a.status != VertexStatus::Optimal) return;
      EXPECT_EQ(b.tau.size(), 0);
      later.complete(b);
      EXPECT_TRUE(a.tau == b.tau) << "τ of a Full solve vs completed";
      EXPECT_TRUE(a.force == b.force) << "f of a Full solve vs completed";
      EXPECT_TRUE(a.qdd == b.qdd) << "q̈ of a Full solve vs completed";
    });
    // A cut-off solve has no solution to complete.
    const VectorXd acc = rotation_about(kPivot, 0.5);
    const VectorXd w = vec({0, -kW, 0});
    VertexResult cut = later.solve(acc, w, -w.head(2) / m_b, 0.0);
    EXPECT_EQ(cut.status, VertexStatus::CutOff);
    bool refused = false;
    try {
      later.complete(cut);
    } catch (const std::logic_error&) {
      refused = true;
    }
    EXPECT_TRUE(refused) << "complete() after a cut-off solve should throw std::logic_error";
  }
}

}  // namespace

