#include "graspopt/subproblem1.hpp"

#include "graspopt/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace graspopt {

VertexResult solve_at(const Scenario& s, VertexLp& lp, const VertexRef& v, double cutoff, VertexOutput output) {
  const WrenchVertex& w = s.sets.wrenches[v.pose][v.wrench];
  return lp.solve(s.sets.accelerations[v.pose][v.acceleration], w.wrench, w.gravity, cutoff, output);
}

int vertices_at(const Scenario& s, int pose) {
  return static_cast<int>(s.sets.accelerations[pose].size() * s.sets.wrenches[pose].size());
}

std::vector<size_t> vertex_offsets(const Scenario& s) {
  std::vector<size_t> offset(s.poses.size() + 1, 0);
  for (size_t p = 0; p < s.poses.size(); ++p)
    offset[p + 1] = offset[p] + static_cast<size_t>(vertices_at(s, static_cast<int>(p)));
  return offset;
}

void Subproblem1Workspace::begin(const Scenario& scenario, const std::vector<const FingerTrack*>& fingers) {
  scenario_ = &scenario;
  fingers_ = &fingers;
  if (lps_.size() < scenario.poses.size()) lps_.resize(scenario.poses.size());
  built_.assign(scenario.poses.size(), 0);
  if (object_inertia_.empty() || prepared_for_ != &scenario) {  // once per scenario, not per candidate
    object_inertia_.clear();
    for (const Pose& p : scenario.poses) object_inertia_.push_back(object_mass_matrix(scenario.object, scenario.space, p));
    torque_limits_ = objective_torque_limits(scenario);
    shared_ = shared_actuators(scenario.hand.fingers, scenario.hand.couplings());
  }
  prepared_for_ = &scenario;
}

VertexLp& Subproblem1Workspace::at(int pose) {
  if (!built_[pose]) {
    blocks_.clear();
    for (const FingerTrack* t : *fingers_) {
      const FingerPose& fp = t->poses[pose];
      if (!fp.has_lp_blocks())
        throw std::logic_error("Subproblem1Workspace::at: no LP blocks at pose " + std::to_string(pose) +
                               " (Step1::add_mechanics or add_lp_blocks_at must run first)");
      blocks_.push_back(fp.lp.get());
    }
    lps_[pose].prepare(scenario_->space, blocks_, object_inertia_[pose], torque_limits_, shared_);
    built_[pose] = 1;
  }
  return lps_[pose];
}

namespace {

// One pose's vertices in (j, ξ) order on that pose's LP; stops at the first
// vertex that is infeasible or cut off. φ go to values[slot…] when given.
Subproblem1Result sweep_pose(const Scenario& s, VertexLp& lp, int p, double cutoff, double* values) {
  Subproblem1Result r;
  r.rho = -std::numeric_limits<double>::infinity();
  r.status = Subproblem1Status::Optimal;
  const int la = static_cast<int>(s.sets.accelerations[p].size());
  const int le = static_cast<int>(s.sets.wrenches[p].size());
  for (int j = 0; j < la; ++j) {
    for (int xi = 0; xi < le; ++xi) {
      const VertexRef v{p, j, xi};
      // Value only: τ, f and q̈ are formed where φ is a new maximum.
      VertexResult vr = solve_at(s, lp, v, cutoff, VertexOutput::ValueOnly);
      ++r.lp_solves;
      if (!vr.feasible() || vr.status == VertexStatus::CutOff) {
        r.status = vr.feasible() ? Subproblem1Status::CutOff : Subproblem1Status::Infeasible;
        if (r.status == Subproblem1Status::CutOff) r.rho = vr.phi;
        r.failure = vr.status;
        r.worst = v;
        r.at_worst = std::move(vr);
        return r;
      }
      if (values) values[j * le + xi] = vr.phi;
      if (vr.phi > r.rho) {  // strict: the first vertex attaining the maximum is the worst
        lp.complete(vr);
        r.rho = vr.phi;
        r.worst = v;
        r.at_worst = std::move(vr);
      }
    }
  }
  return r;
}

}  // namespace

Subproblem1Result solve_subproblem1(const Scenario& s, const std::vector<const FingerTrack*>& fingers,
                                    Subproblem1Workspace& ws, double cutoff, std::vector<double>* values,
                                    int threads) {
  Workers workers(std::min(threads, static_cast<int>(s.poses.size())));
  return solve_subproblem1(s, fingers, ws, cutoff, values, workers);
}

Subproblem1Result solve_subproblem1(const Scenario& s, const std::vector<const FingerTrack*>& fingers,
                                    Subproblem1Workspace& ws, double cutoff, std::vector<double>* values,
                                    Workers& workers) {
  ws.begin(s, fingers);
  const int poses = static_cast<int>(s.poses.size());
  const std::vector<size_t> offset = vertex_offsets(s);
  if (values) values->assign(offset.back(), std::numeric_limits<double>::quiet_NaN());
  auto sweep = [&](int p) {
    return sweep_pose(s, ws.at(p), p, cutoff, values ? values->data() + offset[p] : nullptr);
  };

  // Poses are independent LPs, so they may be swept in parallel; either way
  // they are combined in pose order, so the result is the same.
  std::vector<Subproblem1Result> per_pose;
  if (workers.threads() > 1 && poses > 1) {
    per_pose.resize(s.poses.size());
    // Build every pose's LP first: the workspace's bookkeeping is not shared-safe.
    for (int p = 0; p < poses; ++p) ws.at(p);
    workers.parallel_for(poses, [&](long p, int) { per_pose[p] = sweep(static_cast<int>(p)); }, 1);
  }
  Subproblem1Result r;
  r.rho = -std::numeric_limits<double>::infinity();
  for (int p = 0; p < poses; ++p) {
    Subproblem1Result at = per_pose.empty() ? sweep(p) : std::move(per_pose[p]);
    r.lp_solves += at.lp_solves;
    if (at.status != Subproblem1Status::Optimal) {
      at.lp_solves = r.lp_solves;
      return at;
    }
    if (at.rho > r.rho) {
      r.rho = at.rho;
      r.worst = at.worst;
      r.at_worst = std::move(at.at_worst);
    }
  }
  r.status = Subproblem1Status::Optimal;
  return r;
}

}  // namespace graspopt
