#include "graspopt/refine.hpp"

#include "graspopt/step1.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <set>
#include <utility>
#include <stdexcept>

namespace graspopt {

const char* to_string(RefineAlgorithm algorithm) {
  switch (algorithm) {
    case RefineAlgorithm::Slsqp: return "slsqp";
    case RefineAlgorithm::Mma: return "mma";
    case RefineAlgorithm::Cobyla: return "cobyla";
  }
  return "unknown";
}

namespace {

// The smallest positive gap between the distinct values of one coordinate
// of the search space's bases: its grid step (0 for a single value).
double grid_step(const std::vector<Eigen::Vector3d>& bases, int axis) {
  std::vector<double> v;
  for (const Eigen::Vector3d& b : bases) v.push_back(b[axis]);
  std::sort(v.begin(), v.end());
  double step = 0.0;
  for (size_t i = 1; i < v.size(); ++i) {
    const double d = v[i] - v[i - 1];
    if (d > 1e-12 && (step == 0.0 || d < step)) step = d;
  }
  return step;
}

// Tracks of every finger from the palm at `palm` on candidate points
// `points`, with their LP blocks at every pose; the first rule broken (None: all feasible).
Rejection track_all(const Step1& step1, const Scenario& s, const Pose& palm, const std::vector<int>& points,
                    bool full_check, std::vector<FingerTrack>& tracks) {
  tracks.clear();
  for (size_t i = 0; i < points.size(); ++i) {
    FingerWorkspace ws(s.hand.fingers[i]);
    tracks.push_back(step1.track_finger(static_cast<int>(i), palm, points[i], ws));
    if (!tracks.back().feasible()) continue;
    for (int p = 0; p < static_cast<int>(s.poses.size()); ++p) step1.add_lp_blocks_at(ws, tracks.back(), p);
  }
  std::vector<const FingerTrack*> f;
  for (const FingerTrack& t : tracks) f.push_back(&t);
  if (full_check) return step1.check_candidate(step1.base_rejection(palm), f);
  for (const FingerTrack* t : f)
    if (!t->feasible()) return t->rejection;
  return Rejection::None;
}

// exp of a rotation vector ω, turning R: the identity turn (R itself) at ω = 0.
Eigen::Matrix3d turned(const Eigen::Vector3d& omega, const Eigen::Matrix3d& R) {
  const double angle = omega.norm();
  if (angle == 0.0) return R;
  return Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix() * R;
}

// The first finger whose contacts (enveloping vertex per link) differ from `structure`, or −1.
int changed_structure(const std::vector<FingerTrack>& tracks, const std::vector<Eigen::VectorXi>& structure) {
  for (size_t i = 0; i < tracks.size(); ++i) {
    const auto& e = tracks[i].reference.enveloping;
    if (e.size() != structure[i].size() || !(e.cast<int>() == structure[i])) return static_cast<int>(i);
  }
  return -1;
}

void prepare_pose(const Scenario& s, const std::vector<FingerTrack>& tracks, int pose, const Eigen::MatrixXd& mass,
                  const Eigen::VectorXd& limits, VertexLp& lp) {
  std::vector<const FingerLpBlocks*> blocks;
  for (const FingerTrack& t : tracks) blocks.push_back(t.poses[pose].lp.get());
  lp.prepare(s.space, blocks, mass, limits, shared_actuators(s.hand.fingers, s.hand.couplings()));
}

bool same_shape(const lp::Problem& a, const lp::Problem& b) {
  return a.A_eq.rows() == b.A_eq.rows() && a.A_eq.cols() == b.A_eq.cols() && a.A_ub.rows() == b.A_ub.rows() &&
         a.A_ub.cols() == b.A_ub.cols();
}

// yᵀ(Δb − ΔA z) / span of two LPs of one shape: the directional change of
// the optimum (envelope theorem) from the duals y and primal z at θ.
double sensitivity(const lp::Problem& plus, const lp::Problem& minus, double span, const Eigen::VectorXd& y,
                   const Eigen::VectorXd& z) {
  const Eigen::Index me = plus.A_eq.rows();
  const Eigen::Index mu = plus.A_ub.rows();
  double d = 0.0;
  if (me > 0) d += y.head(me).dot((plus.b_eq - minus.b_eq) - (plus.A_eq - minus.A_eq) * z);
  if (mu > 0) d += y.tail(mu).dot((plus.b_ub - minus.b_ub) - (plus.A_ub - minus.A_ub) * z);
  return d / span;
}

}  // namespace

CandidatePoint RefineProblem::Chart::at(const Eigen::Vector2d& u) const {
  if (dims == 1) return CandidatePoint{origin + u[0] * axes.col(0), normal};
  return CandidatePoint{origin + u[0] * axes.col(0) + u[1] * axes.col(1), normal};
}

// The polygon side the contact lies on (nearest, with the candidate's
// normal); u_0 is the arc length from the side's first vertex.
RefineProblem::Chart RefineProblem::side_chart(int finger, const CandidatePoint& c, const RefineOptions& options) const {
  const std::vector<Eigen::Vector3d>& V = scenario_.object.vertices;
  const int n = static_cast<int>(V.size());
  int best = -1;
  double best_distance = lp::kInfinity;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d a = V[k], b = V[(k + 1) % n];
    const double L = (b - a).norm();
    if (L <= 0.0) continue;
    const Eigen::Vector3d t = (b - a) / L;
    const Eigen::Vector3d inward(-t.y(), t.x(), 0.0);
    const double s = std::clamp((c.point - a).dot(t), 0.0, L);
    const double d = (a + s * t - c.point).norm();
    if (inward.dot(c.normal) > 0.99 && d < best_distance) best = k, best_distance = d;
  }
  if (best < 0 || best_distance > 1e-9 * (1.0 + c.point.norm()))
    throw std::invalid_argument("refine: finger " + std::to_string(finger + 1) +
                                "'s contact does not lie on a side of the polygon with its normal");
  Chart chart;
  chart.index = best;
  chart.dims = 1;
  chart.origin = V[best];
  const double length = (V[(best + 1) % n] - V[best]).norm();
  const Eigen::Vector3d tangent = (V[(best + 1) % n] - V[best]) / length;
  chart.axes.col(0) = tangent;
  chart.normal = Eigen::Vector3d(-tangent.y(), tangent.x(), 0.0);
  chart.margin = std::max(options.side_margin * length, 2.0 * step_);
  chart.box_lo = Eigen::Vector2d(0.0, 0.0);
  chart.box_hi = Eigen::Vector2d(length, 0.0);
  return chart;
}

