// Uses the installed graspopt as another planner would: builds a small
// version of the paper's Case I in code (the paper's hand and object, a 3 × 3
// base grid around the enveloping optimum), solves it by branch and bound and
// by exhaustive search, and exits 0 when both agree and the finger's inertia
// matches its closed form.
#include "../small_case1.hpp"

#include <graspopt/graspopt.hpp>  // the umbrella header: everything public

#include <cmath>
#include <cstdio>

int main() {
  const graspopt::Scenario s = graspopt_test_scenarios::small_case1();
  graspopt::SearchResult bb = graspopt::solve(s);
  graspopt::SearchOptions exhaustive;
  exhaustive.exhaustive = true;
  graspopt::SearchResult ex = graspopt::solve(s, exhaustive);
  std::printf("consumer: branch and bound rho = %.9f (candidate %ld, %ld LPs), exhaustive rho = %.9f (candidate %ld, %ld LPs)\n",
              bb.rho, bb.optimum_index, bb.stats.lp_solves, ex.rho, ex.optimum_index, ex.stats.lp_solves);
  const bool agree = bb.status == graspopt::SearchStatus::Optimal && ex.status == graspopt::SearchStatus::Optimal && bb.optimum_index == ex.optimum_index &&
                     std::abs(bb.rho - ex.rho) <= 1e-12;

  // Straight finger along x: M_22 = m l²/3 (a rod about its end).
  graspopt::FingerWorkspace ws(s.hand.fingers[0]);
  const double m22 = graspopt::joint_inertia(s.hand.fingers[0], ws, Eigen::VectorXd::Zero(2))(1, 1);
  const bool inertia = std::abs(m22 - 0.025 * 0.05 * 0.05 / 3.0) < 1e-12;
  std::printf("consumer: M_22 = %.12g (closed form %.12g)\n", m22, 0.025 * 0.05 * 0.05 / 3.0);
  return agree && inertia && bb.optimum.enveloping() ? 0 : 1;
}
