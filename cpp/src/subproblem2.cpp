#include "graspopt/subproblem2.hpp"

#include <algorithm>
#include <cmath>

#include <stdexcept>

namespace graspopt {
namespace {

// Kinematic compatibility: the least-squares residual of J q̈ = Gᵀ r̈_d
// above this (relative to 1 + |Gᵀ r̈_d|) names the reason of an infeasible LP.
constexpr double kKinematicResidual = 1e-7;
// A determined finger's residual (I − J_i J_i⁺) b_i above this, relative to
// 1 + |b_i|, makes the vertex kinematically incompatible: the LP's own
// feasibility tolerance (1e-9 on its scaled rows) in the same terms.
constexpr double kCompatibility = 1e-9;
// Relative pivot threshold of the rank decision for J_i.
constexpr double kRankThreshold = 1e-10;

using B = FingerLpBlocks;

}  // namespace

const char* to_string(VertexStatus status) {
  switch (status) {
    case VertexStatus::Optimal: return "optimal";
    case VertexStatus::KinematicallyIncompatible: return "kinematically_incompatible";
    case VertexStatus::NoEquilibrium: return "no_equilibrium";
    case VertexStatus::CutOff: return "cutoff";
  }
  return "?";
}

FingerState finger_state(Space space, const Finger& finger, FingerWorkspace& ws, const Pose& base,
                         const Eigen::VectorXd& q, const std::vector<Contact>& contacts) {
  FingerState s;
  s.q = q;
  s.inertia = joint_inertia(finger, ws, q);
  s.gravity_basis = gravity_basis(finger, ws, base, q);
  s.contacts = contacts;
  s.jacobian = finger_contact_jacobian(space, finger, ws, base, q, contacts);
  return s;
}

GraspInstance assemble_grasp(Space space, const std::vector<const FingerState*>& fingers, const Object& object,
                             const Pose& object_pose) {
  if (fingers.empty()) throw std::invalid_argument("fingers: a grasp needs at least one finger");
  GraspInstance g;
  g.space = space;
  g.object_origin = object_pose.translation();
  std::vector<Eigen::MatrixXd> J, M;
  int total = 0;
  for (size_t i = 0; i < fingers.size(); ++i) {
    const FingerState& f = *fingers[i];
    g.joints.push_back(static_cast<int>(f.q.size()));
    total += static_cast<int>(f.q.size());
    for (Contact c : f.contacts) {
      c.finger = static_cast<int>(i);
      g.contacts.push_back(c);
    }
    J.push_back(f.jacobian);
    M.push_back(f.inertia);
  }
  g.J = block_diagonal(J);
  g.inertia = block_diagonal(M);
  g.gravity_basis.resize(total, 3);
  int row = 0;
  for (const FingerState* f : fingers) {
    g.gravity_basis.middleRows(row, f->q.size()) = f->gravity_basis;
    row += static_cast<int>(f->q.size());
  }
  g.G = grasp_matrix(space, g.contacts, g.object_origin);
  g.object_inertia = object_mass_matrix(object, space, object_pose);
  return g;
}

FingerLpBlocks::FingerLpBlocks(int joints, int rows, int generators, int wrench, bool determined)
    : determined_(determined) {
  const int pinv = determined ? 1 : 0, residual = determined && rows > joints ? 1 : 0;
  const int shape[kBlocks][2] = {{joints, joints},     {joints, 3},          {rows, joints},
                                 {rows, wrench},       {rows, generators},   {joints, generators},
                                 {wrench, generators}, {pinv * joints, pinv * rows}, {residual * rows, residual * rows}};
  int offset = 0;
  for (int b = 0; b < kBlocks; ++b) {
    offset_[b] = offset;
    rows_[b] = shape[b][0];
    cols_[b] = shape[b][1];
    offset += rows_[b] * cols_[b];
  }
  data_.setZero(offset);
}

FingerLpBlocks finger_lp_blocks(Space space, const Eigen::MatrixXd& inertia, const Eigen::MatrixXd& gravity_basis,
                                const Eigen::MatrixXd& jacobian, const Eigen::MatrixXd& grasp,
                                const std::vector<Contact>& contacts, const ConeModel& cones) {
  const int joints = static_cast<int>(inertia.rows()), d = point_dim(space);
  const int rows = d * static_cast<int>(contacts.size());
  check::size(inertia, joints, joints, "inertia");
  check::size(gravity_basis, joints, 3, "gravity_basis");
  check::size(jacobian, rows, joints, "jacobian");
  check::size(grasp, wrench_dim(space), rows, "grasp");
  // The rank decision of J_i, by column-pivoting QR (a complete orthogonal
  // decomposition's first step; its solve gives J_i⁺ when J_i has full column rank).
  // One decomposition's storage per thread: a search makes thousands of these.
  thread_local Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr;
  bool determined = false;
  if (rows >= joints && joints > 0) {
    qr.setThreshold(kRankThreshold);
    qr.compute(jacobian);
    determined = qr.rank() == joints;
  }
  // The cones first: friction_cone_generators checks the normal, μ and the side count.
  std::vector<Eigen::MatrixXd> cone;
  cone.reserve(contacts.size());
  int generators = 0;
  for (const Contact& c : contacts) {
    cone.push_back(friction_cone_generators(space, c.normal, c.friction, cones.sides, cones.approximation));
    generators += static_cast<int>(cone.back().cols());
  }
  FingerLpBlocks f(joints, rows, generators, wrench_dim(space), determined);
  f.block(B::Inertia) = inertia;
  f.block(B::GravityBasis) = gravity_basis;
  f.block(B::Jacobian) = jacobian;
  f.block(B::GraspTranspose) = grasp.transpose();
  for (size_t j = 0, column = 0; j < cone.size(); column += static_cast<size_t>(cone[j].cols()), ++j)
    f.block(B::Generators).block(d * static_cast<int>(j), static_cast<Eigen::Index>(column), d, cone[j].cols()) = cone[j];
  f.block(B::JacobianTGenerators).noalias() = jacobian.transpose() * f[B::Generators];
  f.block(B::GraspGenerators).noalias() = grasp * f[B::Generators];
  if (determined) {
    f.block(B::PseudoInverse) = qr.solve(Eigen::MatrixXd::Identity(rows, rows));
    if (rows > joints) {
      f.block(B::Residual).noalias() = -jacobian * f[B::PseudoInverse];
      f.block(B::Residual).diagonal().array() += 1.0;
    }
  }
  return f;
}

FingerLpBlocks finger_lp_blocks(Space space, const FingerState& finger, const Eigen::Vector3d& object_origin,
                                const ConeModel& cones) {
  return finger_lp_blocks(space, finger.inertia, finger.gravity_basis, finger.jacobian,
                          grasp_matrix(space, finger.contacts, object_origin), finger.contacts, cones);
}

void VertexLp::prepare(const GraspInstance& instance, const ConeModel& cones) {
  const int d = point_dim(instance.space);
  const int joints = instance.total_joints(), rows = d * static_cast<int>(instance.contacts.size());
  const int fingers = static_cast<int>(instance.joints.size());
  check::size(instance.J, rows, joints, "instance.J");
  check::size(instance.G, wrench_dim(instance.space), rows, "instance.G");
  check::size(instance.gravity_basis, joints, 3, "instance.gravity_basis");
  check::size(instance.object_inertia, wrench_dim(instance.space), wrench_dim(instance.space), "instance.object_inertia");
  // Each finger's slice of the instance: its contacts are a contiguous run, in finger order.
  std::vector<FingerLpBlocks> blocks;
  std::vector<const FingerLpBlocks*> pointers;
  blocks.reserve(static_cast<size_t>(fingers));
  size_t next = 0;
  int row = 0, joint = 0;
  for (int i = 0; i < fingers; ++i) {
    std::vector<Contact> own;
    for (; next < instance.contacts.size() && instance.contacts[next].finger == i; ++next)
      own.push_back(instance.contacts[next]);
    const int m = instance.joints[i], r = d * static_cast<int>(own.size());
    blocks.push_back(finger_lp_blocks(instance.space, instance.inertia.block(joint, joint, m, m),
                                      instance.gravity_basis.middleRows(joint, m), instance.J.block(row, joint, r, m),
                                      instance.G.middleCols(row, r), own, cones));
    row += r;
    joint += m;
  }
  if (next != instance.contacts.size())
    throw std::invalid_argument("instance.contacts: must be grouped by finger, in finger order, with finger indices 0.." +
                                std::to_string(fingers - 1));
  for (const FingerLpBlocks& b : blocks) pointers.push_back(&b);
  prepare(instance.space, pointers, instance.object_inertia, instance.torque_limits, instance.shared);
}

std::vector<SharedActuator> shared_actuators(const std::vector<Finger>& fingers,
                                             const std::vector<FingerCoupling>& couplings) {
  std::vector<int> first(fingers.size() + 1, 0);  // each finger's first joint in the grasp
  for (size_t i = 0; i < fingers.size(); ++i) first[i + 1] = first[i] + fingers[i].joints();
  std::vector<SharedActuator> out;
  for (const FingerCoupling& c : couplings)
    out.push_back({first[static_cast<size_t>(c.leader_finger)] + c.leader_joint,
                   first[static_cast<size_t>(c.follower_finger)] + c.follower_joint, c.multiplier});
  return out;
}

void VertexLp::prepare(Space space, const std::vector<const FingerLpBlocks*>& fingers,
                       const Eigen::MatrixXd& object_inertia, const Eigen::VectorXd& torque_limits,
                       const std::vector<SharedActuator>& shared) {
  if (fingers.empty()) throw std::invalid_argument("fingers: a grasp needs at least one finger");
  space_ = space;
  wrench_ = wrench_dim(space_);
  check::size(object_inertia, wrench_, wrench_, "object_inertia");
  finger_count_ = static_cast<int>(fingers.size());
  if (fingers_.size() < fingers.size()) fingers_.resize(fingers.size());
  place_.resize(fingers.size());
  joints_ = rows_kin_ = generators_ = free_joints_ = free_rows_ = 0;
  for (int i = 0; i < finger_count_; ++i) {
    const FingerLpBlocks& f = *fingers[i];
    if (f[B::GraspGenerators].rows() != wrench_ || f[B::GraspTranspose].cols() != wrench_)
      throw std::invalid_argument("fingers[" + std::to_string(i) + "]: LP blocks of another space");
    fingers_[i] = f;  // same-sized matrices reuse their storage
    Place& at = place_[i];
    at = Place{joints_, rows_kin_, generators_, -1, -1};
    if (!f.determined()) {
      at.free_joint = free_joints_;
      at.free_row = free_rows_;
      free_joints_ += f.joints();
      free_rows_ += f.rows();
    }
    joints_ += f.joints();
    rows_kin_ += f.rows();
    generators_ += f.generator_count();
  }
  object_inertia_ = object_inertia;
  J_decomposed_ = false;
  if (torque_limits.size() != 0) {
    check::size(torque_limits, joints_, "torque_limits");
    for (int k = 0; k < joints_; ++k)
      if (!(torque_limits[k] > 0.0 && torque_limits[k] < lp::kInfinity))
        throw std::invalid_argument("torque_limits[" + std::to_string(k) + "]: must be positive and finite (N m)");
  }

  // A shared actuator's joints, and which of them are the LP's variables (a determined finger's are not);
  // nothing to allocate for a hand without (the search prepares an LP per candidate and pose).
  std::vector<int> free_column;
  if (!shared.empty()) {
    free_column.assign(static_cast<size_t>(joints_), -1);
    for (int i = 0; i < finger_count_; ++i)
      if (place_[i].free_joint >= 0)
        for (int k = 0; k < fingers_[i].joints(); ++k) free_column[place_[i].joint + k] = place_[i].free_joint + k;
  }
  shared_ = shared;
  tie_rows_.assign(shared_.size(), -1);
  int ties = 0;
  for (size_t t = 0; t < shared_.size(); ++t) {
    const SharedActuator& a = shared_[t];
    if (a.leader < 0 || a.leader >= joints_ || a.follower < 0 || a.follower >= joints_ || a.leader == a.follower ||
        !std::isfinite(a.multiplier))
      throw std::invalid_argument("shared[" + std::to_string(t) + "]: expected two different joints of the grasp's " +
                                  std::to_string(joints_) + " and a finite multiplier");
    if (free_column[a.leader] >= 0 || free_column[a.follower] >= 0) tie_rows_[t] = ties++;
  }

  // min φ over (free q̈, λ, φ):  [J_free 0 0; 0 G E 0; T 0 0] x = b_eq,  ±[M_free Jᵀ E] x − φ ≤ ∓ held,
  // T the free q̈'s ties q̈_f − m q̈_l of the shared actuators, whose rows of τ are merged below.
  const int nq = free_joints_, nk = free_rows_;
  const int n = nq + generators_ + 1;
  const int phi = n - 1;
  problem_.c.setZero(n);
  problem_.c[phi] = 1.0;
  problem_.A_eq.setZero(nk + wrench_ + ties, n);
  problem_.b_eq.setZero(nk + wrench_ + ties);
  problem_.A_ub.setZero(2 * joints_, n);
  problem_.b_ub.setZero(2 * joints_);
  for (int i = 0; i < finger_count_; ++i) {
    const FingerLpBlocks& f = fingers_[i];
    const Place& at = place_[i];
    const int k = f.generator_count();
    problem_.A_eq.block(nk, nq + at.generator, wrench_, k) = f[B::GraspGenerators];
    problem_.A_ub.block(at.joint, nq + at.generator, f.joints(), k) = f[B::JacobianTGenerators];
    problem_.A_ub.block(joints_ + at.joint, nq + at.generator, f.joints(), k) = -f[B::JacobianTGenerators];
    if (f.determined()) continue;
    problem_.A_eq.block(at.free_row, at.free_joint, f.rows(), f.joints()) = f[B::Jacobian];
    problem_.A_ub.block(at.joint, at.free_joint, f.joints(), f.joints()) = f[B::Inertia];
    problem_.A_ub.block(joints_ + at.joint, at.free_joint, f.joints(), f.joints()) = -f[B::Inertia];
  }
  if (torque_limits.size() == 0) {
    problem_.A_ub.col(phi).setConstant(-1.0);
  } else {
    problem_.A_ub.col(phi).head(joints_) = -torque_limits;
    problem_.A_ub.col(phi).tail(joints_) = -torque_limits;
  }
  // A shared actuator: the leader's rows bound τ_l + m τ_f (with the leader's limit), the follower's bound nothing.
  for (size_t t = 0; t < shared_.size(); ++t) {
    const SharedActuator& a = shared_[t];
    for (int sign = 0; sign < 2; ++sign) {
      const int l = sign * joints_ + a.leader, f = sign * joints_ + a.follower;
      problem_.A_ub.row(l).head(phi) += a.multiplier * problem_.A_ub.row(f).head(phi);
      problem_.A_ub.row(f).setZero();
    }
    if (tie_rows_[t] < 0) continue;
    const int row = nk + wrench_ + tie_rows_[t];
    if (free_column[a.follower] >= 0) problem_.A_eq(row, free_column[a.follower]) += 1.0;
    if (free_column[a.leader] >= 0) problem_.A_eq(row, free_column[a.leader]) -= a.multiplier;
  }
  problem_.lower.setZero(n);
  problem_.lower.head(nq).setConstant(-lp::kInfinity);
  problem_.upper.setConstant(n, lp::kInfinity);
  kinematic_.resize(rows_kin_);
  gravity_torque_.resize(joints_);
  qdd_.resize(joints_);
  held_.resize(joints_);
  workspace_.clear();
  prepared_ = true;
  matrix_solved_ = false;
  last_optimal_ = false;
}

VertexStatus VertexLp::load_rhs(const Eigen::VectorXd& acceleration, const Eigen::VectorXd& wrench,
                                const Eigen::VectorXd& gravity) {
  if (!prepared_) throw std::invalid_argument("VertexLp: prepare() must be called before load_rhs()");
  check::size(acceleration, wrench_, "acceleration");
  check::size(wrench, wrench_, "wrench");
  check::finite(acceleration, "acceleration");
  check::finite(wrench, "wrench");
  const Eigen::Vector3d g = lift_point(gravity, "gravity");

  // Per finger: its rows of Gᵀ r̈_d and its gravity torque; a determined
  // finger's q̈ and the torque M_i q̈_i + g_r,i it takes (to the right-hand side).
  for (int i = 0; i < finger_count_; ++i) {
    const FingerLpBlocks& f = fingers_[i];
    const Place& at = place_[i];
    auto b = kinematic_.segment(at.row, f.rows());
    b.noalias() = f[B::GraspTranspose] * acceleration;
    auto g_r = gravity_torque_.segment(at.joint, f.joints());
    g_r.noalias() = f[B::GravityBasis] * g;
    auto held = held_.segment(at.joint, f.joints());
    held = g_r;
    auto qdd = qdd_.segment(at.joint, f.joints());
    if (!f.determined()) {
      problem_.b_eq.segment(at.free_row, f.rows()) = b;
      continue;
    }
    if (f[B::Residual].size() > 0 && (f[B::Residual] * b).norm() > kCompatibility * (1.0 + b.norm())) {
      return VertexStatus::KinematicallyIncompatible;
    }
    qdd.noalias() = f[B::PseudoInverse] * b;
    held.noalias() += f[B::Inertia] * qdd;
  }
  auto object_rows = problem_.b_eq.segment(free_rows_, wrench_);
  object_rows.noalias() = object_inertia_ * acceleration;
  object_rows += wrench;
  problem_.b_ub.head(joints_) = -held_;
  problem_.b_ub.tail(joints_) = held_;
  return shared_.empty() ? VertexStatus::Optimal : load_shared_rhs();
}

VertexStatus VertexLp::load_shared_rhs() {
  // Per shared actuator: the torque its joints hold already (a determined finger's), merged as A_ub's rows
  // were; the tie q̈_f − m q̈_l = 0 with a determined side's q̈ on the right, or checked when both are.
  std::vector<bool> determined(static_cast<size_t>(joints_), false);
  for (int i = 0; i < finger_count_; ++i)
    if (fingers_[i].determined())
      for (int k = 0; k < fingers_[i].joints(); ++k) determined[place_[i].joint + k] = true;
  for (size_t t = 0; t < shared_.size(); ++t) {
    const SharedActuator& a = shared_[t];
    const double held = held_[a.leader] + a.multiplier * held_[a.follower];
    problem_.b_ub[a.leader] = -held;
    problem_.b_ub[joints_ + a.leader] = held;
    problem_.b_ub[a.follower] = problem_.b_ub[joints_ + a.follower] = 0.0;
    const double known = (determined[a.leader] ? a.multiplier * qdd_[a.leader] : 0.0) -
                         (determined[a.follower] ? qdd_[a.follower] : 0.0);
    if (tie_rows_[t] >= 0) {
      problem_.b_eq[free_rows_ + wrench_ + tie_rows_[t]] = known;
    } else if (std::abs(known) > kCompatibility * (1.0 + std::abs(qdd_[a.leader]) + std::abs(qdd_[a.follower]))) {
      return VertexStatus::KinematicallyIncompatible;  // both determined, and they move apart
    }
  }
  return VertexStatus::Optimal;
}

VertexResult VertexLp::solve(const Eigen::VectorXd& acceleration, const Eigen::VectorXd& wrench,
                             const Eigen::VectorXd& gravity, double cutoff, VertexOutput output) {
  if (!prepared_) throw std::invalid_argument("VertexLp: prepare() must be called before solve()");
  VertexResult r;
  r.status = load_rhs(acceleration, wrench, gravity);
  if (r.status != VertexStatus::Optimal) return r;

  lp::Options options;
  options.cutoff = cutoff;
  options.rhs_only = matrix_solved_;  // only the right-hand side changed since the last solve
  options.duals = keep_duals_;
  lp::Solution s = lp::solve(problem_, workspace_, options);
  matrix_solved_ = true;
  last_optimal_ = false;
  r.iterations = s.iterations;
  switch (s.status) {
    case lp::Status::Optimal: {
      r.status = VertexStatus::Optimal;
      r.phi = s.objective;
      x_ = std::move(s.x);
      if (keep_duals_) duals_ = std::move(s.duals);
      last_optimal_ = true;
      if (output == VertexOutput::Full) form_output(r);
      return r;
    }
    case lp::Status::CutOff:
      r.status = VertexStatus::CutOff;
      r.phi = s.objective;
      return r;
    case lp::Status::Infeasible: {
      if (!J_decomposed_) {
        std::vector<Eigen::MatrixXd> blocks;
        for (int i = 0; i < finger_count_; ++i) blocks.push_back(fingers_[i][B::Jacobian]);
        J_ = block_diagonal(blocks);
        J_cod_.compute(J_);
        J_decomposed_ = true;
      }
      const Eigen::VectorXd residual = J_ * J_cod_.solve(kinematic_) - kinematic_;
      r.status = residual.norm() > kKinematicResidual * (1.0 + kinematic_.norm())
                     ? VertexStatus::KinematicallyIncompatible
                     : VertexStatus::NoEquilibrium;
      return r;
    }
    default:
      // φ is bounded below by 0 and the LP is never unbounded; an iteration
      // limit is a solver failure, reported as such rather than as a value.
      throw std::runtime_error(std::string("Subproblem 2: simplex ended with status ") + lp::to_string(s.status));
  }
}

void VertexLp::complete(VertexResult& r) const {
  if (!last_optimal_ || r.status != VertexStatus::Optimal)
    throw std::logic_error("VertexLp::complete: the last solve was not optimal");
  form_output(r);
}

void VertexLp::canonicalize(VertexResult& r) {
  if (!last_optimal_ || r.status != VertexStatus::Optimal)
    throw std::logic_error("VertexLp::canonicalize: the last solve was not optimal");
  // The LP's variables x (free q̈, λ, φ) and one s_k ≥ |τ_k| / τ_max,k per joint: min Σ s_k with φ held at its
  // optimum (and a round-off's room). Row k of A_ub is τ_k − τ_max,k φ ≤ 0 with τ_k = A_ub(k, :φ) x − b_ub(k).
  const lp::Problem& p = problem_;
  const int n = static_cast<int>(p.c.size()), phi = n - 1, J = joints_;
  lp::Problem q;
  q.c.setZero(n + J);
  q.c.tail(J).setOnes();
  q.A_eq.setZero(p.A_eq.rows(), n + J);
  q.A_eq.leftCols(n) = p.A_eq;
  q.b_eq = p.b_eq;
  q.A_ub.setZero(4 * J, n + J);
  q.A_ub.topLeftCorner(2 * J, n) = p.A_ub;
  q.b_ub.setZero(4 * J);
  q.b_ub.head(2 * J) = p.b_ub;
  for (int sign = 0; sign < 2; ++sign)  // ±τ_k / τ_max,k − s_k ≤ 0
    for (int k = 0; k < J; ++k) {
      const int from = sign * J + k, row = 2 * J + from;
      const double limit = -p.A_ub(from, phi);  // τ_max,k (1 without limits); 0: a shared actuator's follower
      if (limit == 0.0) {
        q.A_ub(row, n + k) = -1.0;  // s_k ≥ 0 only: the follower's torque is in its leader's
        continue;
      }
      q.A_ub.row(row).head(phi) = p.A_ub.row(from).head(phi) / limit;
      q.A_ub(row, n + k) = -1.0;
      q.b_ub(row) = p.b_ub(from) / limit;
    }
  q.lower.setZero(n + J);
  q.lower.head(n) = p.lower;
  q.upper.setConstant(n + J, lp::kInfinity);
  q.upper.head(n) = p.upper;
  q.upper(phi) = r.phi + 1e-12 * std::max(1e-3, std::abs(r.phi));  // round-off's room, below what the tie rule sees
  lp::Workspace scratch;
  lp::Solution s = lp::solve(q, scratch, lp::Options{});
  if (s.status != lp::Status::Optimal) return;
  const Eigen::VectorXd simplex = x_;  // last_solution() stays the solve's own (refine.hpp reads it)
  x_ = s.x.head(n);
  form_output(r);
  x_ = simplex;
}

void VertexLp::form_output(VertexResult& r) const {
  const int nq = free_joints_;
  r.qdd.resize(joints_);
  r.force.resize(rows_kin_);
  r.tau.resize(joints_);
  for (int i = 0; i < finger_count_; ++i) {
    const FingerLpBlocks& f = fingers_[i];
    const Place& at = place_[i];
    const auto lambda = x_.segment(nq + at.generator, f.generator_count());
    auto qdd = r.qdd.segment(at.joint, f.joints());
    if (f.determined())
      qdd = qdd_.segment(at.joint, f.joints());
    else
      qdd = x_.segment(at.free_joint, f.joints());
    r.force.segment(at.row, f.rows()).noalias() = f[B::Generators] * lambda;
    // τ_i = M_i q̈_i + g_r,i + J_iᵀ E_i λ_i
    auto tau = r.tau.segment(at.joint, f.joints());
    tau = gravity_torque_.segment(at.joint, f.joints());
    tau.noalias() += f[B::Inertia] * qdd;
    tau.noalias() += f[B::JacobianTGenerators] * lambda;
  }
}

VertexResult solve_vertex(const GraspInstance& instance, const Eigen::VectorXd& acceleration,
                          const Eigen::VectorXd& wrench, const Eigen::VectorXd& gravity, const ConeModel& cones,
                          double cutoff) {
  VertexLp lp;
  lp.prepare(instance, cones);
  return lp.solve(acceleration, wrench, gravity, cutoff);
}

}  // namespace graspopt
