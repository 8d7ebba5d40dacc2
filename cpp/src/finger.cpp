#include "graspopt/finger.hpp"

#include "graspopt/errors.hpp"

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace graspopt {
namespace {

KDL::Vector to_kdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }
Eigen::Vector3d from_kdl(const KDL::Vector& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

std::string link_name(int k, const std::string& field) {
  std::ostringstream s;
  s << "links[" << k << "]." << field;
  return s.str();
}

void validate_link(Link& link, int k) {
  check::bounded(link.axis, link_name(k, "axis"));
  check::bounded(link.tip, link_name(k, "tip"));
  check::bounded(link.com, link_name(k, "com"));
  check::bounded(link.inertia, link_name(k, "inertia"));
  check::bounded(link.lower, link_name(k, "lower"));
  check::bounded(link.upper, link_name(k, "upper"));
  check::non_negative(link.radius, link_name(k, "radius"));
  check::bounded(link.radius, link_name(k, "radius"));
  if (link.axis.norm() < 1e-12) throw FieldError(link_name(k, "axis"), "must not be zero");
  link.axis.normalize();
  if (!(link.tip.norm() > 0.0))
    throw FieldError(link_name(k, "tip"), "link length must be positive");
  check::positive(link.mass, link_name(k, "mass"));
  check::bounded(link.mass, link_name(k, "mass"));
  if (!(link.torque_limit > 0.0))  // +inf (none) passes; NaN does not
    throw FieldError(link_name(k, "torque_limit"), "must be positive (N m), or +inf for none");
  if (link.lower > link.upper) {
    std::ostringstream msg;
    msg << "joint limits inverted (lower " << link.lower << " > upper " << link.upper << ")";
    throw FieldError(link_name(k, "lower"), msg.str());
  }
  if ((link.inertia - link.inertia.transpose()).norm() > 1e-12 * (1.0 + link.inertia.norm()))
    throw FieldError(link_name(k, "inertia"), "must be symmetric");
  if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(link.inertia).eigenvalues().minCoeff() < -1e-15)
    throw FieldError(link_name(k, "inertia"), "must be positive semi-definite");
}

bool is_planar(const std::vector<Link>& links, const Pose& mount) {
  const double tol = 1e-12;
  if (std::abs(mount.translation().z()) > tol) return false;
  if ((mount.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm() > tol) return false;
  for (const Link& l : links) {
    if ((l.axis - Eigen::Vector3d::UnitZ()).norm() > tol) return false;
    if (std::abs(l.tip.z()) > tol) return false;
  }
  return true;
}

}  // namespace

Link rod_link(double length, double mass, double lower, double upper) {
  check::positive(length, "length");
  check::positive(mass, "mass");
  Link link;
  link.tip = Eigen::Vector3d(length, 0.0, 0.0);
  link.mass = mass;
  link.com = Eigen::Vector3d(length / 2.0, 0.0, 0.0);
  const double i = mass * length * length / 12.0;  // thin rod about its centre
  link.inertia = Eigen::Vector3d(0.0, i, i).asDiagonal();
  link.lower = lower;
  link.upper = upper;
  return link;
}

Finger::Finger(std::vector<Link> links, const Pose& mount, std::string name)
    : links_(std::move(links)), joints_(static_cast<int>(links_.size())), mount_(mount), name_(std::move(name)) {
  if (links_.empty()) throw std::invalid_argument("links: a finger needs at least one link");
  check::finite(Eigen::MatrixXd(mount_.matrix()), "mount");
  for (int k = 0; k < joints(); ++k) validate_link(links_[k], k);
  planar_ = is_planar(links_, mount_);
  set_independent(joints_);

  auto chain = std::make_shared<KDL::Chain>();
  for (const Link& l : links_) {
    const KDL::Joint joint("joint", KDL::Vector::Zero(), to_kdl(l.axis), KDL::Joint::RotAxis);
    const KDL::Frame f_tip(to_kdl(l.tip));
    // KDL expresses a segment's inertia in its tip frame (after f_tip), so the
    // centre of mass is taken relative to the tip (docs/decisions.md, "KDL").
    const Eigen::Matrix3d& I = l.inertia;
    const KDL::RotationalInertia rot(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    const KDL::RigidBodyInertia inertia(l.mass, to_kdl(l.com - l.tip), rot);
    chain->addSegment(KDL::Segment(joint, f_tip, inertia));
  }
  chain_ = std::move(chain);
  lower_.resize(joints());
  upper_.resize(joints());
  for (int k = 0; k < joints(); ++k) lower_[k] = links_[k].lower, upper_[k] = links_[k].upper;
  effort_.resize(joints());
  for (int k = 0; k < joints(); ++k) effort_[k] = links_[k].torque_limit;
}

namespace {

JointKind kind_of(const KDL::Joint& j, const std::string& what) {
  switch (j.getType()) {
    case KDL::Joint::RotAxis:
    case KDL::Joint::RotX:
    case KDL::Joint::RotY:
    case KDL::Joint::RotZ: return JointKind::Revolute;
    case KDL::Joint::TransAxis:
    case KDL::Joint::TransX:
    case KDL::Joint::TransY:
    case KDL::Joint::TransZ: return JointKind::Prismatic;
    default: throw std::invalid_argument("chain: " + what + " is neither revolute nor prismatic");
  }
}

}  // namespace

const char* to_string(JointKind kind) { return kind == JointKind::Prismatic ? "prismatic" : "revolute"; }

void Finger::set_independent(int n) {
  segments_ = joints_ = n;
  if (segment_kinds_.empty()) segment_kinds_.assign(static_cast<size_t>(n), JointKind::Revolute);
  joint_kinds_ = segment_kinds_;
  joint_segments_.resize(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) joint_segments_[static_cast<size_t>(k)] = k;
  periodic_.assign(static_cast<size_t>(n), false);
  for (int k = 0; k < n; ++k)
    periodic_[static_cast<size_t>(k)] = segment_kinds_[static_cast<size_t>(k)] == JointKind::Revolute;
  coupled_ = false;
  coupling_ = Eigen::MatrixXd::Identity(n, n);
  coupling_offset_ = Eigen::VectorXd::Zero(n);
}

Finger::Finger(const KDL::Chain& chain, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
               const Eigen::VectorXd& effort_limits, const Pose& mount, std::string name,
               const std::vector<JointCoupling>& couplings)
    : mount_(mount), name_(std::move(name)) {
  const int n = static_cast<int>(chain.getNrOfJoints());
  if (n == 0) throw std::invalid_argument("chain: a finger needs at least one joint");
  if (chain.getNrOfSegments() != chain.getNrOfJoints())
    throw std::invalid_argument(
        "chain: every segment must have exactly one revolute or prismatic joint (fold fixed ones)");
  check::finite(Eigen::MatrixXd(mount_.matrix()), "mount");
  check::size(lower, n, "lower");
  check::size(upper, n, "upper");
  Eigen::VectorXd effort = effort_limits;
  if (effort.size() == 0) effort.setConstant(n, std::numeric_limits<double>::infinity());
  check::size(effort, n, "effort_limits");
  if (!couplings.empty() && static_cast<int>(couplings.size()) != n)
    throw std::invalid_argument("couplings: expected one per segment (" + std::to_string(n) + "), got " +
                                std::to_string(couplings.size()));
  bool planar = std::abs(mount_.translation().z()) <= 1e-12 &&
                (mount_.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm() <= 1e-12;
  std::vector<std::string> what(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    const KDL::Segment& seg = chain.getSegment(k);
    const KDL::Joint& j = seg.getJoint();
    what[k] = "joint " + std::to_string(k) + " ('" + j.getName() + "')";
    const JointKind kind = kind_of(j, what[k]);
    segment_kinds_.push_back(kind);
    if (from_kdl(j.JointOrigin()).norm() > 1e-12)
      throw std::invalid_argument("chain: " + what[k] + " must sit at its segment's origin");
    if (std::isnan(lower[k]) || std::isnan(upper[k]) || lower[k] > upper[k] || lower[k] == kInf ||
        upper[k] == -kInf)
      throw std::invalid_argument("lower/upper: " + what[k] + " has limits that are NaN or inverted");
    // A length has no turn to wrap: a prismatic joint's travel is bounded both ways.
    if (kind == JointKind::Prismatic && !(std::isfinite(lower[k]) && std::isfinite(upper[k])))
      throw std::invalid_argument("lower/upper: " + what[k] + " is prismatic: it needs finite limits (m)");
    if (!(effort[k] > 0.0)) throw std::invalid_argument("effort_limits: " + what[k] + " must be positive");
    // Planar as for links: revolute, z axes, tips in the plane, and no rotation the Link model lacks.
    // getFrameToTip() returns a copy: keep it alive while R views its rotation.
    const KDL::Frame f_tip = seg.getFrameToTip();
    Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(f_tip.M.data);
    if (kind != JointKind::Revolute || (from_kdl(j.JointAxis()) - Eigen::Vector3d::UnitZ()).norm() > 1e-12 ||
        std::abs(f_tip.p.z()) > 1e-12 || (R - Eigen::Matrix3d::Identity()).norm() > 1e-12)
      planar = false;
  }
  set_independent(n);
  lower_ = lower, upper_ = upper, effort_ = effort;
  if (std::any_of(couplings.begin(), couplings.end(), [](const JointCoupling& c) { return c.leader >= 0; }))
    reduce(couplings, what);
  planar_ = planar && !coupled_;
  chain_ = std::make_shared<const KDL::Chain>(chain);
}

Finger Finger::renamed(std::string name) const {
  Finger copy = *this;
  copy.name_ = std::move(name);
  return copy;
}

// The independent joints (leader −1) become the variables; each coupled joint a row
// of C, its limits a bound on its leader (docs/decisions.md, "Prismatic and coupled joints").
void Finger::reduce(const std::vector<JointCoupling>& couplings, const std::vector<std::string>& what) {
  const int n = segments_;
  std::vector<int> index(static_cast<size_t>(n), -1);  // a segment's independent joint
  joint_segments_.clear();
  for (int s = 0; s < n; ++s) {
    const JointCoupling& c = couplings[s];
    if (c.leader < 0) {
      index[s] = static_cast<int>(joint_segments_.size());
      joint_segments_.push_back(s);
      continue;
    }
    if (c.leader >= n || c.leader == s || couplings[c.leader].leader >= 0)
      throw std::invalid_argument("couplings: " + what[s] + " must follow an independent joint of the same chain");
    if (!std::isfinite(c.multiplier) || !std::isfinite(c.offset))
      throw std::invalid_argument("couplings: " + what[s] + ": its multiplier and offset must be finite");
  }
  joints_ = static_cast<int>(joint_segments_.size());
  coupled_ = true;
  coupling_ = Eigen::MatrixXd::Zero(n, joints_);
  coupling_offset_ = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd lo(joints_), hi(joints_), effort(joints_);
  joint_kinds_.clear();
  periodic_.assign(static_cast<size_t>(joints_), true);
  for (int k = 0; k < joints_; ++k) {
    const int s = joint_segments_[k];
    lo[k] = lower_[s], hi[k] = upper_[s], effort[k] = effort_[s];
    joint_kinds_.push_back(segment_kinds_[s]);
    periodic_[k] = segment_kinds_[s] == JointKind::Revolute;
  }
  for (int s = 0; s < n; ++s) {
    const JointCoupling& c = couplings[s];
    if (c.leader < 0) {
      coupling_(s, index[s]) = 1.0;
      continue;
    }
    const int k = index[c.leader];
    coupling_(s, k) = c.multiplier;
    coupling_offset_[s] = c.offset;
    periodic_[k] = false;  // a turn of the leader moves its follower by 2π·multiplier (or a length)
    // lower_s ≤ m q + c ≤ upper_s, as a bound on q.
    if (c.multiplier == 0.0) {
      if (!(c.offset >= lower_[s] && c.offset <= upper_[s]))
        throw std::invalid_argument("lower/upper: " + what[s] + " is held at its offset " + std::to_string(c.offset) +
                                    ", outside its limits");
      continue;
    }
    double a = (lower_[s] - c.offset) / c.multiplier, b = (upper_[s] - c.offset) / c.multiplier;
    if (c.multiplier < 0.0) std::swap(a, b);
    lo[k] = std::max(lo[k], a), hi[k] = std::min(hi[k], b);
    if (!(lo[k] <= hi[k]))
      throw std::invalid_argument("lower/upper: " + what[s] + " mimics " + what[c.leader] +
                                  ": their limits leave the leader no value (intersected: [" + std::to_string(lo[k]) +
                                  ", " + std::to_string(hi[k]) + "])");
  }
  lower_ = lo, upper_ = hi, effort_ = effort;
}

Eigen::VectorXd Finger::full_configuration(const Eigen::VectorXd& q) const {
  if (!coupled_) return q;
  return coupling_ * q + coupling_offset_;
}

bool Finger::within_limits(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != joints()) return false;
  for (int k = 0; k < joints(); ++k)
    if (!(q[k] >= lower_[k] - tolerance && q[k] <= upper_[k] + tolerance)) return false;  // NaN: outside
  return true;
}

struct FingerWorkspace::Impl {
  // A copy of its own: KDL::Joint caches its last pose in mutable members,
  // so two threads must never evaluate the same chain (a data race that made
  // step 1's results depend on the thread count). The solvers keep a
  // reference to it, and Impl lives on the heap, so it never moves.
  const KDL::Chain* source;  // the finger's own chain: a workspace serves that finger (and its copies) only
  std::unique_ptr<const KDL::Chain> chain;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac;
  // Gravity torque is linear in g: one solver per unit axis gives B(q).
  std::array<KDL::ChainDynParam, 3> dyn;
  KDL::JntArray q;
  KDL::JntArray torque;
  KDL::Jacobian jacobian;
  KDL::JntSpaceInertiaMatrix mass;
  std::vector<KDL::Frame> frames;

  explicit Impl(const KDL::Chain& c)
      : source(&c),
        chain(std::make_unique<const KDL::Chain>(c)),
        fk(*chain),
        jac(*chain),
        dyn{KDL::ChainDynParam(*chain, KDL::Vector(1, 0, 0)), KDL::ChainDynParam(*chain, KDL::Vector(0, 1, 0)),
            KDL::ChainDynParam(*chain, KDL::Vector(0, 0, 1))},
        q(chain->getNrOfJoints()),
        torque(chain->getNrOfJoints()),
        jacobian(chain->getNrOfJoints()),
        mass(chain->getNrOfJoints()) {}

  void set_q(const Finger& finger, const Eigen::Ref<const Eigen::VectorXd>& qv) {
    if (&finger.chain() != source)
      throw std::invalid_argument("ws: this FingerWorkspace was built for another finger");
    if (qv.size() != finger.joints() || !qv.allFinite()) {  // the checks name what is wrong
      const Eigen::VectorXd copy = qv;
      check::size(copy, finger.joints(), "q");
      check::finite(copy, "q");
    }
    if (finger.coupled())
      q.data.noalias() = finger.coupling() * qv + finger.coupling_offset();
    else
      q.data = qv;
  }
};

namespace detail {
struct FingerWorkspaceAccess {
  static FingerWorkspace::Impl& impl(FingerWorkspace& ws) { return *ws.impl_; }
};
}  // namespace detail

FingerWorkspace::FingerWorkspace(const Finger& finger) : impl_(std::make_unique<Impl>(finger.chain())) {}
FingerWorkspace::~FingerWorkspace() = default;
FingerWorkspace::FingerWorkspace(FingerWorkspace&&) noexcept = default;
FingerWorkspace& FingerWorkspace::operator=(FingerWorkspace&&) noexcept = default;

double reach(const Finger& finger) {
  double r = 0.0;
  for (int s = 0; s < finger.segments(); ++s) r += from_kdl(finger.chain().getSegment(s).getFrameToTip().p).norm();
  for (int s = 0; s < finger.segments(); ++s) {  // q_s = Σ_k C_sk q_k + c_s over the independent joints' limits
    if (finger.segment_kinds()[s] != JointKind::Prismatic) continue;
    double travel = std::abs(finger.coupling_offset()[s]);
    for (int k = 0; k < finger.joints(); ++k)
      if (finger.coupling()(s, k) != 0.0)
        travel += std::abs(finger.coupling()(s, k)) *
                  std::max(std::abs(finger.lower_limits()[k]), std::abs(finger.upper_limits()[k]));
    r += travel;
  }
  return r;
}

void link_points(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                 const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::Matrix3Xd> points) {
  auto& w = detail::FingerWorkspaceAccess::impl(ws);
  w.set_q(finger, q);
  if (points.cols() != finger.segments() + 1)
    throw std::invalid_argument("points: expected " + std::to_string(finger.segments() + 1) + " columns");
  const Pose to_hand = base * finger.mount();
  w.frames.resize(finger.segments());
  w.fk.JntToCart(w.q, w.frames);  // every segment's tip frame in one pass
  // Link k starts where its joint puts it: at a revolute joint's origin (the last link's tip frame), and
  // slid along its axis by a prismatic one (a gripper's jaw is not a rod from the palm's centre).
  const std::vector<JointKind>& kinds = finger.segment_kinds();
  for (int k = 0; k < finger.segments(); ++k) {
    const KDL::Frame start = k == 0 ? KDL::Frame::Identity() : w.frames[k - 1];
    points.col(k) = kinds[static_cast<size_t>(k)] == JointKind::Prismatic
                        ? to_hand * from_kdl(start * (finger.chain().getSegment(k).getJoint().JointAxis() * w.q(k)))
                        : to_hand * from_kdl(start.p);
  }
  points.col(finger.segments()) = to_hand * from_kdl(w.frames[finger.segments() - 1].p);
}

std::vector<Eigen::Vector3d> link_points(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                                         const Eigen::VectorXd& q) {
  Eigen::Matrix3Xd columns(3, finger.segments() + 1);
  link_points(finger, ws, base, q, columns);
  std::vector<Eigen::Vector3d> points;
  for (Eigen::Index k = 0; k < columns.cols(); ++k) points.emplace_back(columns.col(k));
  return points;
}

Eigen::MatrixXd point_jacobian(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                               const Eigen::VectorXd& q, int link, const Eigen::Vector3d& point) {
  if (link < 0 || link >= finger.segments()) {
    std::ostringstream msg;
    msg << "link: expected 0.." << finger.segments() - 1 << ", got " << link;
    throw std::invalid_argument(msg.str());
  }
  check::finite(point, "point");
  auto& w = detail::FingerWorkspaceAccess::impl(ws);
  w.set_q(finger, q);
  const Pose to_hand = base * finger.mount();
  // KDL gives the Jacobian of the tip frame of segment `link`, with its
  // reference point at that tip, in the chain base frame; move the reference
  // point to `point` expressed in the chain base frame.
  w.jacobian.resize(finger.segments());
  w.jac.JntToJac(w.q, w.jacobian, link + 1);
  KDL::Frame tip;
  w.fk.JntToCart(w.q, tip, link + 1);
  const Eigen::Vector3d point_chain = to_hand.inverse() * point;
  w.jacobian.changeRefPoint(to_kdl(point_chain) - tip.p);
  Eigen::MatrixXd J = to_hand.linear() * w.jacobian.data.topRows<3>();
  for (int k = link + 1; k < finger.segments(); ++k) J.col(k).setZero();
  if (finger.coupled()) return J * finger.coupling();  // q̇_full = C q̇
  return J;
}

Eigen::MatrixXd joint_inertia(const Finger& finger, FingerWorkspace& ws, const Eigen::VectorXd& q) {
  auto& w = detail::FingerWorkspaceAccess::impl(ws);
  w.set_q(finger, q);
  w.dyn[0].JntToMass(w.q, w.mass);
  if (finger.coupled()) return finger.coupling().transpose() * w.mass.data * finger.coupling();  // Cᵀ M C
  return w.mass.data;
}

Eigen::MatrixXd gravity_basis(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                              const Eigen::VectorXd& q) {
  auto& w = detail::FingerWorkspaceAccess::impl(ws);
  w.set_q(finger, q);
  Eigen::MatrixXd chain_basis = Eigen::MatrixXd::Zero(finger.segments(), 3);
  // A planar finger (z axes, mounted in the plane) feels no torque from
  // gravity along z: its third column is zero and needs no solve.
  const int axes = finger.planar() && (base.linear().col(2) - Eigen::Vector3d::UnitZ()).norm() < 1e-12 ? 2 : 3;
  for (int axis = 0; axis < axes; ++axis) {
    w.dyn[axis].JntToGravity(w.q, w.torque);
    chain_basis.col(axis) = w.torque.data;
  }
  // g_hand = R g_chain, so g_r = B_chain Rᵀ g_hand.
  const Eigen::Matrix3d R = (base * finger.mount()).linear();
  if (finger.coupled()) return finger.coupling().transpose() * chain_basis * R.transpose();  // τ = Cᵀ τ_full
  return chain_basis * R.transpose();
}

Eigen::VectorXd gravity_torques(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                                const Eigen::VectorXd& q, const Eigen::Vector3d& gravity) {
  check::finite(gravity, "gravity");
  return gravity_basis(finger, ws, base, q) * gravity;
}

}  // namespace graspopt
