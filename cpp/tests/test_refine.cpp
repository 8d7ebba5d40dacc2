// Continuous refinement (issue 16): the LP's duals, the vertex gradients
// against central differences of the values, and the refined grasp against
// independent evaluations.
#include <graspopt/lp.hpp>
#include <graspopt/refine.hpp>
#include <graspopt/scenario_file.hpp>
#include <graspopt/search.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

using namespace graspopt;

namespace {

const std::string kExamples = GRASPOPT_EXAMPLES_DIR;

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

Scenario paper_case(int n) { return load_scenario(kExamples + "/paper-case" + std::to_string(n) + ".toml").scenario; }

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The search's optimum of a paper case, solved once per test binary.
const SearchResult& optimum_of(int n) {
  static SearchResult r1 = solve(paper_case(1)), r2 = solve(paper_case(2));
  return n == 1 ? r1 : r2;
}

}  // namespace

// The duals are ∂objective/∂b and −y_i x_j is ∂objective/∂A_ij: checked
// on a small LP against differences of re-solved optima.
TEST(Refine, LpDualsAreTheOptimumsSensitivities) {
  lp::Problem p;
  p.c = Eigen::Vector3d(1.0, 2.0, 0.5);
  p.A_eq = (Eigen::MatrixXd(1, 3) << 1.0, 1.0, 1.0).finished();
  p.b_eq = Eigen::VectorXd::Constant(1, 2.0);
  p.A_ub = (Eigen::MatrixXd(2, 3) << 1.0, -1.0, 0.0, 0.0, 1.0, 3.0).finished();
  p.b_ub = Eigen::Vector2d(0.5, 2.5);
  p.lower = Eigen::Vector3d::Zero();
  p.upper = Eigen::Vector3d::Constant(lp::kInfinity);
  lp::Options o;
  o.duals = true;
  const lp::Solution s = lp::solve(p, o);
  ASSERT_EQ(s.status, lp::Status::Optimal);
  ASSERT_EQ(s.duals.size(), 3);
  const double h = 1e-6;
  auto objective = [&](const lp::Problem& q) { return lp::solve(q).objective; };
  for (int i = 0; i < 3; ++i) {
    lp::Problem plus = p, minus = p;
    (i < 1 ? plus.b_eq[i] : plus.b_ub[i - 1]) += h;
    (i < 1 ? minus.b_eq[i] : minus.b_ub[i - 1]) -= h;
    EXPECT_NEAR(s.duals[i], (objective(plus) - objective(minus)) / (2 * h), 1e-6) << "row " << i;
    for (int j = 0; j < 3; ++j) {
      lp::Problem ap = p, am = p;
      (i < 1 ? ap.A_eq(i, j) : ap.A_ub(i - 1, j)) += h;
      (i < 1 ? am.A_eq(i, j) : am.A_ub(i - 1, j)) -= h;
      EXPECT_NEAR(-s.duals[i] * s.x[j], (objective(ap) - objective(am)) / (2 * h), 1e-6) << i << "," << j;
    }
  }
}

// dV_v/dθ from the duals against central differences of V_v (each a full
// step 1 and LP sweep), at random feasible points around each paper case's
// optimum. A vertex whose V has a kink within the difference (second
// difference large) is skipped; most vertices must be checked.
TEST(Refine, VertexGradientsMatchCentralDifferences) {
  std::mt19937 rng(16);
  for (int n : {1, 2}) {
    const Scenario s = paper_case(n);
    const SearchResult& r = optimum_of(n);
    ASSERT_EQ(r.status, SearchStatus::Optimal);
    RefineProblem problem(s, r.optimum);
    // Hold what cannot move at all (Case I's base), as refine() does.
    const RefineValue at_start = problem.value(problem.start(), true);
    for (auto k = at_start.pinned.rbegin(); k != at_start.pinned.rend(); ++k) problem.fix(*k);
    ASSERT_TRUE(problem.value(problem.start(), true).feasible) << "case " << n;
    const int K = problem.parameters();
    int points = 0, checked = 0, total = 0;
    for (int trial = 0; trial < 20 && points < 3; ++trial) {
      Eigen::VectorXd theta = problem.start();
      std::uniform_real_distribution<double> u(-1e-3, 1e-3);  // within a millimetre: mostly the same structure
      for (int k = 0; k < K; ++k)
        theta[k] = std::clamp(theta[k] + u(rng), problem.lower()[k], problem.upper()[k]);
      const RefineValue v = problem.value(theta, true);
      if (!v.feasible) continue;
      ++points;
      const double h = 1e-5;
      for (int k = 0; k < K; ++k) {
        Eigen::VectorXd tp = theta, tm = theta;
        tp[k] += h;
        tm[k] -= h;
        const RefineValue vp = problem.value(tp, false), vm = problem.value(tm, false);
        if (!vp.feasible || !vm.feasible) continue;
        for (size_t i = 0; i < v.values.size(); ++i) {
          ++total;
          const double fd = (vp.values[i] - vm.values[i]) / (2 * h);
          const double kink = std::abs(vp.values[i] + vm.values[i] - 2 * v.values[i]) / h;
          if (kink > 1e-4 * (1.0 + std::abs(fd))) continue;
          ++checked;
          EXPECT_NEAR(v.gradient(i, k), fd, 1e-4 * (1.0 + std::abs(fd)))
              << "case " << n << ", " << problem.names()[k] << ", vertex " << i;
        }
      }
    }
    EXPECT_GE(points, 2) << "case " << n << ": too few feasible random points";
    EXPECT_GE(checked, total / 2) << "case " << n << ": most vertices must be smooth there";
  }
}