// The face the contact lies on: the surface triangles coplanar with one it
// lies on whose outward normal opposes the candidate's (a convex polygon
// for a convex solid). Chart: origin at the candidate, u along the face's
// longest boundary edge, v = n_out × u; the face's inward normal held.
RefineProblem::Chart RefineProblem::face_chart(int finger, const CandidatePoint& c, const RefineOptions& options) const {
  const TriangleMesh& mesh = scenario_.object.surface;
  const double tol = std::max(scenario_.search.touch_tolerance, 1e-9) * (1.0 + c.point.norm());
  auto outward = [&](const Eigen::Vector3i& t) {
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    return n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
  };
  auto distance_to_triangle = [&](const Eigen::Vector3i& t, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    double d = std::abs(n.dot(p - mesh.vertices[t[0]]));
    for (int e = 0; e < 3; ++e) {  // outside an edge: add how far (in the plane)
      const Eigen::Vector3d a = mesh.vertices[t[e]], b = mesh.vertices[t[(e + 1) % 3]];
      d = std::max(d, -n.cross((b - a).normalized()).dot(p - a));
    }
    return d;
  };
  int seed = -1;
  for (size_t k = 0; k < mesh.triangles.size() && seed < 0; ++k) {
    const Eigen::Vector3d n = outward(mesh.triangles[k]);
    if (-n.dot(c.normal) > 0.99 && distance_to_triangle(mesh.triangles[k], c.point, n) <= tol) seed = static_cast<int>(k);
  }
  if (seed < 0)
    throw std::invalid_argument("refine: finger " + std::to_string(finger + 1) +
                                "'s contact does not lie on a face of the object's surface with its normal");
  const Eigen::Vector3d n = outward(mesh.triangles[seed]);
  const Eigen::Vector3d on = mesh.vertices[mesh.triangles[seed][0]];
  // The face's triangles, and its boundary: the edges only one of them has.
  std::vector<std::pair<int, int>> edges;
  int first = seed;
  for (size_t k = 0; k < mesh.triangles.size(); ++k) {
    const Eigen::Vector3i& t = mesh.triangles[k];
    if (outward(t).dot(n) < 1.0 - 1e-9) continue;
    bool coplanar = true;
    for (int e = 0; e < 3; ++e) coplanar = coplanar && std::abs(n.dot(mesh.vertices[t[e]] - on)) <= tol;
    if (!coplanar) continue;
    first = std::min(first, static_cast<int>(k));
    for (int e = 0; e < 3; ++e) edges.emplace_back(t[e], t[(e + 1) % 3]);
  }
  std::vector<std::pair<int, int>> boundary;
  for (const auto& e : edges)
    if (std::find(edges.begin(), edges.end(), std::make_pair(e.second, e.first)) == edges.end()) boundary.push_back(e);
  Chart chart;
  chart.index = first;
  chart.dims = 2;
  chart.origin = c.point;
  chart.normal = -n;
  double longest = 0.0;
  for (const auto& e : boundary) {
    const Eigen::Vector3d d = mesh.vertices[e.second] - mesh.vertices[e.first];
    if (d.norm() > longest) longest = d.norm(), chart.axes.col(0) = d / d.norm();
  }
  chart.axes.col(1) = n.cross(chart.axes.col(0));
  chart.margin = std::max(options.side_margin * longest, 2.0 * step_);
  // The polygon: inside each boundary edge (counter-clockwise seen from
  // outside, so the face is on its left), m·(x − a) ≥ 0, m = n × edge.
  chart.box_lo.setConstant(lp::kInfinity);
  chart.box_hi.setConstant(-lp::kInfinity);
  std::vector<Eigen::Vector2d> rows;
  std::vector<double> offsets;
  for (const auto& e : boundary) {
    const Eigen::Vector3d a = mesh.vertices[e.first], b = mesh.vertices[e.second];
    const Eigen::Vector2d ua = chart.axes.transpose() * (a - chart.origin);
    chart.box_lo = chart.box_lo.cwiseMin(ua);
    chart.box_hi = chart.box_hi.cwiseMax(ua);
    const Eigen::Vector3d m = n.cross((b - a).normalized());
    rows.push_back(-(chart.axes.transpose() * m));  // a_row·u ≤ b_row
    offsets.push_back(m.dot(chart.origin - a));
  }
  // Keep only the edges the shrunk bounding box does not already imply (a
  // rectangle's are all implied: its u runs along an edge).
  const Eigen::Vector2d lo = chart.box_lo.array() + chart.margin, hi = chart.box_hi.array() - chart.margin;
  std::vector<int> kept;
  for (size_t r = 0; r < rows.size(); ++r) {
    const double corner = std::max(rows[r][0] * lo[0], rows[r][0] * hi[0]) + std::max(rows[r][1] * lo[1], rows[r][1] * hi[1]);
    if (corner > offsets[r] - chart.margin + 1e-12 * (1.0 + std::abs(offsets[r]))) kept.push_back(static_cast<int>(r));
  }
  chart.edge_normals.resize(kept.size(), 2);
  chart.edge_offsets.resize(kept.size());
  for (size_t r = 0; r < kept.size(); ++r) {
    chart.edge_normals.row(r) = rows[kept[r]].transpose();
    chart.edge_offsets[r] = offsets[kept[r]];
  }
  return chart;
}

