// Uses the installed graspopt as another planner would. First the README's
// example: load the paper's Case I from its scenario file and solve it (the
// paper's enveloping optimum, ρ = 0.302161 N·m: docs/reproduction.md). Then a
// small version of Case I built in code with the installed generators,
// solved by branch and bound and by exhaustive search, which must agree.
// Exits 0 when all of it holds.
#include "../small_case1.hpp"

#include <graspopt/graspopt.hpp>  // the umbrella header: everything public

#include <cmath>
#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer examples/paper-case1.toml\n");
    return 2;
  }
  // --- the README's example ---------------------------------------------
  graspopt::LoadedScenario file;
  try {
    file = graspopt::load_scenario(argv[1]);  // checks every field
  } catch (const graspopt::ScenarioError& e) {  // names the file, the field and what was expected
    std::cerr << e.what() << "\n";
    return 2;
  }
  graspopt::SearchOptions options;
  options.threads = 2;
  const graspopt::SearchResult r = graspopt::solve(file.scenario, options);
  if (r.status != graspopt::SearchStatus::Optimal) {
    std::cerr << to_string(r.status) << ": " << r.reason << "\n";
    return 1;
  }
  std::printf("rho = %.6f N*m, candidate %ld, base (%g, %g), points %d %d, %ld LPs\n", r.rho, r.optimum_index,
              r.optimum.candidate.base.x(), r.optimum.candidate.base.y(), r.optimum.candidate.points[0],
              r.optimum.candidate.points[1], r.stats.lp_solves);
  // ------------------------------------------------------------------------
  const bool paper = std::abs(r.rho - 0.302161) < 5e-7 && r.optimum.enveloping();

  const graspopt::Scenario s = graspopt_test_scenarios::small_case1();
  graspopt::SearchResult bb = graspopt::solve(s);
  graspopt::SearchOptions exhaustive;
  exhaustive.exhaustive = true;
  graspopt::SearchResult ex = graspopt::solve(s, exhaustive);
  std::printf("consumer: branch and bound rho = %.9f (candidate %ld, %ld LPs), exhaustive rho = %.9f (candidate %ld, %ld LPs)\n",
              bb.rho, bb.optimum_index, bb.stats.lp_solves, ex.rho, ex.optimum_index, ex.stats.lp_solves);
  const bool agree = bb.status == graspopt::SearchStatus::Optimal && ex.status == graspopt::SearchStatus::Optimal &&
                     bb.optimum_index == ex.optimum_index && std::abs(bb.rho - ex.rho) <= 1e-12;

  // Straight finger along x: M_22 = m l²/3 (a rod about its end).
  graspopt::FingerWorkspace ws(s.hand.fingers[0]);
  const double m22 = graspopt::joint_inertia(s.hand.fingers[0], ws, Eigen::VectorXd::Zero(2))(1, 1);
  const bool inertia = std::abs(m22 - 0.025 * 0.05 * 0.05 / 3.0) < 1e-12;
  std::printf("consumer: M_22 = %.12g (closed form %.12g)\n", m22, 0.025 * 0.05 * 0.05 / 3.0);
  return paper && agree && inertia && bb.optimum.enveloping() ? 0 : 1;
}