// On both paper cases: the refined ρ is at most the grid's, and evaluate()
// of the refined grasp, run here independently, gives that ρ.
TEST(Refine, PaperCasesImproveAndVerify) {
  for (int n : {1, 2}) {
    const Scenario s = paper_case(n);
    const SearchResult& r = optimum_of(n);
    const RefineResult out = refine(s, r);
    ASSERT_TRUE(out.verified) << out.reason;
    EXPECT_LE(out.rho, r.rho + 1e-12);
    EXPECT_NEAR(out.grid_rho, r.rho, 1e-12);
    EXPECT_GT(out.evaluations, 0);
    if (!out.refined) {
      ADD_FAILURE() << "case " << n << " not refined: " << out.reason;
      continue;
    }
    const RefineProblem problem(s, r.optimum);
    Scenario at = s;
    at.search.bases = {out.grasp.base};
    at.object.candidates = out.grasp.contacts;
    Candidate c;
    c.base = out.grasp.base;
    for (size_t i = 0; i < out.grasp.contacts.size(); ++i) c.points.push_back(static_cast<int>(i));
    const Evaluation e = evaluate(at, c);
    ASSERT_TRUE(e.feasible) << e.reason;
    EXPECT_NEAR(e.rho(), out.rho, 1e-12);
    EXPECT_EQ(out.improvement, r.rho - out.rho);
    std::printf("case %d: grid %.6f refined %.6f (%d evaluations, %s)\n", n, r.rho, out.rho, out.evaluations,
                out.stop_reason.c_str());
  }
}

// A point where step 1 fails is infeasible for the optimiser, and a
// refinement allowed to wander far (a wide base box) still reports only a
// grasp that step 1 accepts at every pose.
TEST(Refine, AGraspStep1RefusesIsNeverReported) {
  const Scenario s = paper_case(1);
  const SearchResult& r = optimum_of(1);
  RefineOptions wide;
  wide.base_box = 0.05;
  const RefineProblem problem(s, r.optimum, wide);
  Eigen::VectorXd far = problem.start();
  far[0] = problem.lower()[0];
  far[1] = problem.lower()[1];  // 5 cm off: the fingers cannot reach
  const RefineValue v = problem.value(far, true);
  EXPECT_FALSE(v.feasible);
  EXPECT_NE(v.reason.find("step 1"), std::string::npos) << v.reason;

  const RefineResult out = refine(s, r.optimum, wide);
  EXPECT_TRUE(out.verified);
  if (out.refined) {
    Scenario at = s;
    at.search.bases = {out.grasp.base};
    at.object.candidates = out.grasp.contacts;
    Candidate c;
    c.base = out.grasp.base;
    c.points = {0, 1};
    EXPECT_TRUE(evaluate(at, c).feasible);
  }
  // Not a planar problem, or not a feasible grasp: a reason, no crash.
  Evaluation bad = r.optimum;
  bad.feasible = false;
  bad.reason = "test";
  const RefineResult none = refine(s, bad);
  EXPECT_FALSE(none.refined);
  EXPECT_FALSE(none.reason.empty());
}

