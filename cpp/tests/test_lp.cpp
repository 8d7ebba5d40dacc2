// Tests of the dense simplex (lp::solve) on hand-made LPs with known answers.
#include "graspopt/lp.hpp"

#include "gtest_support.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

// Count heap allocations (Eigen allocates with malloc), to check that a warm
// solve does not allocate in its pivot loop. glibc only, and not under a
// sanitizer (which interposes malloc itself).
static std::atomic<long> g_allocations{0};
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define GRASPOPT_COUNT_MALLOC 1
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
#endif

using graspopt::lp::kInfinity;
using graspopt::lp::Options;
using graspopt::lp::Problem;
using graspopt::lp::Solution;
using graspopt::lp::Status;
using graspopt::lp::Workspace;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

Problem make(const VectorXd& c, const MatrixXd& A_eq, const VectorXd& b_eq, const MatrixXd& A_ub,
             const VectorXd& b_ub, const VectorXd& lower, const VectorXd& upper) {
  Problem p;
  p.c = c;
  p.A_eq = A_eq;
  p.b_eq = b_eq;
  p.A_ub = A_ub;
  p.b_ub = b_ub;
  p.lower = lower;
  p.upper = upper;
  return p;
}

VectorXd vec(std::initializer_list<double> v) {
  VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double a : v) out[i++] = a;
  return out;
}

MatrixXd none(int n) { return MatrixXd(0, n); }

// Max violation of the constraints by x (absolute).
double violation(const Problem& p, const VectorXd& x) {
  double v = 0.0;
  if (p.A_eq.rows() > 0) v = std::max(v, (p.A_eq * x - p.b_eq).cwiseAbs().maxCoeff());
  if (p.A_ub.rows() > 0) v = std::max(v, (p.A_ub * x - p.b_ub).maxCoeff());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    v = std::max(v, p.lower[j] - x[j]);
    v = std::max(v, x[j] - p.upper[j]);
  }
  return v;
}

void expect_optimal(const Problem& p, double objective, double tol = 1e-9) {
  const Solution s = graspopt::lp::solve(p);
  EXPECT_EQ(s.status, Status::Optimal);
  EXPECT_NEAR(s.objective, objective, tol * std::max(1.0, std::abs(objective)));
  EXPECT_EQ(s.x.size(), p.variables());
  if (s.x.size() == p.variables()) EXPECT_LE(violation(p, s.x), 1e-9);
}

// A Subproblem-2-shaped LP: variables (q free 4, lambda >= 0 6, phi >= 0),
// min phi  s.t.  J q = a (3 rows), G lambda = w (6 rows),
// +-(M q + H lambda) - phi <= -+g (8 rows).
Problem subproblem2_like(std::mt19937& rng) {
  std::normal_distribution<double> N01(0.0, 1.0);
  const int nq = 4, nl = 6, n = nq + nl + 1;
  Problem p;
  p.c = VectorXd::Zero(n);
  p.c[n - 1] = 1.0;
  p.lower = VectorXd::Zero(n);
  p.upper = VectorXd::Constant(n, kInfinity);
  p.lower.head(nq).setConstant(-kInfinity);
  p.A_eq = MatrixXd::Zero(9, n);
  p.b_eq = VectorXd::Zero(9);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < nq; ++j) p.A_eq(i, j) = N01(rng);
  for (int i = 3; i < 9; ++i)
    for (int j = 0; j < nl; ++j) p.A_eq(i, nq + j) = N01(rng);
  p.A_ub = MatrixXd::Zero(8, n);
  p.b_ub = VectorXd::Zero(8);
  for (int i = 0; i < 4; ++i) {
    VectorXd row = VectorXd::Zero(n);
    for (int j = 0; j < nq + nl; ++j) row[j] = N01(rng);
    p.A_ub.row(2 * i) = row.transpose();
    p.A_ub.row(2 * i + 1) = -row.transpose();
    p.A_ub(2 * i, n - 1) = -1.0;
    p.A_ub(2 * i + 1, n - 1) = -1.0;
  }
  return p;
}