void check_grid_of(const Scenario& scenario, const Evaluation& grid) {
  if (!grid.feasible) return;  // nothing to refine: RefineProblem gives the reason
  const Evaluation again = evaluate(scenario, grid.candidate, 1);  // throws for a candidate outside the scenario
  if (!again.feasible || !(std::abs(again.rho() - grid.rho()) <= 1e-12 * std::max(1.0, std::abs(grid.rho()))))
    throw std::invalid_argument("refine: the grid grasp is not this scenario's (evaluated here: " +
                                (again.feasible ? "rho = " + std::to_string(again.rho()) : again.reason) +
                                "; given: rho = " + std::to_string(grid.rho()) + ")");
}

RefineProblem::RefineProblem(const Scenario& scenario, const Evaluation& grid, const RefineOptions& options)
    : scenario_(scenario) {
  if (!grid.feasible) throw std::invalid_argument("refine: the grid grasp is not feasible (" + grid.reason + ")");
  if (!std::isfinite(options.base_box))
    throw std::invalid_argument("options.base_box: expected a number of metres (negative: one grid step), got " +
                                std::to_string(options.base_box));
  if (!(options.difference_step > 0.0)) throw std::invalid_argument("options.difference_step: must be positive");
  if (!(options.side_margin >= 0.0 && options.side_margin < 0.5))
    throw std::invalid_argument("options.side_margin: expected 0 <= margin < 0.5");
  if (!(options.rotation_box >= 0.0 && options.rotation_box <= 0.5 * 3.14159265358979323846))
    throw std::invalid_argument("options.rotation_box: expected 0 <= box <= pi/2 (rad)");
  const bool spatial = scenario.space == Space::Spatial;
  if (!spatial && options.rotation_box > 0.0)
    throw std::invalid_argument("options.rotation_box: a planar palm does not turn");
  const int F = static_cast<int>(scenario.hand.fingers.size());
  if (static_cast<int>(grid.candidate.points.size()) != F || static_cast<int>(grid.fingers.size()) != F)
    throw std::invalid_argument("refine: the grid grasp has not one point and one track per finger");
  step_ = options.difference_step;
  grid_rotation_ = grid.candidate.rotation;
  held_ = Eigen::VectorXd::Zero(6 + 2 * F);
  held_.head<3>() = grid.candidate.base;
  for (int i = 0; i < F; ++i) {
    const int point = grid.candidate.points[i];
    if (point < 0 || point >= static_cast<int>(scenario.object.candidates.size()))
      throw std::invalid_argument("refine: finger " + std::to_string(i + 1) + "'s point is not a candidate");
    const CandidatePoint& c = scenario.object.candidates[point];
    Chart chart = spatial ? face_chart(i, c, options) : side_chart(i, c, options);
    chart.slot = 6 + 2 * i;
    if (!spatial) held_[chart.slot] = (c.point - chart.origin).dot(chart.axes.col(0));  // the spatial chart starts at 0
    charts_.push_back(chart);
    structure_.push_back(grid.fingers[i].reference.enveloping.cast<int>());
  }
  // Parameters: the base's free axes, the palm's rotation, then every finger's contact.
  std::vector<double> start, lower, upper;
  auto add = [&](Kind kind, int index, int coordinate, int slot, double lo, double hi) {
    params_.push_back(Parameter{kind, index, coordinate, slot});
    start.push_back(std::clamp(held_[slot], lo, hi));
    lower.push_back(lo);
    upper.push_back(hi);
  };
  // An axis of a single value has no grid step: planar, it is fixed; spatial,
  // it gets the finest step of the other axes (the palm's z over an xy grid).
  std::vector<double> steps;
  for (int axis = 0; axis < (spatial ? 3 : 2); ++axis) steps.push_back(grid_step(scenario.search.bases, axis));
  double finest = 0.0;
  for (double st : steps)
    if (st > 0.0 && (finest == 0.0 || st < finest)) finest = st;
  for (int axis = 0; axis < static_cast<int>(steps.size()); ++axis) {
    const double box = options.base_box >= 0.0 ? options.base_box : steps[axis] > 0.0 ? steps[axis] : spatial ? finest : 0.0;
    if (!(box > 0.0)) continue;  // a fixed axis is no parameter
    add(Kind::Base, axis, 0, axis, held_[axis] - box, held_[axis] + box);
  }
  if (options.rotation_box > 0.0)
    for (int axis = 0; axis < 3; ++axis) add(Kind::Rotation, axis, 0, 3 + axis, -options.rotation_box, options.rotation_box);
  for (int i = 0; i < F; ++i) {
    const Chart& chart = charts_[i];
    for (int c = 0; c < chart.dims; ++c) {
      const double lo = chart.box_lo[c] + chart.margin, hi = chart.box_hi[c] - chart.margin;
      if (!(hi > lo))
        throw std::invalid_argument("refine: finger " + std::to_string(i + 1) + "'s " + (spatial ? "face" : "side") +
                                    " is too short to move on");
      add(Kind::Contact, i, c, chart.slot + c, lo, hi);
    }
  }
  start_ = Eigen::Map<Eigen::VectorXd>(start.data(), start.size());
  lower_ = Eigen::Map<Eigen::VectorXd>(lower.data(), lower.size());
  upper_ = Eigen::Map<Eigen::VectorXd>(upper.data(), upper.size());
  // A spatial start outside its shrunk face (past an edge the box does not
  // imply): pulled towards the face's centre until inside.
  if (spatial) {
    Eigen::VectorXd f = full(start_);
    for (const Chart& chart : charts_) {
      const Eigen::Vector2d u = f.segment<2>(chart.slot), centre = 0.5 * (chart.box_lo + chart.box_hi);
      double t = 1.0;
      for (Eigen::Index r = 0; r < chart.edge_offsets.size(); ++r) {
        const double room = chart.edge_offsets[r] - chart.margin - chart.edge_normals.row(r).dot(centre);
        const double go = chart.edge_normals.row(r).dot(u - centre);
        if (go > room) t = std::min(t, std::max(0.0, room / go));
      }
      f.segment<2>(chart.slot) = centre + t * (u - centre);
    }
    for (int k = 0; k < parameters(); ++k) start_[k] = f[params_[k].slot];
  }
  for (int p = 0; p < static_cast<int>(scenario.poses.size()); ++p) vertex_count_ += vertices_at(scenario, p);
}

