#include "graspopt/subproblem2.hpp"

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
  g.object_inertia = object_mass_matrix(object, space);
  return g;
}

void VertexLp::prepare(const GraspInstance& instance, const ConeModel& cones) {
  space_ = instance.space;
  const int d = point_dim(space_);
  joints_ = instance.total_joints();
  wrench_ = wrench_dim(space_);
  rows_kin_ = d * static_cast<int>(instance.contacts.size());
  check::size(instance.J, rows_kin_, joints_, "instance.J");
  check::size(instance.G, wrench_, rows_kin_, "instance.G");
  check::size(instance.gravity_basis, joints_, 3, "instance.gravity_basis");
  check::size(instance.object_inertia, wrench_, wrench_, "instance.object_inertia");

  std::vector<Eigen::MatrixXd> blocks;
  for (const Contact& c : instance.contacts)
    blocks.push_back(friction_cone_generators(space_, c.normal, c.friction, cones.sides, cones.approximation));
  generators_E_ = block_diagonal(blocks);
  generators_ = static_cast<int>(generators_E_.cols());
  G_t_ = instance.G.transpose();
  object_inertia_ = instance.object_inertia;
  gravity_basis_ = instance.gravity_basis;
  inertia_ = instance.inertia;
  J_ = instance.J;
  J_decomposed_ = false;  // decomposed only to name why an LP is infeasible

  // Fingers whose q̈ the acceleration fixes, and what the LP keeps.
  determined_.clear();
  free_joints_.clear();
  free_rows_.clear();
  int row = 0, joint = 0;
  std::vector<int> contacts_of(instance.joints.size(), 0);
  for (const Contact& c : instance.contacts) ++contacts_of[c.finger];
  for (size_t i = 0; i < instance.joints.size(); ++i) {
    const int rows = d * contacts_of[i], joints = instance.joints[i];
    bool determined = false;
    if (rows >= joints && joints > 0) {
      const Eigen::MatrixXd Ji = instance.J.block(row, joint, rows, joints);
      Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod;
      cod.setThreshold(kRankThreshold);
      cod.compute(Ji);
      if (cod.rank() == joints) {
        Determined f{row, rows, joint, joints, cod.pseudoInverse(), {}};
        if (rows > joints) f.residual = Eigen::MatrixXd::Identity(rows, rows) - Ji * f.pseudo_inverse;
        determined_.push_back(std::move(f));
        determined = true;
      }
    }
    if (!determined) {
      for (int k = 0; k < joints; ++k) free_joints_.push_back(joint + k);
      for (int k = 0; k < rows; ++k) free_rows_.push_back(row + k);
    }
    row += rows;
    joint += joints;
  }
  const Eigen::MatrixXd J_free = select_columns(select_rows(instance.J, free_rows_), free_joints_);
  const Eigen::MatrixXd M_free = select_columns(instance.inertia, free_joints_);
  const int nq = static_cast<int>(free_joints_.size()), nk = static_cast<int>(free_rows_.size());

  const int n = nq + generators_ + 1;  // free q̈, λ, φ
  const int phi = n - 1;
  problem_.c = Eigen::VectorXd::Zero(n);
  problem_.c[phi] = 1.0;
  problem_.A_eq = Eigen::MatrixXd::Zero(nk + wrench_, n);
  problem_.A_eq.topLeftCorner(nk, nq) = J_free;
  problem_.A_eq.block(nk, nq, wrench_, generators_) = instance.G * generators_E_;
  problem_.b_eq = Eigen::VectorXd::Zero(nk + wrench_);
  const Eigen::MatrixXd JtE = instance.J.transpose() * generators_E_;
  problem_.A_ub = Eigen::MatrixXd::Zero(2 * joints_, n);
  problem_.A_ub.topLeftCorner(joints_, nq) = M_free;
  problem_.A_ub.block(0, nq, joints_, generators_) = JtE;
  problem_.A_ub.bottomLeftCorner(joints_, nq) = -M_free;
  problem_.A_ub.block(joints_, nq, joints_, generators_) = -JtE;
  problem_.A_ub.col(phi).setConstant(-1.0);
  problem_.b_ub = Eigen::VectorXd::Zero(2 * joints_);
  problem_.lower = Eigen::VectorXd::Zero(n);
  problem_.lower.head(nq).setConstant(-lp::kInfinity);
  problem_.upper = Eigen::VectorXd::Constant(n, lp::kInfinity);
  workspace_.clear();
  prepared_ = true;
  matrix_solved_ = false;
}

