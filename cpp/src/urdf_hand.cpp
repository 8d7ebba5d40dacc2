#include "graspopt/urdf_hand.hpp"

#include <kdl/chain.hpp>
#include <kdl/segment.hpp>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace graspopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("urdf: " + what); }

std::string quoted(const std::string& s) { return "'" + s + "'"; }

Pose to_pose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Pose out = Pose::Identity();
  out.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  out.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return out;
}

KDL::Frame to_kdl(const Pose& p) {
  const Eigen::Matrix3d& R = p.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                    KDL::Vector(p.translation().x(), p.translation().y(), p.translation().z()));
}

// A rigid body's mass, centre of mass and inertia about it, in one frame.
struct Body {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();

  // The same body seen from a frame in which the current one is at `pose`.
  Body moved(const Pose& pose) const {
    return Body{mass, pose * com, pose.linear() * inertia * pose.linear().transpose()};
  }
  // Two bodies fixed together (parallel axis theorem).
  void add(const Body& b) {
    const double m = mass + b.mass;
    if (m <= 0.0) return;
    const Eigen::Vector3d c = (mass * com + b.mass * b.com) / m;
    auto shift = [&c](const Body& x) {
      const Eigen::Vector3d d = x.com - c;
      return Eigen::Matrix3d(x.inertia + x.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
    };
    inertia = shift(*this) + shift(b);
    com = c;
    mass = m;
  }
};

// A link's own <inertial>, in the link's frame.
Body link_body(const urdf::Link& link) {
  const urdf::Inertial& in = *link.inertial;
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!std::isfinite(in.mass) || in.mass < 0.0 || !I.allFinite())
    fail("link " + quoted(link.name) + ": <inertial> mass must be finite and non-negative, its inertia finite");
  if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues().minCoeff() < -1e-12 * (1.0 + I.norm()))
    fail("link " + quoted(link.name) + ": <inertia> is not positive semi-definite");
  return Body{in.mass, Eigen::Vector3d::Zero(), I}.moved(to_pose(in.origin));
}

const char* type_name(int type) {
  switch (type) {
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
  }
  return "of unknown type";
}

bool moving(const urdf::Joint& j) { return j.type != urdf::Joint::FIXED; }

// Refuses what a graspopt finger cannot represent.
void check_joint(const urdf::Joint& j) {
  const std::string where = "joint " + quoted(j.name) + " (" + quoted(j.parent_link_name) + " -> " +
                            quoted(j.child_link_name) + ")";
  if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS && j.type != urdf::Joint::FIXED)
    fail(where + " is " + type_name(j.type) + ": a finger's joints must be revolute or continuous (or fixed, folded)");
  if (j.mimic)
    fail(where + " mimics joint " + quoted(j.mimic->joint_name) +
         ": coupled (mimic) joints are not supported; each joint is driven on its own");
}

// The links rigidly attached to `link` through fixed joints (not through
// `skip`, the path's next joint), added into `body` (frame of `link`).
void add_fixed_subtree(const urdf::Link& link, const Pose& pose, const urdf::Joint* skip, const std::string& finger_link,
                       Body& body) {
  for (const auto& j : link.child_joints) {
    if (j.get() == skip) continue;
    check_joint(*j);
    if (moving(*j))
      fail("joint " + quoted(j->name) + " moves link " + quoted(j->child_link_name) + ", which hangs off finger link " +
           quoted(finger_link) + " but is not on the palm-to-tip path: the finger would drop its mass");
    for (const auto& c : link.child_links) {
      if (c->name != j->child_link_name) continue;
      const Pose at = pose * to_pose(j->parent_to_joint_origin_transform);
      if (c->inertial) body.add(link_body(*c).moved(at));
      add_fixed_subtree(*c, at, nullptr, finger_link, body);
    }
  }
}