std::vector<std::string> RefineProblem::names() const {
  static const char* axis[] = {"x", "y", "z"};
  std::vector<std::string> out;
  for (const Parameter& p : params_) {
    if (p.kind == Kind::Base) out.push_back(std::string("base ") + axis[p.index]);
    if (p.kind == Kind::Rotation) out.push_back(std::string("palm rotation ") + axis[p.index]);
    if (p.kind == Kind::Contact)
      out.push_back("finger " + std::to_string(p.index + 1) + " contact" +
                    (charts_[p.index].dims == 1 ? "" : p.coordinate == 0 ? " u" : " v"));
  }
  return out;
}

Eigen::VectorXd RefineProblem::full(const Eigen::VectorXd& theta) const {
  if (theta.size() != parameters())
    throw std::invalid_argument("refine: expected " + std::to_string(parameters()) + " parameters, got " +
                                std::to_string(theta.size()));
  if (!theta.allFinite()) throw std::invalid_argument("refine: the parameters must be finite numbers");
  Eigen::VectorXd f = held_;
  for (int k = 0; k < parameters(); ++k) f[params_[k].slot] = theta[k];
  return f;
}

Pose RefineProblem::palm_at(const Eigen::VectorXd& f) const {
  return palm_pose(f.head<3>(), turned(f.segment<3>(3), grid_rotation_));
}

Eigen::Vector2d RefineProblem::coordinates(const Eigen::VectorXd& f, int finger) const {
  return f.segment<2>(charts_[finger].slot);
}

ContinuousGrasp RefineProblem::grasp_at(const Eigen::VectorXd& theta) const {
  const Eigen::VectorXd f = full(theta);
  ContinuousGrasp g;
  g.base = f.head<3>();
  g.rotation = turned(f.segment<3>(3), grid_rotation_);
  for (size_t i = 0; i < charts_.size(); ++i) {
    g.sides.push_back(charts_[i].index);
    if (charts_[i].dims == 1) g.arc.push_back(f[charts_[i].slot]);
    g.contacts.push_back(charts_[i].at(coordinates(f, static_cast<int>(i))));
  }
  return g;
}

void RefineProblem::linear_constraints(Eigen::MatrixXd& C, Eigen::VectorXd& d) const {
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> rhs;
  for (size_t i = 0; i < charts_.size(); ++i) {
    const Chart& chart = charts_[i];
    for (Eigen::Index r = 0; r < chart.edge_offsets.size(); ++r) {
      Eigen::VectorXd row = Eigen::VectorXd::Zero(parameters());
      double b = chart.edge_offsets[r] - chart.margin;
      for (int c = 0; c < chart.dims; ++c) {
        const auto k = std::find_if(params_.begin(), params_.end(), [&](const Parameter& p) {
          return p.kind == Kind::Contact && p.index == static_cast<int>(i) && p.coordinate == c;
        });
        if (k == params_.end()) b -= chart.edge_normals(r, c) * held_[chart.slot + c];
        else row[k - params_.begin()] = chart.edge_normals(r, c);
      }
      if (row.isZero(0.0)) continue;  // only held coordinates: nothing to constrain
      rows.push_back(row);
      rhs.push_back(b);
    }
  }
  C.resize(rows.size(), parameters());
  d.resize(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) C.row(r) = rows[r].transpose(), d[r] = rhs[r];
}