VertexResult VertexLp::solve(const Eigen::VectorXd& acceleration, const Eigen::VectorXd& wrench,
                             const Eigen::VectorXd& gravity, double cutoff) {
  if (!prepared_) throw std::invalid_argument("VertexLp: prepare() must be called before solve()");
  check::size(acceleration, wrench_, "acceleration");
  check::size(wrench, wrench_, "wrench");
  check::finite(acceleration, "acceleration");
  check::finite(wrench, "wrench");
  const Eigen::Vector3d g = lift_point(gravity, "gravity");

  const Eigen::VectorXd kinematic = G_t_ * acceleration;
  const Eigen::VectorXd g_r = gravity_basis_ * g;
  VertexResult r;
  // The determined fingers' q̈, and the torque M_i q̈_i it takes (moved to the right-hand side).
  Eigen::VectorXd qdd = Eigen::VectorXd::Zero(joints_), held = g_r;
  for (const Determined& f : determined_) {
    const auto b = kinematic.segment(f.row, f.rows);
    if (f.residual.size() > 0 && (f.residual * b).norm() > kCompatibility * (1.0 + b.norm())) {
      r.status = VertexStatus::KinematicallyIncompatible;
      return r;
    }
    qdd.segment(f.joint, f.joints) = f.pseudo_inverse * b;
    held.segment(f.joint, f.joints) += inertia_.block(f.joint, f.joint, f.joints, f.joints) * qdd.segment(f.joint, f.joints);
  }
  const int nk = static_cast<int>(free_rows_.size()), nq = static_cast<int>(free_joints_.size());
  for (int k = 0; k < nk; ++k) problem_.b_eq[k] = kinematic[free_rows_[k]];
  problem_.b_eq.tail(wrench_) = object_inertia_ * acceleration + wrench;
  problem_.b_ub.head(joints_) = -held;
  problem_.b_ub.tail(joints_) = held;

  lp::Options options;
  options.cutoff = cutoff;
  options.rhs_only = matrix_solved_;  // only the right-hand side changed since the last solve
  const lp::Solution s = lp::solve(problem_, workspace_, options);
  matrix_solved_ = true;
  r.iterations = s.iterations;
  switch (s.status) {
    case lp::Status::Optimal: {
      r.status = VertexStatus::Optimal;
      r.phi = s.objective;
      for (int k = 0; k < nq; ++k) qdd[free_joints_[k]] = s.x[k];
      r.qdd = qdd;
      r.force = generators_E_ * s.x.segment(nq, generators_);
      r.tau = inertia_ * r.qdd + g_r + J_.transpose() * r.force;
      return r;
    }
    case lp::Status::CutOff:
      r.status = VertexStatus::CutOff;
      r.phi = s.objective;
      return r;
    case lp::Status::Infeasible: {
      if (!J_decomposed_) {
        J_cod_.compute(J_);
        J_decomposed_ = true;
      }
      const Eigen::VectorXd residual = J_ * J_cod_.solve(kinematic) - kinematic;
      r.status = residual.norm() > kKinematicResidual * (1.0 + kinematic.norm())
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

VertexResult solve_vertex(const GraspInstance& instance, const Eigen::VectorXd& acceleration,
                          const Eigen::VectorXd& wrench, const Eigen::VectorXd& gravity, const ConeModel& cones,
                          double cutoff) {
  VertexLp lp;
  lp.prepare(instance, cones);
  return lp.solve(acceleration, wrench, gravity, cutoff);
}

}  // namespace graspopt