void set_rhs(Problem& p, std::mt19937& rng) {
  std::normal_distribution<double> N01(0.0, 1.0);
  const int nq = 4, nl = 6;
  VectorXd lam(nl);
  for (int j = 0; j < nl; ++j) lam[j] = std::abs(N01(rng));
  for (int i = 0; i < 3; ++i) p.b_eq[i] = N01(rng);
  p.b_eq.tail(6) = p.A_eq.block(3, nq, 6, nl) * lam;
  for (int i = 0; i < 4; ++i) {
    const double g = N01(rng);
    p.b_ub[2 * i] = -g;
    p.b_ub[2 * i + 1] = g;
  }
}

TEST(Lp, Textbook) {
  // max 3x1 + 5x2 s.t. x1 <= 4, 2x2 <= 12, 3x1 + 2x2 <= 18 (Hillier-Lieberman): 36 at (2, 6).
  MatrixXd A(3, 2);
  A << 1, 0, 0, 2, 3, 2;
  const Problem p = make(vec({-3, -5}), none(2), VectorXd(0), A, vec({4, 12, 18}), VectorXd::Zero(2),
                         VectorXd::Constant(2, kInfinity));
  expect_optimal(p, -36.0);
  const Solution s = graspopt::lp::solve(p);
  EXPECT_NEAR(s.x[0], 2.0, 1e-12);
  EXPECT_NEAR(s.x[1], 6.0, 1e-12);
  // The same LP with equality rows through slack variables.
  MatrixXd E(3, 5);
  E << 1, 0, 1, 0, 0, 0, 2, 0, 1, 0, 3, 2, 0, 0, 1;
  expect_optimal(make(vec({-3, -5, 0, 0, 0}), E, vec({4, 12, 18}), none(5), VectorXd(0), VectorXd::Zero(5),
                      VectorXd::Constant(5, kInfinity)),
                 -36.0);
}

TEST(Lp, Cycling) {
  // Beale (1955): Dantzig's rule with the lowest-index tie break cycles.
  MatrixXd A(3, 4);
  A << 0.25, -60, -1.0 / 25, 9, 0.5, -90, -1.0 / 50, 3, 0, 0, 1, 0;
  const Problem p = make(vec({-0.75, 150, -1.0 / 50, 6}), none(4), VectorXd(0), A, vec({0, 0, 1}),
                         VectorXd::Zero(4), VectorXd::Constant(4, kInfinity));
  expect_optimal(p, -0.05);
  const Solution s = graspopt::lp::solve(p);
  EXPECT_NEAR(s.x[0], 0.04, 1e-12);
  EXPECT_NEAR(s.x[2], 1.0, 1e-12);
  // Chvatal's (Linear Programming, 1983, p. 31) cycling example: max 10x1 - 57x2 - 9x3 - 24x4.
  MatrixXd B(3, 4);
  B << 0.5, -5.5, -2.5, 9, 0.5, -1.5, -0.5, 1, 1, 0, 0, 0;
  expect_optimal(make(vec({-10, 57, 9, 24}), none(4), VectorXd(0), B, vec({0, 0, 1}), VectorXd::Zero(4),
                      VectorXd::Constant(4, kInfinity)),
                 -1.0);
  // A highly degenerate LP: many constraints through the optimal vertex 0.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> small(-3, 3);
  for (int trial = 0; trial < 50; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const int n = 8, m = 20;
    MatrixXd D(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) D(i, j) = small(rng);
    VectorXd c(n);
    for (int j = 0; j < n; ++j) c[j] = small(rng);
    // Add x_j <= 1 rows so the LP is bounded; rhs 0 for the degenerate rows.
    MatrixXd A2(m + n, n);
    A2 << D, MatrixXd::Identity(n, n);
    VectorXd b2(m + n);
    b2 << VectorXd::Zero(m), VectorXd::Ones(n);
    const Problem q = make(c, none(n), VectorXd(0), A2, b2, VectorXd::Zero(n), VectorXd::Constant(n, kInfinity));
    const Solution s2 = graspopt::lp::solve(q);
    EXPECT_EQ(s2.status, Status::Optimal);
    if (s2.status == Status::Optimal) EXPECT_LE(violation(q, s2.x), 1e-9);
    EXPECT_LE(s2.objective, 1e-12);  // x = 0 is feasible
  }
}