Finger convert(const urdf::ModelInterface& model, const std::string& palm, const std::string& tip) {
  const urdf::LinkConstSharedPtr palm_link = model.getLink(palm), tip_link = model.getLink(tip);
  if (!palm_link) fail("palm: no link " + quoted(palm) + " in the URDF");
  if (!tip_link) fail("tip: no link " + quoted(tip) + " in the URDF");
  if (palm == tip) fail("tip " + quoted(tip) + " is the palm itself: a finger needs at least one joint");

  // The path, tip first, up to the palm.
  std::vector<urdf::LinkConstSharedPtr> path{tip_link};
  while (path.back() != palm_link) {
    const urdf::LinkConstSharedPtr parent = path.back()->getParent();
    if (!parent) {
      for (urdf::LinkConstSharedPtr l = palm_link->getParent(); l; l = l->getParent())
        if (l == tip_link)
          fail("tip " + quoted(tip) + " is above palm " + quoted(palm) + " (an ancestor of it), not below it");
      fail("palm " + quoted(palm) + " is not an ancestor of tip " + quoted(tip) +
           ": they lie on different branches of the URDF tree");
    }
    path.push_back(parent);
  }
  std::reverse(path.begin(), path.end());  // palm first

  KDL::Chain chain;
  std::vector<double> lower, upper, effort;
  Pose mount = Pose::Identity();
  Pose to_here = Pose::Identity();  // from the current segment's link (or the palm) to the current link
  bool started = false;
  std::string seg_link;
  KDL::Joint seg_joint;
  Body seg_body;

  auto finish_segment = [&](const Pose& f_tip) {
    // KDL wants the segment's inertia in its tip frame (docs/decisions.md, "KDL's conventions").
    const Body b = seg_body.moved(f_tip.inverse());
    const Eigen::Matrix3d& I = b.inertia;
    const KDL::RigidBodyInertia inertia(b.mass, KDL::Vector(b.com.x(), b.com.y(), b.com.z()),
                                        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    chain.addSegment(KDL::Segment(seg_link, seg_joint, to_kdl(f_tip), inertia));
  };

  for (size_t i = 1; i < path.size(); ++i) {
    const urdf::Link& link = *path[i];
    const urdf::Joint& j = *link.parent_joint;
    check_joint(j);
    const Pose origin = to_pose(j.parent_to_joint_origin_transform);
    if (!moving(j)) {  // folded into the pose to the next joint, its mass into the current segment
      to_here = to_here * origin;
      if (started && link.inertial) seg_body.add(link_body(link).moved(to_here));
    } else {
      if (started)
        finish_segment(to_here * origin);
      else
        mount = to_here * origin;
      const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
      if (!(axis.norm() > 1e-12)) fail("joint " + quoted(j.name) + ": its <axis> is zero");
      const Eigen::Vector3d a = axis.normalized();
      seg_joint = KDL::Joint(j.name, KDL::Vector::Zero(), KDL::Vector(a.x(), a.y(), a.z()), KDL::Joint::RotAxis);
      seg_link = link.name;
      if (!link.inertial)
        fail("link " + quoted(link.name) + " (moved by joint " + quoted(j.name) +
             ") has no <inertial>: its mass is needed for M_r and g_r");
      seg_body = link_body(link);
      to_here = Pose::Identity();
      started = true;
      if (j.type == urdf::Joint::CONTINUOUS) {
        lower.push_back(-kInf), upper.push_back(kInf);  // unbounded
      } else {
        if (!j.limits) fail("joint " + quoted(j.name) + ": a revolute joint needs <limit lower upper>");
        if (!(j.limits->lower <= j.limits->upper))
          fail("joint " + quoted(j.name) + ": <limit> lower > upper");
        lower.push_back(j.limits->lower), upper.push_back(j.limits->upper);
      }
      effort.push_back(j.limits && j.limits->effort > 0.0 ? j.limits->effort : kInf);
    }
    // Fixed-attached links off the path, on a moving link or one fixed to it.
    if (started) {
      const urdf::Joint* next = i + 1 < path.size() ? path[i + 1]->parent_joint.get() : nullptr;
      add_fixed_subtree(link, to_here, next, seg_link, seg_body);
    }
  }
  if (!started) fail("no moving joint between palm " + quoted(palm) + " and tip " + quoted(tip));
  finish_segment(to_here);  // the last segment ends at the tip link's frame

  auto vec = [](const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()).eval(); };
  return Finger(chain, vec(lower), vec(upper), vec(effort), mount, tip);
}

std::vector<Finger> convert_all(const urdf::ModelInterfaceSharedPtr& model, const std::string& palm,
                                const std::vector<std::string>& tips) {
  if (tips.empty()) fail("tips: name at least one tip link");
  std::vector<Finger> fingers;
  for (const std::string& tip : tips) fingers.push_back(convert(*model, palm, tip));
  return fingers;
}

}  // namespace

std::vector<Finger> urdf_fingers_from_string(const std::string& xml, const std::string& palm,
                                             const std::vector<std::string>& tips) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) fail("the text is not a valid URDF (urdfdom could not parse it; its message is on stderr)");
  return convert_all(model, palm, tips);
}

std::vector<Finger> load_urdf_fingers(const std::string& path, const std::string& palm,
                                      const std::vector<std::string>& tips) {
  std::ifstream in(path);
  if (!in) fail("cannot open file " + quoted(path));
  std::stringstream text;
  text << in.rdbuf();
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
  if (!model) fail("file " + quoted(path) + " is not a valid URDF (urdfdom could not parse it; its message is on stderr)");
  return convert_all(model, palm, tips);
}

std::vector<std::string> joint_names(const Finger& finger) {
  std::vector<std::string> names;
  for (unsigned k = 0; k < finger.chain().getNrOfSegments(); ++k)
    names.push_back(finger.chain().getSegment(k).getJoint().getName());
  return names;
}

}  // namespace graspopt
