#include "graspopt/subproblem1.hpp"

#include <cmath>
#include <limits>

namespace graspopt {

GraspInstance grasp_at_pose(const Scenario& s, const std::vector<const FingerTrack*>& fingers, int pose) {
  std::vector<const FingerState*> states;
  states.reserve(fingers.size());
  for (const FingerTrack* t : fingers) states.push_back(&t->poses[pose].state);
  return assemble_grasp(s.space, states, s.object, s.poses[pose]);
}

VertexResult solve_at(const Scenario& s, VertexLp& lp, const VertexRef& v, double cutoff) {
  const WrenchVertex& w = s.sets.wrenches[v.pose][v.wrench];
  return lp.solve(s.sets.accelerations[v.pose][v.acceleration], w.wrench, w.gravity, cutoff);
}

int vertices_at(const Scenario& s, int pose) {
  return static_cast<int>(s.sets.accelerations[pose].size() * s.sets.wrenches[pose].size());
}

Subproblem1Result solve_subproblem1(const Scenario& s, const std::vector<const FingerTrack*>& fingers, VertexLp& lp,
                                    double cutoff, std::vector<double>* values) {
  Subproblem1Result r;
  r.rho = -std::numeric_limits<double>::infinity();
  if (values) {
    size_t total = 0;
    for (size_t p = 0; p < s.poses.size(); ++p) total += static_cast<size_t>(vertices_at(s, static_cast<int>(p)));
    values->assign(total, std::numeric_limits<double>::quiet_NaN());
  }
  size_t slot = 0;
  for (int p = 0; p < static_cast<int>(s.poses.size()); ++p) {
    lp.prepare(grasp_at_pose(s, fingers, p), s.cones);
    const int la = static_cast<int>(s.sets.accelerations[p].size());
    const int le = static_cast<int>(s.sets.wrenches[p].size());
    for (int j = 0; j < la; ++j) {
      for (int xi = 0; xi < le; ++xi, ++slot) {
        const VertexRef v{p, j, xi};
        VertexResult vr = solve_at(s, lp, v, cutoff);
        ++r.lp_solves;
        if (!vr.feasible()) {
          r.status = Subproblem1Status::Infeasible;
          r.worst = v;
          r.failure = vr.status;
          r.at_worst = vr;
          return r;
        }
        if (values && vr.status == VertexStatus::Optimal) (*values)[slot] = vr.phi;
        if (vr.status == VertexStatus::CutOff) {
          r.status = Subproblem1Status::CutOff;
          r.rho = vr.phi;
          r.worst = v;
          r.at_worst = vr;
          return r;
        }
        if (vr.phi > r.rho) {  // strict: the first vertex attaining the maximum is the worst
          r.rho = vr.phi;
          r.worst = v;
          r.at_worst = std::move(vr);
        }
      }
    }
  }
  r.status = Subproblem1Status::Optimal;
  return r;
}

}  // namespace graspopt
