#include "graspopt/general_ik.hpp"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace graspopt {
namespace {

// A planar finger's target this far off its plane is unreachable (m), as in the closed form.
constexpr double kPlaneTolerance = 1e-9;
// A start that ends with ‖Jᵀ r̂‖ below this (m, the rate the error can still
// fall) has settled at a stationary point of the error: a local minimum.
constexpr double kStationary = 1e-7;
// The solver squares distances (½‖p(q) − target‖²): beyond this (m) they would overflow a
// double, and a point or target this far is refused as unreachable (issue 24: a point at
// 1e155 m came back "ok" with NaN angles).
constexpr double kMaxDistance = 1e150;

Eigen::Vector3d from_kdl(const KDL::Vector& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

double radical_inverse(int i, int base) {
  double f = 1.0, r = 0.0;
  for (; i > 0; i /= base) f /= base, r += f * (i % base);
  return r;
}

// The search box of a joint: its limits, or [−π, π] where unbounded (a
// half-bounded joint: 2π from its bound).
void box(double lower, double upper, double& lo, double& hi) {
  lo = std::isfinite(lower) ? lower : (std::isfinite(upper) ? upper - 2.0 * kPi : -kPi);
  hi = std::isfinite(upper) ? upper : lo + 2.0 * kPi;
}

// FK and the point Jacobian, made per call so that GeneralIk stays immutable.
// x is the finger's independent joints; a coupled finger's chain sees C x + c0.
struct Eval {
  const Finger& finger;
  KDL::Chain chain;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac;
  KDL::JntArray q;
  KDL::Jacobian J;
  Eigen::Vector3d point, target;
  int dims;  // 3, or 2 (x, y) for a planar finger
  int evaluations = 0;

  Eval(const Finger& f, const Eigen::Vector3d& pt, const Eigen::Vector3d& t, int d)
      : finger(f), chain(f.chain()), fk(chain), jac(chain), q(chain.getNrOfJoints()), J(chain.getNrOfJoints()),
        point(pt), target(t), dims(d) {}
  Eval(const Eval&) = delete;

  // r = p(q) − target (first `dims` rows); Jr its Jacobian when not null.
  Eigen::Vector3d residual(const double* x, Eigen::MatrixXd* Jr) {
    ++evaluations;
    if (finger.coupled())
      q.data = finger.coupling() * Eigen::Map<const Eigen::VectorXd>(x, finger.joints()) + finger.coupling_offset();
    else
      for (unsigned k = 0; k < q.rows(); ++k) q(k) = x[k];
    KDL::Frame F;
    fk.JntToCart(q, F);
    const KDL::Vector offset = F.M * KDL::Vector(point.x(), point.y(), point.z());
    Eigen::Vector3d r = from_kdl(F.p + offset) - target;
    if (Jr) {
      jac.JntToJac(q, J);
      J.changeRefPoint(offset);
      if (finger.coupled())
        *Jr = J.data.topRows(dims) * finger.coupling();
      else
        *Jr = J.data.topRows(dims);
    }
    if (dims == 2) r.z() = 0.0;
    return r;
  }
  double error(const Eigen::VectorXd& x) { return residual(x.data(), nullptr).norm(); }
};

struct Phase2Data {
  Eval* eval;
  const Eigen::VectorXd* rest;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto& e = *static_cast<Eval*>(data);
  Eigen::MatrixXd Jr;
  const Eigen::Vector3d r = e.residual(x, grad ? &Jr : nullptr);
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = Jr.transpose() * r.head(e.dims);
  return 0.5 * r.squaredNorm();
}

// Of solutions that meet the target outside the limits, the one whose worst
// joint is least outside (each joint wrapped by 2π nearest the middle, so a
// turn is never counted as a violation): what a user needs to move a limit.
void least_outside(const Finger& finger, const std::vector<Eigen::VectorXd>& solutions, const Eigen::VectorXd& lower,
                   const Eigen::VectorXd& upper, const Eigen::VectorXd& mid, GeneralIkResult& out) {
  for (Eigen::VectorXd x : solutions) {
    int worst = -1;
    double by = 0.0;
    for (Eigen::Index k = 0; k < x.size(); ++k) {
      if (finger.periodic(static_cast<int>(k)) && std::isfinite(lower[k]) && std::isfinite(upper[k]))
        x[k] -= 2.0 * kPi * std::round((x[k] - mid[k]) / (2.0 * kPi));
      const double excess = std::max(lower[k] - x[k], x[k] - upper[k]);
      if (excess > by) worst = static_cast<int>(k), by = excess;
    }
    if (worst >= 0 && (out.outside_joint < 0 || by < out.outside_by))
      out.outside_q = x, out.outside_joint = worst, out.outside_by = by;
  }
}

double rest_distance(unsigned n, const double* x, double* grad, void* data) {
  auto& d = *static_cast<Phase2Data*>(data);
  const Eigen::Map<const Eigen::VectorXd> q(x, n);
  const Eigen::VectorXd dq = q - *d.rest;
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = dq;
  return 0.5 * dq.squaredNorm();
}

void on_target(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  auto& e = *static_cast<Phase2Data*>(data)->eval;
  Eigen::MatrixXd Jr;
  const Eigen::Vector3d r = e.residual(x, grad ? &Jr : nullptr);
  for (unsigned i = 0; i < m; ++i) result[i] = r[i];
  if (grad)  // m × n, row-major
    for (unsigned i = 0; i < m; ++i)
      for (unsigned k = 0; k < n; ++k) grad[i * n + k] = Jr(i, k);
}

// NLopt throws for roundoff and the like: the point reached so far still counts.
void run(nlopt::opt& opt, Eigen::VectorXd& x) {
  std::vector<double> v(x.data(), x.data() + x.size());
  double f = 0.0;
  try {
    opt.optimize(v, f);
  } catch (const std::exception&) {
    // v holds the last point NLopt accepted.
  }
  x = Eigen::Map<const Eigen::VectorXd>(v.data(), x.size());
}

std::vector<double> as_vector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

const char* to_string(IkSolver solver) { return solver == IkSolver::Slsqp ? "slsqp" : "lma"; }

struct GeneralIk::Impl {
  Finger finger;
  IkOptions options;
  int dims;
  Eigen::VectorXd lower, upper, mid;
  std::vector<Eigen::VectorXd> starts;
  double reach_links;  // Σ |joint k → joint k+1| + |last joint → tip frame|: the reach without the point

  Impl(const Finger& f, const IkOptions& o) : finger(f), options(o), dims(f.planar() ? 2 : 3) {
    if (o.starts < 1) throw std::invalid_argument("options.starts: expected at least 1");
    if (o.more_starts < 0) throw std::invalid_argument("options.more_starts: expected at least 0");
    if (!(o.tolerance > 0.0)) throw std::invalid_argument("options.tolerance: must be positive");
    if (o.max_evaluations < 1) throw std::invalid_argument("options.max_evaluations: expected at least 1");
    const int n = f.joints();
    lower = f.lower_limits(), upper = f.upper_limits();
    mid.resize(n);
    Eigen::VectorXd lo(n), hi(n);
    for (int k = 0; k < n; ++k) {
      box(lower[k], upper[k], lo[k], hi[k]);
      mid[k] = std::isfinite(lower[k]) || std::isfinite(upper[k]) ? 0.5 * (lo[k] + hi[k]) : 0.0;
    }
    static const int primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
    starts.push_back(mid);
    for (int i = 1; i < o.starts + o.more_starts; ++i) {
      Eigen::VectorXd s(n);
      for (int k = 0; k < n; ++k) s[k] = lo[k] + (hi[k] - lo[k]) * radical_inverse(i, primes[k % 16]);
      starts.push_back(s);
    }
    reach_links = reach(f);  // a prismatic joint's travel included
  }

  // Phase 1 from `x`: the error down to the tolerance, within `lo`..`hi`.
  void descend(Eval& e, Eigen::VectorXd& x, const std::vector<double>& lo, const std::vector<double>& hi) const {
    const int n = finger.joints();
    // KDL's LMA solves for every segment's joint on its own: a coupled finger takes SLSQP.
    if (options.solver == IkSolver::Lma && !finger.coupled()) {
      descend_lma(e, x, lo, hi);
      return;
    }
    nlopt::opt opt(nlopt::LD_SLSQP, n);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(objective, &e);
    opt.set_stopval(0.5 * std::pow(0.01 * options.tolerance, 2));
    opt.set_xtol_abs(1e-15);
    opt.set_ftol_abs(1e-30);
    opt.set_maxeval(options.max_evaluations);
    run(opt, x);
  }

  // KDL's LMA on position only; its answer clamped into the limits and
  // solved again from there, a few times.
  void descend_lma(Eval& e, Eigen::VectorXd& x, const std::vector<double>& lo, const std::vector<double>& hi) const {
    KDL::Chain c;
    const int n = finger.joints();
    for (int k = 0; k < n; ++k) {
      const KDL::Segment& s = e.chain.getSegment(k);
      const KDL::Frame tip = k + 1 < n ? s.getFrameToTip()
                                       : s.getFrameToTip() * KDL::Frame(KDL::Vector(e.point.x(), e.point.y(), e.point.z()));
      c.addSegment(KDL::Segment(s.getName(), s.getJoint(), tip, s.getInertia()));
    }
    Eigen::Matrix<double, 6, 1> L;
    L << 1, 1, 1, 0, 0, 0;
    KDL::ChainIkSolverPos_LMA lma(c, L, 0.01 * options.tolerance, options.max_evaluations, 1e-15);
    KDL::JntArray qi(n), qo(n);
    const KDL::Frame goal(KDL::Vector(e.target.x(), e.target.y(), e.target.z()));
    qi.data = x;
    for (int round = 0; round < 4; ++round) {
      lma.CartToJnt(qi, goal, qo);
      bool clamped = false;
      for (int k = 0; k < n; ++k) {
        const double v = std::min(std::max(qo(k), lo[k]), hi[k]);
        clamped = clamped || v != qo(k);
        qo(k) = v;
      }
      qi = qo;
      if (!clamped) break;
    }
    x = qo.data;
  }

  // Phase 2 (redundant fingers): nearest to q_rest on the target, then phase 1 again to polish.
  void nearest_to_rest(Eval& e, Eigen::VectorXd& x, const Eigen::VectorXd& rest) const {
    const int n = finger.joints();
    nlopt::opt opt(nlopt::LD_SLSQP, n);
    opt.set_lower_bounds(as_vector(lower));
    opt.set_upper_bounds(as_vector(upper));
    Phase2Data d{&e, &rest};
    opt.set_min_objective(rest_distance, &d);
    opt.add_equality_mconstraint(on_target, &d, std::vector<double>(dims, 0.01 * options.tolerance));
    opt.set_xtol_abs(1e-13);
    opt.set_maxeval(options.max_evaluations);
    Eigen::VectorXd y = x;
    run(opt, y);
    descend(e, y, as_vector(lower), as_vector(upper));
    // SLSQP stops ~1e-6 rad short of optimal; finish with tangent steps
    // (q − q_rest projected on J's null space), each put back on the target.
    for (int it = 0; it < 10; ++it) {
      Eigen::MatrixXd Jr;
      e.residual(y.data(), &Jr);
      const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n) - Jr.completeOrthogonalDecomposition().pseudoInverse() * Jr;
      const Eigen::VectorXd step = -P * (y - rest);
      if (step.norm() <= 1e-13) break;
      bool moved = false;
      for (double alpha = 1.0; alpha >= 1.0 / 16 && !moved; alpha /= 2) {  // backtracking: the set curves
        Eigen::VectorXd z = (y + alpha * step).cwiseMax(lower).cwiseMin(upper);
        descend(e, z, as_vector(lower), as_vector(upper));
        if (e.error(z) <= options.tolerance && (z - rest).norm() < (y - rest).norm()) y = z, moved = true;
      }
      if (!moved) break;
    }
    // Keep the move only if it still meets the target and is nearer the rest.
    if (e.error(y) <= options.tolerance && finger.within_limits(y, 0.0) && (y - rest).norm() < (x - rest).norm())
      x = y;
  }

  bool stationary(Eval& e, const Eigen::VectorXd& x) const {
    Eigen::MatrixXd Jr;
    const Eigen::Vector3d r = e.residual(x.data(), &Jr);
    return (Jr.transpose() * r.head(dims)).norm() <= kStationary * r.norm();
  }

  GeneralIkResult solve(const Eigen::Vector3d& point, const Eigen::Vector3d& target,
                        const std::optional<Eigen::VectorXd>& q_rest) const {
    check::finite(point, "point");
    check::finite(target, "target");
    const int n = finger.joints();
    Eigen::VectorXd rest = mid;
    if (q_rest) {
      check::size(*q_rest, n, "q_rest");
      check::finite(*q_rest, "q_rest");
      rest = *q_rest;
    }
    GeneralIkResult result;
    std::ostringstream why;
    if (dims == 2 && std::abs(target.z() - point.z()) > kPlaneTolerance) {
      result.status = IkStatus::Unreachable;
      why << "target is " << std::abs(target.z() - point.z()) << " m off the planar finger's plane";
      result.reason = why.str();
      return result;
    }
    const double offset = point.stableNorm();  // stableNorm: 1e155 m is 1e155 m, not inf
    if (!(offset <= kMaxDistance)) {
      result.status = IkStatus::Unreachable;
      why << "the point is " << offset << " m from the tip link's origin, beyond the " << kMaxDistance
          << " m within which the solver's squared distances stay finite";
      result.reason = why.str();
      return result;
    }
    const double reach = reach_links + offset;
    const double distance = dims == 2 ? target.head<2>().stableNorm() : target.stableNorm();
    if (!(distance <= reach + options.tolerance)) {
      result.status = IkStatus::Unreachable;
      result.error = distance - reach;
      why << "target is " << distance << " m from the first joint, beyond the finger's reach of " << reach << " m";
      result.reason = why.str();
      return result;
    }

    Eval e(finger, point, target, dims);
    // A rest posture on the target is the rule's answer itself (distance 0): a pose's IK seeded by
    // the finger's configuration at B_r gives B_r's own where the target is B_r's.
    if (q_rest && finger.within_limits(rest, 0.0) && e.error(rest) <= options.tolerance) {
      result.status = IkStatus::Ok;
      result.q = rest;
      result.error = e.error(rest);
      return result;
    }
    const bool redundant = n > dims;
    const auto lo = as_vector(lower), hi = as_vector(upper);
    double best_error = kInf;
    // A start's local solution within the limits, offered to the rule.
    auto offer = [&](Eigen::VectorXd x, int index) {
      descend(e, x, lo, hi);
      x = x.cwiseMax(lower).cwiseMin(upper);  // exactly within: the solvers keep to the bounds up to rounding
      const double err = e.error(x);
      best_error = std::min(best_error, err);
      if (!(err <= options.tolerance) || !x.allFinite()) return;  // NaN is never on target
      if (redundant && options.solver == IkSolver::Slsqp) nearest_to_rest(e, x, rest);
      // The redundancy rule (and, for a non-redundant finger, the choice
      // among its branches): nearest q_rest; the earlier start on a tie.
      if (result.status != IkStatus::Ok || (x - rest).norm() < (result.q - rest).norm() - 1e-12) {
        result.status = IkStatus::Ok;
        result.q = x;
        result.error = e.error(x);
        result.start = index;
      }
    };
    const size_t first = static_cast<size_t>(options.starts);
    for (size_t i = 0; i < first; ++i) offer(starts[i], static_cast<int>(i));
    for (size_t i = first; i < starts.size() && result.status != IkStatus::Ok; ++i) offer(starts[i], static_cast<int>(i));
    if (result.status == IkStatus::Ok) return result;

    // Nothing within the limits from the fixed starts: solve without them.
    // Each solution found is wrapped by 2π and clamped into the limits and
    // offered as a further start (in the same order), since a bounded descent
    // can stall on a bound next to a solution; if none of those reaches the
    // target within the limits, the target is reachable only outside them.
    const std::vector<double> free_lo(n, -kInf), free_hi(n, kInf);
    bool all_stationary = true;
    double free_error = kInf;
    std::vector<Eigen::VectorXd> outside;
    for (size_t i = 0; i < first; ++i) {
      Eigen::VectorXd x = starts[i];
      descend(e, x, free_lo, free_hi);
      free_error = std::min(free_error, e.error(x));
      if (e.error(x) <= options.tolerance && x.allFinite())
        outside.push_back(x);
      else
        all_stationary = all_stationary && stationary(e, x);
    }
    for (size_t i = 0; i < outside.size(); ++i) {
      Eigen::VectorXd x = outside[i];
      for (int k = 0; k < n; ++k) {
        if (!finger.periodic(k) || !std::isfinite(lower[k]) || !std::isfinite(upper[k])) continue;
        x[k] -= 2.0 * kPi * std::round((x[k] - mid[k]) / (2.0 * kPi));  // nearest the middle
      }
      offer(x, static_cast<int>(starts.size() + i));
    }
    if (result.status == IkStatus::Ok) return result;
    if (!outside.empty()) {
      result.status = IkStatus::OutsideLimits;
      result.error = best_error;
      least_outside(finger, outside, lower, upper, mid, result);
      why << "reachable only outside the joint limits";
      if (result.outside_joint >= 0)
        why << ": at best joint " << result.outside_joint << " by " << result.outside_by
            << (finger.joint_kinds()[static_cast<size_t>(result.outside_joint)] == JointKind::Prismatic ? " m" : " rad")
            << " (q = " << result.outside_q.transpose() << ")";
      why << "; within them the error stays " << best_error << " m";
      result.reason = why.str();
      return result;
    }
    result.error = std::min(best_error, free_error);
    if (all_stationary) {
      result.status = IkStatus::Unreachable;
      why << "every start settles " << result.error << " m or more from the target, at a stationary point of the error";
    } else {
      result.status = IkStatus::NoConvergence;
      why << "no start converged within " << options.max_evaluations << " evaluations; least error " << result.error
          << " m";
    }
    result.reason = why.str();
    return result;
  }
};

GeneralIk::GeneralIk(const Finger& finger, IkOptions options)
    : impl_(std::make_shared<const Impl>(finger, options)) {}
GeneralIk::~GeneralIk() = default;
GeneralIk::GeneralIk(const GeneralIk&) = default;
GeneralIk& GeneralIk::operator=(const GeneralIk&) = default;
GeneralIk::GeneralIk(GeneralIk&&) noexcept = default;
GeneralIk& GeneralIk::operator=(GeneralIk&&) noexcept = default;

Pose GeneralIk::finger_frame(const Pose& base) const { return (base * impl_->finger.mount()).inverse(); }
int GeneralIk::redundancy() const { return impl_->finger.joints() - impl_->dims; }
const IkOptions& GeneralIk::options() const { return impl_->options; }

GeneralIkResult GeneralIk::solve_local(const Eigen::Vector3d& point, const Eigen::Vector3d& target,
                                       const std::optional<Eigen::VectorXd>& q_rest) const {
  return impl_->solve(point, target, q_rest);
}

GeneralIkResult GeneralIk::solve(const Pose& base, const Eigen::Vector3d& point, const Eigen::Vector3d& target,
                                 const std::optional<Eigen::VectorXd>& q_rest) const {
  check::finite(target, "target");
  const Eigen::Vector3d local = finger_frame(base) * target;
  if (!local.allFinite()) {  // a finite target can overflow when moved into the finger's frame
    GeneralIkResult result;
    result.status = IkStatus::Unreachable;
    result.error = kInf;
    result.reason = "target is beyond the range of a double in the finger's frame";
    return result;
  }
  return impl_->solve(point, local, q_rest);
}

GeneralIkResult inverse_kinematics(const Finger& finger, const Pose& base, const Eigen::Vector3d& point,
                                   const Eigen::Vector3d& target, const std::optional<Eigen::VectorXd>& q_rest,
                                   const IkOptions& options) {
  return GeneralIk(finger, options).solve(base, point, target, q_rest);
}

PlanarFingerIk::PlanarFingerIk(const Finger& finger) : mount_(finger.mount()) {
  if (!finger.planar()) throw std::invalid_argument("finger: planar step 1 needs a planar finger");
  if (finger.joints() == 2)
    two_link_.emplace(finger);
  else
    general_.emplace(finger);
}

IkStatus PlanarFingerIk::solve_local(const Eigen::Vector3d& target, StepQ& q) const {
  if (two_link_) {
    Eigen::Vector2d q2;
    const IkStatus status = two_link_->solve_local(target, q2);
    if (status == IkStatus::Ok) q = q2;
    return status;
  }
  const GeneralIkResult r = general_->solve_local(Eigen::Vector3d::Zero(), target);
  if (r.status == IkStatus::Ok) q = r.q;
  return r.status;
}

}  // namespace graspopt