TEST(Lp, Redundant) {
  // x1 + x2 + x3 = 1, twice and three times; min -x1 - 2 x2 with x1 - x2 <= 0.5: x2 = 1, -2.
  MatrixXd E(3, 3);
  E << 1, 1, 1, 2, 2, 2, 3, 3, 3;
  MatrixXd U(1, 3);
  U << 1, -1, 0;
  const Problem p = make(vec({-1, -2, 0}), E, vec({1, 2, 3}), U, vec({0.5}), VectorXd::Zero(3),
                         VectorXd::Constant(3, kInfinity));
  expect_optimal(p, -2.0);
  // A duplicate equality row, and a linear combination of two rows.
  MatrixXd F(4, 4);
  F << 1, 2, 0, 1, 0, 1, 1, 1, 1, 2, 0, 1, 1, 3, 1, 2;
  const Problem q = make(vec({1, 1, 1, 1}), F, vec({4, 3, 4, 7}), none(4), VectorXd(0), VectorXd::Zero(4),
                         VectorXd::Constant(4, kInfinity));
  // sum x = 7 - 2 x2 - x4 on the equality set; 2 x2 + x4 <= 4 (x1 >= 0): min 3 at x = (0, 2, 1, 0).
  const Solution s = graspopt::lp::solve(q);
  EXPECT_EQ(s.status, Status::Optimal);
  if (s.status == Status::Optimal) EXPECT_LE(violation(q, s.x), 1e-9);
  EXPECT_NEAR(s.objective, 3.0, 1e-9);
  // Inconsistent redundant rows: infeasible.
  MatrixXd G(2, 2);
  G << 1, 1, 2, 2;
  EXPECT_EQ(graspopt::lp::solve(make(vec({1, 1}), G, vec({1, 3}), none(2), VectorXd(0), VectorXd::Zero(2),
                                 VectorXd::Constant(2, kInfinity)))
            .status, Status::Infeasible);
  // Inconsistent by 1e-6 (far above the tolerances): infeasible; by 1e-13: feasible.
  EXPECT_EQ(graspopt::lp::solve(make(vec({1, 1}), G, vec({1, 2 + 1e-6}), none(2), VectorXd(0),
                                 VectorXd::Constant(2, -kInfinity), VectorXd::Constant(2, kInfinity)))
            .status, Status::Infeasible);
  EXPECT_EQ(graspopt::lp::solve(make(vec({1, 0}), G, vec({1, 2 + 1e-13}), none(2), VectorXd(0), VectorXd::Zero(2),
                                 VectorXd::Constant(2, kInfinity)))
            .status, Status::Optimal);
  // A zero equality row with zero rhs is harmless; with non-zero rhs infeasible.
  MatrixXd Z = MatrixXd::Zero(2, 2);
  Z(0, 0) = 1;
  expect_optimal(make(vec({1, 1}), Z, vec({2, 0}), none(2), VectorXd(0), VectorXd::Zero(2),
                      VectorXd::Constant(2, kInfinity)),
                 2.0);
  EXPECT_EQ(graspopt::lp::solve(make(vec({1, 1}), Z, vec({2, 1}), none(2), VectorXd(0), VectorXd::Zero(2),
                                 VectorXd::Constant(2, kInfinity)))
            .status, Status::Infeasible);
}