Scenario RefineProblem::scenario_at(const Eigen::VectorXd& theta) const {
  const ContinuousGrasp g = grasp_at(theta);
  Scenario s = scenario_;
  s.search.bases = {g.base};
  s.search.rotations.clear();
  if (s.space == Space::Spatial) s.search.rotations = {g.rotation};
  s.search.grid_nx = s.search.grid_ny = 0;
  s.object.candidates = g.contacts;
  s.reference.reset();
  return s;
}

Candidate RefineProblem::candidate_at(const Eigen::VectorXd& theta) const {
  const ContinuousGrasp g = grasp_at(theta);
  Candidate c;
  c.base = g.base;
  c.rotation = g.rotation;
  for (size_t i = 0; i < charts_.size(); ++i) c.points.push_back(static_cast<int>(i));
  return c;
}

RefineValue RefineProblem::value(const Eigen::VectorXd& theta, bool gradient) const {
  RefineValue out;
  if (theta.size() != parameters() || !theta.allFinite()) {
    out.reason = "the parameters are not " + std::to_string(parameters()) + " finite numbers";
    return out;
  }
  const int F = static_cast<int>(charts_.size());
  const int K = parameters();
  const double h = step_;
  const Eigen::VectorXd f = full(theta);
  // A spatial contact must stay inside its face with room for ± h (the
  // optimiser may step a little past the linear constraints).
  for (int i = 0; i < F; ++i) {
    const Chart& chart = charts_[i];
    if (chart.dims == 1) continue;  // a side's bounds are the box
    const Eigen::Vector2d u = coordinates(f, i);
    bool inside = (u.array() >= chart.box_lo.array() + h).all() && (u.array() <= chart.box_hi.array() - h).all();
    for (Eigen::Index r = 0; r < chart.edge_offsets.size(); ++r)
      inside = inside && chart.edge_normals.row(r).dot(u) <= chart.edge_offsets[r] - h;
    if (!inside) {
      out.reason = "finger " + std::to_string(i + 1) + "'s contact leaves its face";
      return out;
    }
  }
  // Candidates: finger i's contact first in its block, then shifted by +h
  // and −h along each chart coordinate (planar: 3i, 3i+1, 3i+2).
  Scenario s = scenario_at(theta);
  s.object.candidates.clear();
  std::vector<int> points;
  for (int i = 0; i < F; ++i) {
    points.push_back(static_cast<int>(s.object.candidates.size()));
    const Eigen::Vector2d u = coordinates(f, i);
    s.object.candidates.push_back(charts_[i].at(u));
    for (int c = 0; c < charts_[i].dims; ++c)
      for (double shift : {h, -h}) {
        Eigen::Vector2d v = u;
        v[c] += shift;
        s.object.candidates.push_back(charts_[i].at(v));
      }
  }
  std::unique_ptr<const Step1> step1;
  try {
    step1 = make_step1(s);
  } catch (const std::invalid_argument& e) {  // a point step 1 will not take (off the surface)
    out.reason = std::string("step 1: ") + e.what();
    return out;
  }
  const Pose palm = palm_at(f);

  std::vector<FingerTrack> tracks;
  const Rejection r = track_all(*step1, s, palm, points, true, tracks);
  if (r != Rejection::None) {
    out.reason = std::string("step 1: ") + to_string(r);
    return out;
  }
  if (const int changed = changed_structure(tracks, structure_); changed >= 0) {
    out.reason = "contact structure changed (finger " + std::to_string(changed + 1) + ")";
    return out;
  }

  // The tracks at θ ± h e_k, for the matrices' differences; a side whose
  // step 1 fails or whose structure changes is left out (one-sided difference).
  std::vector<std::vector<FingerTrack>> shifted(2 * K);
  std::vector<char> usable(2 * K, 0);
  if (gradient) {
    for (int k = 0; k < K; ++k)
      for (int side = 0; side < 2; ++side) {
        const Parameter& p = params_[k];
        Eigen::VectorXd g = f;
        std::vector<int> pts = points;
        if (p.kind == Kind::Contact) pts[p.index] += 1 + 2 * p.coordinate + side;
        else g[p.slot] += side == 0 ? h : -h;
        std::vector<FingerTrack>& t = shifted[2 * k + side];
        usable[2 * k + side] =
            track_all(*step1, s, palm_at(g), pts, false, t) == Rejection::None && changed_structure(t, structure_) < 0;
      }
    for (int k = 0; k < K; ++k)
      if (!usable[2 * k] && !usable[2 * k + 1]) out.pinned.push_back(k);
    if (!out.pinned.empty()) {
      out.reason = "no difference of the matrices along " + names()[out.pinned[0]] + " keeps the contact structure";
      return out;
    }
    out.gradient.resize(vertex_count_, K);
  }

  const Eigen::VectorXd limits = objective_torque_limits(s);
  VertexLp lp;
  lp.keep_duals(gradient);
  std::vector<VertexLp> lp_shifted(2 * K);
  out.rho = -lp::kInfinity;
  int row = 0;
  for (int p = 0; p < static_cast<int>(s.poses.size()); ++p) {
    const Eigen::MatrixXd mass = object_mass_matrix(s.object, s.space, s.poses[p]);  // M_B turns with the object
    prepare_pose(s, tracks, p, mass, limits, lp);
    for (int q = 0; q < 2 * K; ++q)
      if (usable[q]) prepare_pose(s, shifted[q], p, mass, limits, lp_shifted[q]);
    const int la = static_cast<int>(s.sets.accelerations[p].size());
    const int le = static_cast<int>(s.sets.wrenches[p].size());
    for (int j = 0; j < la; ++j)
      for (int xi = 0; xi < le; ++xi, ++row) {
        const VertexRef v{p, j, xi};
        const VertexResult vr = solve_at(s, lp, v, lp::kInfinity, VertexOutput::ValueOnly);
        ++out.lp_solves;
        if (vr.status != VertexStatus::Optimal) {
          out.reason = "vertex LP at pose " + std::to_string(p) + " (RAS " + std::to_string(j) + ", REFS " +
                       std::to_string(xi) + "): " + to_string(vr.status);
          out.rho = lp::kInfinity;
          out.gradient.resize(0, 0);
          return out;
        }
        out.values.push_back(vr.phi);
        out.rho = std::max(out.rho, vr.phi);
        if (!gradient) continue;
        const Eigen::VectorXd& z = lp.last_solution();
        const Eigen::VectorXd& y = lp.last_duals();
        const WrenchVertex& w = s.sets.wrenches[p][xi];
        const Eigen::VectorXd& acc = s.sets.accelerations[p][j];
        for (int k = 0; k < K; ++k) {
          bool ok[2];
          for (int side = 0; side < 2; ++side) {
            VertexLp& other = lp_shifted[2 * k + side];
            ok[side] = usable[2 * k + side] && same_shape(other.problem(), lp.problem()) &&
                       other.load_rhs(acc, w.wrench, w.gravity) == VertexStatus::Optimal;
          }
          double d = 0.0;
          if (ok[0] && ok[1])
            d = sensitivity(lp_shifted[2 * k].problem(), lp_shifted[2 * k + 1].problem(), 2.0 * h, y, z);
          else if (ok[0])
            d = sensitivity(lp_shifted[2 * k].problem(), lp.problem(), h, y, z);
          else if (ok[1])
            d = sensitivity(lp.problem(), lp_shifted[2 * k + 1].problem(), h, y, z);
          else if (std::find(out.pinned.begin(), out.pinned.end(), k) == out.pinned.end())
            out.pinned.push_back(k);  // both neighbours' LPs are infeasible here
          out.gradient(row, k) = d;
        }
      }
  }
  if (!out.pinned.empty()) {
    std::sort(out.pinned.begin(), out.pinned.end());
    out.reason = "a vertex LP is infeasible on both sides along " + names()[out.pinned[0]];
    out.rho = lp::kInfinity;
    out.gradient.resize(0, 0);
    return out;
  }
  out.feasible = true;
  return out;
}

