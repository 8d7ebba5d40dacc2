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

void Subproblem1Workspace::begin(const Scenario& scenario, const std::vector<const FingerTrack*>& fingers) {
  scenario_ = &scenario;
  fingers_ = &fingers;
  if (lps_.size() < scenario.poses.size()) lps_.resize(scenario.poses.size());
  built_.assign(scenario.poses.size(), 0);
}

VertexLp& Subproblem1Workspace::at(int pose) {
  if (!built_[pose]) {
    lps_[pose].prepare(grasp_at_pose(*scenario_, *fingers_, pose), scenario_->cones);
    built_[pose] = 1;
  }
  return lps_[pose];
}

Subproblem1Result solve_subproblem1(const Scenario& s, const std::vector<const FingerTrack*>& fingers,
                                    Subproblem1Workspace& ws, double cutoff, std::vector<double>* values) {
  Subproblem1Result r;
  r.rho = -std::numeric_limits<double>::infinity();
  ws.begin(s, fingers);
  std::vector<size_t> offset(s.poses.size() + 1, 0);
  for (size_t p = 0; p < s.poses.size(); ++p) offset[p + 1] = offset[p] + static_cast<size_t>(vertices_at(s, static_cast<int>(p)));
  if (values) values->assign(offset.back(), std::numeric_limits<double>::quiet_NaN());

  // Solve one vertex; false when the candidate is settled (infeasible or cut off).
  auto visit = [&](const VertexRef& v) {
    const int le = static_cast<int>(s.sets.wrenches[v.pose].size());
    const size_t slot = offset[v.pose] + static_cast<size_t>(v.acceleration * le + v.wrench);
    VertexResult vr = solve_at(s, ws.at(v.pose), v, cutoff);
    ++r.lp_solves;
    if (!vr.feasible()) {
      r.status = Subproblem1Status::Infeasible;
      r.worst = v;
      r.failure = vr.status;
      r.at_worst = std::move(vr);
      return false;
    }
    if (vr.status == VertexStatus::CutOff) {
      r.status = Subproblem1Status::CutOff;
      r.rho = vr.phi;
      r.worst = v;
      r.at_worst = std::move(vr);
      return false;
    }
    if (values) (*values)[slot] = vr.phi;
    if (vr.phi > r.rho) {  // strict: the first vertex attaining the maximum is the worst
      r.rho = vr.phi;
      r.worst = v;
      r.at_worst = std::move(vr);
    }
    return true;
  };

  for (int p = 0; p < static_cast<int>(s.poses.size()); ++p) {
    const int la = static_cast<int>(s.sets.accelerations[p].size());
    const int le = static_cast<int>(s.sets.wrenches[p].size());
    for (int j = 0; j < la; ++j)
      for (int xi = 0; xi < le; ++xi)
        if (!visit(VertexRef{p, j, xi})) return r;
  }
  r.status = Subproblem1Status::Optimal;
  return r;
}

}  // namespace graspopt