TEST(Lp, InfeasibleUnbounded) {
  MatrixXd A(1, 2);
  A << 1, 1;
  EXPECT_EQ(graspopt::lp::solve(make(vec({1, 1}), none(2), VectorXd(0), A, vec({-1}), VectorXd::Zero(2),
                                 VectorXd::Constant(2, kInfinity)))
            .status, Status::Infeasible);
  // x1 + x2 >= 3 and x1 + x2 <= 2.
  MatrixXd B(2, 2);
  B << -1, -1, 1, 1;
  EXPECT_EQ(graspopt::lp::solve(make(vec({0, 0}), none(2), VectorXd(0), B, vec({-3, 2}),
                                 VectorXd::Constant(2, -kInfinity), VectorXd::Constant(2, kInfinity)))
            .status, Status::Infeasible);
  // lower > upper.
  EXPECT_EQ(graspopt::lp::solve(make(vec({1}), none(1), VectorXd(0), none(1), VectorXd(0), vec({1}), vec({0})))
            .status, Status::Infeasible);
  // Unbounded: min -x1, x1 - x2 <= 1.
  MatrixXd C(1, 2);
  C << 1, -1;
  const Solution u = graspopt::lp::solve(make(vec({-1, 0}), none(2), VectorXd(0), C, vec({1}), VectorXd::Zero(2),
                                              VectorXd::Constant(2, kInfinity)));
  EXPECT_EQ(u.status, Status::Unbounded);
  // Unbounded through a free variable with no rows.
  EXPECT_EQ(graspopt::lp::solve(make(vec({1}), none(1), VectorXd(0), none(1), VectorXd(0), vec({-kInfinity}),
                                 vec({kInfinity})))
            .status, Status::Unbounded);
  // No rows, bounded: the bounds decide.
  expect_optimal(make(vec({1, -2, 0}), none(3), VectorXd(0), none(3), VectorXd(0), vec({-1, 0, -kInfinity}),
                      vec({1, 3, kInfinity})),
                 -7.0);
}

TEST(Lp, FreeAndBoxed) {
  // min t s.t. t >= x - 3, t >= 3 - x, x + y = 5, y in [-1, 1]; x, t free: x in [4, 6], t = 1.
  MatrixXd U(2, 3);
  U << 1, 0, -1, -1, 0, -1;
  MatrixXd E(1, 3);
  E << 1, 1, 0;
  const Problem p = make(vec({0, 0, 1}), E, vec({5}), U, vec({3, -3}), vec({-kInfinity, -1, -kInfinity}),
                         vec({kInfinity, 1, kInfinity}));
  expect_optimal(p, 1.0);
  // Boxed: max x1 + x2 + x3, x in [-1, 1]^3, x1 + x2 <= 1.5, x2 - x3 >= -0.5.
  MatrixXd B(2, 3);
  B << 1, 1, 0, -1, 0, 1;
  expect_optimal(make(vec({-1, -1, -1}), none(3), VectorXd(0), B, vec({1.5, 0.5}), VectorXd::Constant(3, -1),
                      VectorXd::Constant(3, 1)),
                 -2.5);
  // Fixed variables and one-sided bounds from above.
  MatrixXd E2(1, 3);
  E2 << 1, 1, 1;
  expect_optimal(make(vec({1, 2, -1}), E2, vec({0}), none(3), VectorXd(0), vec({2, -kInfinity, -5}),
                      vec({2, 4, 1})),
                 // x1 = 2, x3 <= 1: x2 = -2 - x3; cost 2 + 2(-2 - x3) - x3 = -2 - 3 x3 -> x3 = 1: -5.
                 -5.0);
}

TEST(Lp, Scaling) {
  // The textbook LP with rows scaled by 1e-6 and 1e6.
  MatrixXd A(3, 2);
  A << 1e-6, 0, 0, 2e6, 3e-6, 2e-6;
  const Problem p = make(vec({-3, -5}), none(2), VectorXd(0), A, vec({4e-6, 12e6, 18e-6}), VectorXd::Zero(2),
                         VectorXd::Constant(2, kInfinity));
  const Solution s = graspopt::lp::solve(p);
  EXPECT_EQ(s.status, Status::Optimal);
  EXPECT_NEAR(s.objective, -36.0, 1e-9);
  if (s.x.size() == 2) {
    EXPECT_NEAR(s.x[0], 2.0, 1e-9);
    EXPECT_NEAR(s.x[1], 6.0, 1e-9);
  }
  // Scaled equality rows: 1e-6 (x1 + x2) = 1e-6, 1e6 (x1 - x2) = 0.
  MatrixXd E(2, 2);
  E << 1e-6, 1e-6, 1e6, -1e6;
  const Solution t = graspopt::lp::solve(make(vec({1, 2}), E, vec({1e-6, 0}), none(2), VectorXd(0),
                                              VectorXd::Zero(2), VectorXd::Constant(2, kInfinity)));
  EXPECT_EQ(t.status, Status::Optimal);
  EXPECT_NEAR(t.objective, 1.5, 1e-9);
  // Infeasible only by a 1e-6-scaled row: x1 + x2 <= 1 (scaled 1e-6) and x1 + x2 >= 1.001.
  MatrixXd F(2, 2);
  F << 1e-6, 1e-6, -1e6, -1e6;
  EXPECT_EQ(graspopt::lp::solve(make(vec({0, 0}), none(2), VectorXd(0), F, vec({1e-6, -1.001e6}), VectorXd::Zero(2),
                                 VectorXd::Constant(2, kInfinity)))
            .status, Status::Infeasible);
}