void RefineProblem::fix(int k) {
  if (k < 0 || k >= parameters()) throw std::invalid_argument("refine: no parameter " + std::to_string(k));
  held_[params_[k].slot] = start_[k];
  params_.erase(params_.begin() + k);
  auto drop = [k](Eigen::VectorXd& v) {
    Eigen::VectorXd w(v.size() - 1);
    w << v.head(k), v.tail(v.size() - k - 1);
    v = w;
  };
  drop(start_);
  drop(lower_);
  drop(upper_);
}

namespace {

// What NLopt's callbacks share: the problem, a cache of the last point (the
// objective and the constraints are asked at the same x), and the record.
struct Epigraph {
  const RefineProblem* problem = nullptr;
  const std::function<bool()>* keep_going = nullptr;
  bool interrupted = false;  // keep_going said stop: the run ended, and the refinement ends
  double penalty = 1.0;  // the value an infeasible point reports for every vertex
  bool stop_on_infeasible = false;  // end the run at an infeasible point instead (gradient methods)
  bool stopped_infeasible = false;
  Eigen::VectorXd cached_theta;
  bool cached_gradient = false;
  RefineValue cached;
  int evaluations = 0, infeasible = 0;
  std::set<std::string> reasons;
  Eigen::VectorXd best_theta;
  double best_rho = lp::kInfinity;

