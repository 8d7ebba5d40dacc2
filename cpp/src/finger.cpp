#include "graspopt/finger.hpp"

#include "graspopt/errors.hpp"

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace graspopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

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

Finger::Finger(const KDL::Chain& chain, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
               const Eigen::VectorXd& effort_limits, const Pose& mount, std::string name)
    : joints_(static_cast<int>(chain.getNrOfJoints())), mount_(mount), name_(std::move(name)), lower_(lower),
      upper_(upper), effort_(effort_limits) {
  const int n = joints_;
  if (n == 0) throw std::invalid_argument("chain: a finger needs at least one joint");
  if (chain.getNrOfSegments() != chain.getNrOfJoints())
    throw std::invalid_argument("chain: every segment must have exactly one revolute joint (fold fixed ones)");
  check::finite(Eigen::MatrixXd(mount_.matrix()), "mount");
  check::size(lower_, n, "lower");
  check::size(upper_, n, "upper");
  if (effort_.size() == 0) effort_.setConstant(n, std::numeric_limits<double>::infinity());
  check::size(effort_, n, "effort_limits");
  bool planar = std::abs(mount_.translation().z()) <= 1e-12 &&
                (mount_.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm() <= 1e-12;
  for (int k = 0; k < n; ++k) {
    const KDL::Segment& seg = chain.getSegment(k);
    const KDL::Joint& j = seg.getJoint();
    const std::string what = "joint " + std::to_string(k) + " ('" + j.getName() + "')";
    if (j.getType() != KDL::Joint::RotAxis && j.getType() != KDL::Joint::RotX && j.getType() != KDL::Joint::RotY &&
        j.getType() != KDL::Joint::RotZ)
      throw std::invalid_argument("chain: " + what + " is not revolute");
    if (from_kdl(j.JointOrigin()).norm() > 1e-12)
      throw std::invalid_argument("chain: " + what + " must sit at its segment's origin");
    if (std::isnan(lower_[k]) || std::isnan(upper_[k]) || lower_[k] > upper_[k] || lower_[k] == kInf ||
        upper_[k] == -kInf)
      throw std::invalid_argument("lower/upper: " + what + " has limits that are NaN or inverted");
    if (!(effort_[k] > 0.0)) throw std::invalid_argument("effort_limits: " + what + " must be positive");
    // Planar as for links: z axes, tips in the plane, and no rotation the Link model lacks.
    // getFrameToTip() returns a copy: keep it alive while R views its rotation.
    const KDL::Frame f_tip = seg.getFrameToTip();
    Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(f_tip.M.data);
    if ((from_kdl(j.JointAxis()) - Eigen::Vector3d::UnitZ()).norm() > 1e-12 || std::abs(f_tip.p.z()) > 1e-12 ||
        (R - Eigen::Matrix3d::Identity()).norm() > 1e-12)
      planar = false;
  }
  planar_ = planar;
  chain_ = std::make_shared<const KDL::Chain>(chain);
}

Finger Finger::renamed(std::string name) const {
  Finger copy = *this;
  copy.name_ = std::move(name);
  return copy;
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

void link_points(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                 const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::Matrix3Xd> points) {
  auto& w = detail::FingerWorkspaceAccess::impl(ws);
  w.set_q(finger, q);
  if (points.cols() != finger.joints() + 1)
    throw std::invalid_argument("points: expected " + std::to_string(finger.joints() + 1) + " columns");
  const Pose to_hand = base * finger.mount();
  points.col(0) = to_hand.translation();
  w.frames.resize(finger.joints());
  w.fk.JntToCart(w.q, w.frames);  // every segment's tip frame in one pass
  for (int k = 0; k < finger.joints(); ++k) points.col(k + 1) = to_hand * from_kdl(w.frames[k].p);
}

std::vector<Eigen::Vector3d> link_points(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                                         const Eigen::VectorXd& q) {
  Eigen::Matrix3Xd columns(3, finger.joints() + 1);
  link_points(finger, ws, base, q, columns);
  std::vector<Eigen::Vector3d> points;
  for (Eigen::Index k = 0; k < columns.cols(); ++k) points.emplace_back(columns.col(k));
  return points;
}

Eigen::MatrixXd point_jacobian(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                               const Eigen::VectorXd& q, int link, const Eigen::Vector3d& point) {
  if (link < 0 || link >= finger.joints()) {
    std::ostringstream msg;
    msg << "link: expected 0.." << finger.joints() - 1 << ", got " << link;
    throw std::invalid_argument(msg.str());
  }
  check::finite(point, "point");
  auto& w = detail::FingerWorkspaceAccess::impl(ws);
  w.set_q(finger, q);
  const Pose to_hand = base * finger.mount();
  // KDL gives the Jacobian of the tip frame of segment `link`, with its
  // reference point at that tip, in the chain base frame; move the reference
  // point to `point` expressed in the chain base frame.
  w.jacobian.resize(finger.joints());
  w.jac.JntToJac(w.q, w.jacobian, link + 1);
  KDL::Frame tip;
  w.fk.JntToCart(w.q, tip, link + 1);
  const Eigen::Vector3d point_chain = to_hand.inverse() * point;
  w.jacobian.changeRefPoint(to_kdl(point_chain) - tip.p);
  Eigen::MatrixXd J = to_hand.linear() * w.jacobian.data.topRows<3>();
  for (int k = link + 1; k < finger.joints(); ++k) J.col(k).setZero();
  return J;
}

Eigen::MatrixXd joint_inertia(const Finger& finger, FingerWorkspace& ws, const Eigen::VectorXd& q) {
  auto& w = detail::FingerWorkspaceAccess::impl(ws);
  w.set_q(finger, q);
  w.dyn[0].JntToMass(w.q, w.mass);
  return w.mass.data;
}

Eigen::MatrixXd gravity_basis(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                              const Eigen::VectorXd& q) {
  auto& w = detail::FingerWorkspaceAccess::impl(ws);
  w.set_q(finger, q);
  Eigen::MatrixXd chain_basis = Eigen::MatrixXd::Zero(finger.joints(), 3);
  // A planar finger (z axes, mounted in the plane) feels no torque from
  // gravity along z: its third column is zero and needs no solve.
  const int axes = finger.planar() && (base.linear().col(2) - Eigen::Vector3d::UnitZ()).norm() < 1e-12 ? 2 : 3;
  for (int axis = 0; axis < axes; ++axis) {
    w.dyn[axis].JntToGravity(w.q, w.torque);
    chain_basis.col(axis) = w.torque.data;
  }
  // g_hand = R g_chain, so g_r = B_chain Rᵀ g_hand.
  const Eigen::Matrix3d R = (base * finger.mount()).linear();
  return chain_basis * R.transpose();
}

Eigen::VectorXd gravity_torques(const Finger& finger, FingerWorkspace& ws, const Pose& base,
                                const Eigen::VectorXd& q, const Eigen::Vector3d& gravity) {
  check::finite(gravity, "gravity");
  return gravity_basis(finger, ws, base, q) * gravity;
}

}  // namespace graspopt