TEST(Lp, WarmStart) {
  std::mt19937 rng(11);
  int cold_total = 0, warm_total = 0, warm_count = 0;
  for (int matrix = 0; matrix < 20; ++matrix) {
    Problem p = subproblem2_like(rng);
    Workspace ws;
    for (int k = 0; k < 30; ++k) {
      set_rhs(p, rng);
      const Solution cold = graspopt::lp::solve(p);
      const Solution warm = graspopt::lp::solve(p, ws);
      EXPECT_EQ(cold.status, warm.status);
      if (cold.status == Status::Optimal && warm.status == Status::Optimal) {
        EXPECT_NEAR(warm.objective, cold.objective, 1e-9 * std::max(1.0, std::abs(cold.objective)));
        EXPECT_LE(violation(p, warm.x), 1e-9);
      }
      EXPECT_EQ(warm.warm_started, (k > 0));
      cold_total += cold.iterations;
      if (k > 0) {
        warm_total += warm.iterations;
        ++warm_count;
      }
    }
    EXPECT_FALSE(ws.basis().empty());
    EXPECT_EQ(ws.basis().rows, 17);
    EXPECT_EQ(ws.basis().columns, 11 + 17);
  }
  std::printf("warm start: %.2f pivots per cold solve, %.2f per warm solve\n", cold_total / 600.0,
              warm_total / double(warm_count));
  EXPECT_LT(warm_total, cold_total / 2);

  // A warm solve of an unchanged problem takes no pivot; clear() makes it cold.
  Problem p = subproblem2_like(rng);
  set_rhs(p, rng);
  Workspace ws;
  const Solution first = graspopt::lp::solve(p, ws);
  const Solution again = graspopt::lp::solve(p, ws);
  EXPECT_TRUE(again.warm_started);
  EXPECT_EQ(again.iterations, 0) << "pivots in a warm solve of an unchanged problem";
  EXPECT_NEAR(again.objective, first.objective, 1e-12);
  ws.clear();
  EXPECT_TRUE(ws.basis().empty());
  const Solution cleared = graspopt::lp::solve(p, ws);
  EXPECT_FALSE(cleared.warm_started);
  EXPECT_EQ(cleared.iterations, first.iterations) << "a cleared workspace solves as the first cold solve did";
  Options no_warm;
  no_warm.warm_start = false;
  EXPECT_FALSE(graspopt::lp::solve(p, ws, no_warm).warm_started);

  // A warm solve after the matrix changed (caller broke the contract) is still right.
  for (int trial = 0; trial < 50; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Problem a = subproblem2_like(rng);
    set_rhs(a, rng);
    Problem b = subproblem2_like(rng);
    set_rhs(b, rng);
    Workspace w;
    graspopt::lp::solve(a, w);
    const Solution warm = graspopt::lp::solve(b, w);
    const Solution cold = graspopt::lp::solve(b);
    EXPECT_TRUE(warm.warm_started);
    EXPECT_EQ(warm.status, cold.status);
    if (warm.status == Status::Optimal && cold.status == Status::Optimal)
      EXPECT_NEAR(warm.objective, cold.objective, 1e-9 * std::max(1.0, std::abs(cold.objective)));
  }
  // The stored basis is singular for the new matrix: columns that were basic become zero.
  {
    Problem a = subproblem2_like(rng);
    set_rhs(a, rng);
    Workspace w;
    graspopt::lp::solve(a, w);
    Problem b = a;
    b.A_eq.block(0, 0, 3, 4).setZero();
    b.A_ub.leftCols(4).setZero();
    b.b_eq.head(3).setZero();
    const Solution warm = graspopt::lp::solve(b, w);
    const Solution cold = graspopt::lp::solve(b);
    EXPECT_EQ(warm.status, Status::Optimal);
    EXPECT_EQ(cold.status, Status::Optimal);
    EXPECT_NEAR(warm.objective, cold.objective, 1e-9 * std::max(1.0, std::abs(cold.objective)));
  }
  // Different shape: cold start.
  {
    Workspace w;
    Problem a = subproblem2_like(rng);
    set_rhs(a, rng);
    graspopt::lp::solve(a, w);
    MatrixXd A(3, 2);
    A << 1, 0, 0, 2, 3, 2;
    const Solution s = graspopt::lp::solve(make(vec({-3, -5}), none(2), VectorXd(0), A, vec({4, 12, 18}),
                                                VectorXd::Zero(2), VectorXd::Constant(2, kInfinity)),
                                           w);
    EXPECT_FALSE(s.warm_started);
    EXPECT_NEAR(s.objective, -36.0, 1e-9);
  }
  // Warm start after a change of the bounds and of the costs.
  {
    Problem a = subproblem2_like(rng);
    set_rhs(a, rng);
    Workspace w;
    graspopt::lp::solve(a, w);
    Problem b = a;
    b.upper.segment(4, 6).setConstant(0.5);
    b.c.head(4) = vec({0.1, -0.1, 0.2, 0.0});
    b.lower.head(4).setConstant(-3.0);
    b.upper.head(4).setConstant(3.0);
    const Solution warm = graspopt::lp::solve(b, w);
    const Solution cold = graspopt::lp::solve(b);
    EXPECT_TRUE(warm.warm_started);
    EXPECT_EQ(warm.status, cold.status);
    if (warm.status == Status::Optimal && cold.status == Status::Optimal)
      EXPECT_NEAR(warm.objective, cold.objective, 1e-9 * std::max(1.0, std::abs(cold.objective)));
  }
}