// A mirror-symmetric Case I (pivot on the axis, a single base) with four
// points a side: the best symmetric contact height, from a fine sweep and a
// golden-section search with evaluate(), lies between grid points; the
// refinement (free to move each contact) must reach it to 1e-6.
TEST(Refine, FindsTheOptimumBetweenGridPoints) {
  std::string text = read_text(kExamples + "/paper-case1.toml");
  text = replace(text, "candidates = { vertical_sides = 20 }", "candidates = { vertical_sides = 4 }");
  text = replace(text, "about = [-0.005, -0.065]\nangles", "about = [0.0, -0.065]\nangles");
  text = replace(text, "about = [-0.005, -0.065]\nangular", "about = [0.0, -0.065]\nangular");
  text = replace(text, "base_x = { min = -0.05, max = 0.05, step = 0.005 }\nbase_y = { min = -0.155, max = -0.055, step = 0.005 }",
                 "bases = [[0.0, -0.09]]");
  text = replace(text, "points = [10, 30]", "points = [1, 5]");
  const Scenario s = parse_scenario(text).scenario;
  const SearchResult r = solve(s);
  ASSERT_EQ(r.status, SearchStatus::Optimal) << r.reason;

  // ρ of the symmetric grasp with both contacts at height y.
  auto symmetric = [&](double y) {
    Scenario at = s;
    at.object.candidates = {CandidatePoint{Eigen::Vector3d(-0.025, y, 0), Eigen::Vector3d(1, 0, 0)},
                            CandidatePoint{Eigen::Vector3d(0.025, y, 0), Eigen::Vector3d(-1, 0, 0)}};
    Candidate c;
    c.base = s.search.bases[0];
    c.points = {0, 1};
    return evaluate(at, c).rho();
  };
  double best_y = 0.0, best = lp::kInfinity;
  for (int k = 0; k <= 200; ++k) {
    const double y = -0.0495 + 0.099 * k / 200.0;
    const double v = symmetric(y);
    if (v < best) best = v, best_y = y;
  }
  double a = best_y - 0.000495, b = best_y + 0.000495;  // one sweep step either side
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double c1 = b - g * (b - a), c2 = a + g * (b - a);
    if (symmetric(c1) < symmetric(c2)) b = c2; else a = c1;
  }
  const double sweep_best = std::min(best, symmetric(0.5 * (a + b)));
  ASSERT_LT(sweep_best, r.rho - 1e-6) << "the continuous optimum must lie off the grid for this test";

  const RefineResult out = refine(s, r);
  ASSERT_TRUE(out.refined) << out.reason;
  EXPECT_LE(out.rho, sweep_best + 1e-6) << "sweep optimum at y = " << 0.5 * (a + b);
  std::printf("grid %.9f, sweep %.9f at y = %.6f, refined %.9f (%d evaluations, %s)\n", r.rho, sweep_best,
              0.5 * (a + b), out.rho, out.evaluations, out.stop_reason.c_str());
}

// COBYLA, without gradients, from the same start: on Case II it reaches no
// better point than SLSQP; on Case I it does, by 0.7 % (docs/decisions.md:
// SLSQP's runs end at step 1's edges, which no constraint describes). The
// test pins both facts, so a change in either shows. (MMA is left to the
// bench: NLopt's MMA with 330 constraints can take minutes.)
TEST(Refine, CobylaAgainstSlsqp) {
  for (int n : {1, 2}) {
    const Scenario s = paper_case(n);
    const SearchResult& r = optimum_of(n);
    const RefineResult slsqp = refine(s, r);
    RefineOptions o;
    o.algorithm = RefineAlgorithm::Cobyla;
    const RefineResult cobyla = refine(s, r, o);
    ASSERT_TRUE(slsqp.refined) << slsqp.reason;
    EXPECT_TRUE(cobyla.verified);
    const double allowed = n == 1 ? 0.01 * slsqp.rho : 1e-6;
    EXPECT_GE(cobyla.rho, slsqp.rho - allowed) << "case " << n;
    std::printf("case %d: slsqp %.9f (%d evaluations, %d runs, %d infeasible), cobyla %.9f (%d)\n", n, slsqp.rho,
                slsqp.evaluations, slsqp.runs, slsqp.infeasible_evaluations, cobyla.rho, cobyla.evaluations);
  }
}