  const RefineValue& at(const Eigen::VectorXd& theta, bool gradient) {
    if (cached_theta.size() == theta.size() && cached_theta == theta && (cached_gradient || !gradient)) return cached;
    if (keep_going && *keep_going && !(*keep_going)()) {
      interrupted = true;
      throw nlopt::forced_stop();
    }
    cached = problem->value(theta, gradient);
    cached_theta = theta;
    cached_gradient = gradient;
    ++evaluations;
    if (!cached.feasible) {
      ++infeasible;
      reasons.insert(cached.reason);
    } else if (cached.rho < best_rho) {  // strict: the earliest of equal values stays
      best_rho = cached.rho;
      best_theta = theta;
    }
    return cached;
  }
};

double objective(unsigned n, const double* x, double* grad, void*) {
  if (grad) {
    std::fill(grad, grad + n, 0.0);
    grad[n - 1] = 1.0;
  }
  return x[n - 1];
}

// V_v(θ) − t ≤ 0 for every vertex v.
void vertex_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  Epigraph& e = *static_cast<Epigraph*>(data);
  const int K = static_cast<int>(n) - 1;
  const Eigen::VectorXd theta = Eigen::Map<const Eigen::VectorXd>(x, K);
  const double t = x[n - 1];
  const RefineValue& v = e.at(theta, grad != nullptr);
  if (!v.feasible && e.stop_on_infeasible) {
    e.stopped_infeasible = true;
    throw nlopt::forced_stop();  // the run ends; refine() shrinks its trust region
  }
  for (unsigned i = 0; i < m; ++i) {
    result[i] = (v.feasible ? v.values[i] : e.penalty) - t;
    if (!grad) continue;
    for (int k = 0; k < K; ++k) grad[i * n + k] = v.feasible ? v.gradient(i, k) : 0.0;
    grad[i * n + K] = -1.0;
  }
}

// C θ − d ≤ 0: spatial contacts inside their faces.
struct FaceRows {
  Eigen::MatrixXd C;
  Eigen::VectorXd d;
};

void face_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const FaceRows& f = *static_cast<const FaceRows*>(data);
  const int K = static_cast<int>(n) - 1;
  const Eigen::VectorXd theta = Eigen::Map<const Eigen::VectorXd>(x, K);
  for (unsigned i = 0; i < m; ++i) {
    result[i] = f.C.row(i).dot(theta) - f.d[i];
    if (!grad) continue;
    for (int k = 0; k < K; ++k) grad[i * n + k] = f.C(i, k);
    grad[i * n + K] = 0.0;
  }
}

const char* to_string(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval reached";
    case nlopt::MAXTIME_REACHED: return "maxtime reached";
    default: return "failure";
  }
}

nlopt::algorithm nlopt_algorithm(RefineAlgorithm a) {
  switch (a) {
    case RefineAlgorithm::Mma: return nlopt::LD_MMA;
    case RefineAlgorithm::Cobyla: return nlopt::LN_COBYLA;
    default: return nlopt::LD_SLSQP;
  }
}

}  // namespace