TEST(Lp, Cutoff) {
  std::mt19937 rng(5);
  int early = 0;
  for (int matrix = 0; matrix < 10; ++matrix) {
    Problem p = subproblem2_like(rng);
    Workspace ws, ws_cut;
    for (int k = 0; k < 20; ++k) {
      set_rhs(p, rng);
      const Solution exact = graspopt::lp::solve(p, ws);
      if (exact.status != Status::Optimal) continue;
      Options below;
      below.cutoff = 0.5 * exact.objective;
      const Solution cut = graspopt::lp::solve(p, ws_cut, below);
      EXPECT_EQ(cut.status, Status::CutOff);
      EXPECT_GT(cut.objective, below.cutoff);
      EXPECT_LE(cut.objective, exact.objective + 1e-9);
      if (cut.iterations < exact.iterations) ++early;
      Options above;
      above.cutoff = exact.objective + 1e-6;
      const Solution opt = graspopt::lp::solve(p, above);
      EXPECT_EQ(opt.status, Status::Optimal);
      EXPECT_NEAR(opt.objective, exact.objective, 1e-9);
      Options at;
      at.cutoff = exact.objective;
      EXPECT_EQ(graspopt::lp::solve(p, at).status, Status::Optimal);
    }
  }
  EXPECT_GT(early, 0);
}

TEST(Lp, DeterminismAndLimits) {
  std::mt19937 rng(3);
  Problem p = subproblem2_like(rng);
  set_rhs(p, rng);
  const Solution a = graspopt::lp::solve(p);
  const Solution b = graspopt::lp::solve(p);
  EXPECT_EQ(a.iterations, b.iterations);
  ASSERT_EQ(a.x.size(), b.x.size());
  EXPECT_TRUE(a.x == b.x) << "two solves of one LP differ in x:\n" << a.x.transpose() << "\nvs\n" << b.x.transpose();
  EXPECT_EQ(a.objective, b.objective);
  Options one;
  one.max_iterations = 1;
  EXPECT_EQ(graspopt::lp::solve(p, one).status, Status::IterationLimit);
  // No allocation in a warm solve of the same matrix, except the returned x.
  Workspace ws;
  graspopt::lp::solve(p, ws);
  set_rhs(p, rng);
  const long before = g_allocations.load();
  const Solution w = graspopt::lp::solve(p, ws);
  const long allocations = g_allocations.load() - before;
  EXPECT_TRUE(w.warm_started);
#ifdef GRASPOPT_COUNT_MALLOC
  EXPECT_EQ(allocations, 1);  // the returned x
#endif
  std::printf("allocations in a warm solve: %ld\n", allocations);
  EXPECT_EQ(std::string(graspopt::lp::to_string(Status::Optimal)), "optimal");
  EXPECT_EQ(std::string(graspopt::lp::to_string(Status::Infeasible)), "infeasible");
  EXPECT_EQ(std::string(graspopt::lp::to_string(Status::Unbounded)), "unbounded");
  EXPECT_EQ(std::string(graspopt::lp::to_string(Status::CutOff)), "cutoff");
  EXPECT_EQ(std::string(graspopt::lp::to_string(Status::IterationLimit)), "iteration_limit");
  // Workspaces move.
  Workspace moved = std::move(ws);
  EXPECT_FALSE(moved.basis().empty());
  EXPECT_TRUE(graspopt::lp::solve(p, moved).warm_started);
}

TEST(Lp, BadInput) {
  MatrixXd A(3, 2);
  A << 1, 0, 0, 2, 3, 2;
  const Problem good = make(vec({-3, -5}), MatrixXd(0, 2), VectorXd(0), A, vec({4, 12, 18}), VectorXd::Zero(2),
                            VectorXd::Constant(2, kInfinity));
  Problem p = good;
  p.b_ub = vec({4, 12});
  EXPECT_INVALID(graspopt::lp::solve(p), "lp::Problem.b_ub");
  p = good;
  p.A_eq = MatrixXd::Ones(2, 3);
  p.b_eq = vec({1, 1});
  EXPECT_INVALID(graspopt::lp::solve(p), "lp::Problem.A_eq");
  p = good;
  p.A_eq = MatrixXd::Ones(2, 2);
  p.b_eq = vec({1, 1, 1});
  EXPECT_INVALID(graspopt::lp::solve(p), "lp::Problem.b_eq: expected 2 components, got 3");
  p = good;
  p.lower = VectorXd::Zero(3);
  EXPECT_INVALID(graspopt::lp::solve(p), "lp::Problem.lower");
  p = good;
  p.upper = VectorXd::Zero(1);
  EXPECT_INVALID(graspopt::lp::solve(p), "lp::Problem.upper");
  p = good;
  p.c[1] = std::nan("");
  EXPECT_INVALID(graspopt::lp::solve(p), "lp::Problem.c");
  p = good;
  p.A_ub(1, 1) = kInfinity;
  EXPECT_INVALID(graspopt::lp::solve(p), "lp::Problem.A_ub");
  p = good;
  p.b_ub[0] = std::nan("");
  EXPECT_INVALID(graspopt::lp::solve(p), "lp::Problem.b_ub");
  p = good;
  p.lower[0] = std::nan("");
  EXPECT_INVALID(graspopt::lp::solve(p), "lp::Problem.lower");
  p = good;
  p.upper[0] = -kInfinity;
  EXPECT_INVALID(graspopt::lp::solve(p), "lp::Problem.upper");
  // A 0x0 matrix means "no rows".
  p = good;
  p.A_eq = MatrixXd();
  p.b_eq = VectorXd();
  EXPECT_EQ(graspopt::lp::solve(p).status, Status::Optimal);
}

}  // namespace