RefineResult refine(const Scenario& scenario, const Evaluation& grid, const RefineOptions& options) {
  const auto start_time = std::chrono::steady_clock::now();
  RefineResult out;
  out.algorithm = options.algorithm;
  out.grid_rho = out.rho = grid.rho();
  out.evaluation = grid;
  out.verified = grid.feasible;  // until a refined grasp replaces it, the grid's ρ is evaluate()'s
  auto finish = [&]() {
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    return out;
  };
  check_grid_of(scenario, grid);
  std::unique_ptr<RefineProblem> problem;
  try {
    if (options.max_evaluations < 1) throw std::invalid_argument("options.max_evaluations: expected at least 1");
    problem = std::make_unique<RefineProblem>(scenario, grid, options);
  } catch (const std::invalid_argument& e) {
    out.reason = e.what();
    return finish();
  }
  out.grid = out.grasp = problem->grasp_at(problem->start());
  // A stop asked by the caller: the grid optimum stands, as it is.
  const auto stop_asked = [&]() { return options.keep_going && !options.keep_going(); };
  const auto interrupted = [&]() {
    out.reason = kRefineInterrupted;
    out.stop_reason = "interrupted";
    return finish();
  };

  // Parameters the grid grasp cannot move along at all (both neighbours
  // infeasible) are held: a gradient along them does not exist.
  for (int round = 0; round < 8 && problem->parameters() > 0; ++round) {
    if (stop_asked()) return interrupted();
    const RefineValue v = problem->value(problem->start(), true);
    if (v.feasible || v.pinned.empty()) break;
    for (auto k = v.pinned.rbegin(); k != v.pinned.rend(); ++k) {
      out.fixed.push_back(problem->names()[*k]);
      problem->fix(*k);
    }
  }
  // So is one along which step 1 holds but both neighbours' vertex LPs
  // fail (a spatial two-contact grasp: a contact leaving the plane the
  // moments need; docs/decisions.md, "Spatial refinement"). These probes are
  // not the optimiser's evaluations.
  if (stop_asked()) return interrupted();
  const bool start_feasible = problem->parameters() > 0 && problem->value(problem->start(), false).feasible;
  for (int k = problem->parameters() - 1; k >= 0 && start_feasible; --k) {
    bool moves = false;
    for (double sign : {1.0, -1.0}) {
      if (stop_asked()) return interrupted();
      Eigen::VectorXd theta = problem->start();
      theta[k] += sign * options.difference_step;
      moves = moves || problem->value(theta, false).feasible;
    }
    if (moves) continue;
    out.fixed.push_back(problem->names()[k]);
    problem->fix(k);
  }
  if (problem->parameters() == 0) {
    out.reason = "no parameter can move: every neighbour of the grid grasp is infeasible";
    return finish();
  }
  const int K = problem->parameters();
  Epigraph e;
  e.problem = problem.get();
  if (stop_asked()) return interrupted();
  const RefineValue first = e.at(problem->start(), false);
  e.keep_going = &options.keep_going;  // from here on asked inside the optimiser's runs
  if (!first.feasible) {
    out.reason = "the grid grasp as continuous parameters is infeasible: " + first.reason;
    out.evaluations = e.evaluations;
    return finish();
  }
  e.penalty = 2.0 * first.rho + 1.0;
  FaceRows faces;
  problem->linear_constraints(faces.C, faces.d);

  std::vector<double> lo(problem->lower().data(), problem->lower().data() + K);
  std::vector<double> hi(problem->upper().data(), problem->upper().data() + K);
  lo.push_back(0.0);
  hi.push_back(HUGE_VAL);
  // Step 1's feasible set has edges no constraint describes (a link
  // touching the object, the fingers' reach). A gradient method's run ends
  // at the first infeasible point it tries and starts again from the best
  // point in a box around it a quarter as wide (a trust region); a run that
  // ends otherwise is restarted, box unchanged and a fresh quasi-Newton
  // model, while it still improves. COBYLA sees the penalty instead.
  e.stop_on_infeasible = options.algorithm != RefineAlgorithm::Cobyla;
  Eigen::VectorXd radius = problem->upper() - problem->lower();
  for (int run = 0; run <= options.restarts && e.evaluations < options.max_evaluations; ++run) {
    const double run_start = e.best_rho;
    std::vector<double> x(e.best_theta.data(), e.best_theta.data() + K);
    x.push_back(e.best_rho);
    std::vector<double> run_lo = lo, run_hi = hi;
    for (int k = 0; k < K; ++k) {
      run_lo[k] = std::max(lo[k], x[k] - radius[k]);
      run_hi[k] = std::min(hi[k], x[k] + radius[k]);
    }
    e.stopped_infeasible = false;
    try {
      nlopt::opt opt(nlopt_algorithm(options.algorithm), K + 1);
      opt.set_lower_bounds(run_lo);
      opt.set_upper_bounds(run_hi);
      opt.set_min_objective(objective, nullptr);
      opt.add_inequality_mconstraint(vertex_constraints, &e,
                                     std::vector<double>(problem->vertices(), 1e-10 * (1.0 + first.rho)));
      if (faces.C.rows() > 0)
        opt.add_inequality_mconstraint(face_constraints, &faces, std::vector<double>(faces.C.rows(), 1e-12));
      opt.set_xtol_abs(options.xtol);
      opt.set_ftol_abs(options.ftol);
      opt.set_maxeval(options.max_evaluations - e.evaluations);
      if (options.algorithm == RefineAlgorithm::Cobyla) {
        // COBYLA's first steps: a tenth of each parameter's range.
        std::vector<double> dx;
        for (int k = 0; k < K; ++k) dx.push_back(0.1 * (hi[k] - lo[k]));
        dx.push_back(0.1 * first.rho);
        opt.set_initial_step(dx);
      }
      double f = 0.0;
      out.stop_reason = to_string(opt.optimize(x, f));
    } catch (const std::exception& ex) {
      // NLopt throws on roundoff and the like: the points evaluated so far still count.
      out.stop_reason = std::string("stopped: ") + ex.what();
    }
    out.runs = run + 1;
    if (e.interrupted) return interrupted();
    const bool improved = e.best_rho < run_start - options.ftol;
    if (e.stopped_infeasible) {
      radius *= improved ? 0.5 : 0.25;
      out.stop_reason = "trust region shrunk after an infeasible point";
      if (radius.maxCoeff() < options.xtol) break;
      continue;
    }
    if (!improved) break;  // a run that ended on its own found nothing better: done
    radius = (2.0 * radius).cwiseMin(problem->upper() - problem->lower());
  }
  out.evaluations = e.evaluations;
  out.infeasible_evaluations = e.infeasible;
  out.infeasible_reasons.assign(e.reasons.begin(), e.reasons.end());

  // The answer: the best feasible point evaluated, verified from scratch.
  const Eigen::VectorXd best = e.best_theta;
  const Scenario at = problem->scenario_at(best);
  Evaluation verified = evaluate(at, problem->candidate_at(best));
  if (!verified.feasible) {
    out.reason = "verification failed: " + verified.reason;
    return finish();
  }
  for (size_t i = 0; i < verified.fingers.size(); ++i)
    if (verified.fingers[i].reference.enveloping != grid.fingers[i].reference.enveloping) {
      out.reason = "verification failed: finger " + std::to_string(i + 1) + "'s contacts differ from the grid grasp's";
      return finish();
    }
  if (!(verified.rho() <= grid.rho())) {
    out.reason = "no improvement: the verified refined value is not below the grid optimum's";
    return finish();
  }
  out.refined = true;
  out.rho = verified.rho();
  out.improvement = grid.rho() - out.rho;
  out.grasp = problem->grasp_at(best);
  out.evaluation = std::move(verified);
  return finish();
}

RefineResult refine(const Scenario& scenario, const SearchResult& result, const RefineOptions& options) {
  if (result.status != SearchStatus::Optimal) {
    RefineResult out;
    out.algorithm = options.algorithm;
    out.reason = "the search has no proven optimum to refine (" + result.reason + ")";
    return out;
  }
  return refine(scenario, result.optimum, options);
}

}  // namespace graspopt
