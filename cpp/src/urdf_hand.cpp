#include "graspopt/urdf_hand.hpp"

#include "graspopt/collision.hpp"
#include "graspopt/errors.hpp"
#include "input_file.hpp"
#include "urdf_checks.hpp"

#include <kdl/chain.hpp>
#include <kdl/segment.hpp>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <stdexcept>

namespace graspopt {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("urdf: " + what); }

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

// What a finger link or the palm is made of once fixed links are folded in:
// its mass and (when asked for) its collision shapes, in its frame.
struct Part {
  Body body;
  std::vector<Shape> shapes;
};

// A mesh file read once per (file, scale) for a hand of several URDFs (its copies share it).
using MeshCache = std::map<std::string, Shape>;

// How <collision> is read: not at all for load_urdf_fingers (mass only),
// meshes relative to the URDF's directory otherwise (through `meshes` when set).
struct GeometryReading {
  bool wanted = false;
  std::filesystem::path urdf_dir;
  MeshCache* meshes = nullptr;
};

// A link's own <inertial>, in the link's frame.
Body link_body(const urdf::Link& link) {
  const urdf::Inertial& in = *link.inertial;
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!std::isfinite(in.mass) || in.mass < 0.0 || !I.allFinite())
    fail("link " + in_quotes(link.name) + ": <inertial> mass must be finite and non-negative, its inertia finite");
  if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues().minCoeff() < -1e-12 * (1.0 + I.norm()))
    fail("link " + in_quotes(link.name) + ": <inertia> is not positive semi-definite");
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

// The link that child joint k of `link` leads to: urdfdom fills child_joints and child_links in
// step (one lookup per joint, where a search of child_links made a palm of n fixed links O(n²)).
const urdf::Link* child_of(const urdf::Link& link, size_t k) {
  const std::string& name = link.child_joints[k]->child_link_name;
  if (k < link.child_links.size() && link.child_links[k]->name == name) return link.child_links[k].get();
  for (const auto& c : link.child_links)
    if (c->name == name) return c.get();
  return nullptr;
}

// Refuses what a graspopt finger cannot represent.
void check_joint(const urdf::Joint& j) {
  const std::string where = "joint " + in_quotes(j.name) + " (" + in_quotes(j.parent_link_name) + " -> " +
                            in_quotes(j.child_link_name) + ")";
  if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS && j.type != urdf::Joint::PRISMATIC &&
      j.type != urdf::Joint::FIXED)
    fail(where + " is " + type_name(j.type) +
         ": a finger's joints must be revolute, continuous or prismatic (or fixed, folded)");
}

// A finger joint's <mimic> whose leader is not on the finger's own path (convert_all names the finger it is on).
struct MimicOffPath : std::invalid_argument {
  std::string leader;
  MimicOffPath(const std::string& message, std::string l) : std::invalid_argument(message), leader(std::move(l)) {}
};

// The moving joints' names from `palm` down to `tip` (empty when tip is not below palm).
std::vector<std::string> path_joints(const urdf::ModelInterface& model, const std::string& palm,
                                     const std::string& tip) {
  std::vector<std::string> names;
  for (urdf::LinkConstSharedPtr l = model.getLink(tip); l && l->name != palm; l = l->getParent()) {
    if (!l->parent_joint) return {};
    if (moving(*l->parent_joint)) names.push_back(l->parent_joint->name);
  }
  return names;
}

// A path's joint whose <mimic> leader is off the path (on another finger, convert_all finds which).
struct OffPathMimic {
  int segment = -1;
  std::string follower, leader;
  double multiplier = 1.0, offset = 0.0;
};

// Each <mimic> of the path's moving joints (`joints`, segment order) as a JointCoupling on an
// independent joint of the same path: a leader that mimics in turn is followed to its own leader. A
// leader off the path: into `off_path` (the joint stays independent in its finger) when given, else refused.
std::vector<JointCoupling> couplings_of(const std::vector<const urdf::Joint*>& joints,
                                        std::vector<OffPathMimic>* off_path) {
  std::vector<JointCoupling> out(joints.size());
  bool any = false;
  for (const urdf::Joint* j : joints) any = any || j->mimic;
  if (!any) return {};
  auto segment_of = [&joints](const std::string& name) {
    for (size_t k = 0; k < joints.size(); ++k)
      if (joints[k]->name == name) return static_cast<int>(k);
    return -1;
  };
  for (size_t s = 0; s < joints.size(); ++s) {
    JointCoupling c;  // q_s = c.multiplier q_leader + c.offset
    const urdf::Joint* at = joints[s];
    for (size_t hops = 0; at->mimic; ++hops) {
      const urdf::JointMimic& m = *at->mimic;
      const int leader = segment_of(m.joint_name);
      if (leader < 0 && off_path) {
        if (!std::isfinite(m.multiplier) || !std::isfinite(m.offset))
          fail("joint " + in_quotes(at->name) + ": <mimic> multiplier and offset must be finite");
        // This joint a follower across fingers (hops 0), or coupled here to one that is (c as it stands).
        if (hops == 0) off_path->push_back({static_cast<int>(s), at->name, m.joint_name, m.multiplier, m.offset});
        break;
      }
      if (leader < 0)
        throw MimicOffPath("joint " + in_quotes(joints[s]->name) + " mimics joint " + in_quotes(m.joint_name) +
                               ", which is not on this finger's palm-to-tip path",
                           m.joint_name);
      if (hops >= joints.size())
        fail("joint " + in_quotes(joints[s]->name) + ": its <mimic> joints form a cycle");
      if (!std::isfinite(m.multiplier) || !std::isfinite(m.offset))
        fail("joint " + in_quotes(at->name) + ": <mimic> multiplier and offset must be finite");
      c.offset = c.multiplier * m.offset + c.offset;
      c.multiplier *= m.multiplier;
      c.leader = leader;
      at = joints[static_cast<size_t>(leader)];
    }
    out[s] = c;
  }
  return out;
}

// package://pkg/rest: the first directory named pkg at or above the URDF's
// directory, or a folder pkg inside one of them; other names relative to the
// URDF's directory (absolute ones as they are); file:// stripped.
std::filesystem::path mesh_path(const std::string& filename, const GeometryReading& reading,
                                const std::string& link) {
  namespace fs = std::filesystem;
  const std::string package = "package://", file = "file://";
  if (filename.rfind(file, 0) == 0) return fs::path(filename.substr(file.size()));
  if (filename.rfind(package, 0) != 0) {
    const fs::path p(filename);
    return p.is_absolute() ? p : reading.urdf_dir / p;
  }
  const std::string rest = filename.substr(package.size());
  const size_t slash = rest.find('/');
  if (slash == std::string::npos || slash == 0)
    fail("link " + in_quotes(link) + ": mesh " + in_quotes(filename) + " names no package (package://pkg/path)");
  const std::string pkg = rest.substr(0, slash), inside = rest.substr(slash + 1);
  std::error_code ec;
  for (fs::path dir = fs::absolute(reading.urdf_dir, ec);; dir = dir.parent_path()) {
    if (dir.filename() == pkg) return dir / inside;
    if (fs::is_directory(dir / pkg, ec)) return dir / pkg / inside;
    if (dir == dir.parent_path()) break;
  }
  fail("link " + in_quotes(link) + ": mesh " + in_quotes(filename) + ": no directory named " + in_quotes(pkg) +
       " at or above the URDF's directory " + in_quotes(reading.urdf_dir.string()));
}

// A mesh cache key's scale part: exact (hexadecimal floats).
std::string shortest_scale(const Eigen::Vector3d& scale) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%a %a %a", scale.x(), scale.y(), scale.z());
  return buffer;
}

// A link's <collision> shapes, each at its pose in the link's frame.
std::vector<Shape> link_shapes(const urdf::Link& link, const GeometryReading& reading) {
  std::vector<Shape> shapes;
  if (!reading.wanted) return shapes;
  int index = -1;  // the <collision> element's place among the link's (ShapeSource)
  for (const auto& c : link.collision_array) {
    ++index;
    if (!c || !c->geometry) continue;
    const size_t before = shapes.size();
    const Pose at = to_pose(c->origin);
    const std::string where = "link " + in_quotes(link.name) + " <collision>: ";
    try {
      switch (c->geometry->type) {
        case urdf::Geometry::SPHERE:
          shapes.push_back(Shape::sphere(static_cast<const urdf::Sphere&>(*c->geometry).radius, at));
          break;
        case urdf::Geometry::BOX: {
          const urdf::Vector3& d = static_cast<const urdf::Box&>(*c->geometry).dim;
          shapes.push_back(Shape::box(Eigen::Vector3d(d.x, d.y, d.z), at));
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& cyl = static_cast<const urdf::Cylinder&>(*c->geometry);
          shapes.push_back(Shape::cylinder(cyl.radius, cyl.length, at));
          break;
        }
        case urdf::Geometry::MESH: {
          const auto& m = static_cast<const urdf::Mesh&>(*c->geometry);
          const std::string file = mesh_path(m.filename, reading, link.name).string();
          const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
          if (!reading.meshes) {
            shapes.push_back(Shape::mesh(load_mesh(file, scale), at));
            break;
          }
          const std::string key = file + "\n" + shortest_scale(scale);
          auto found = reading.meshes->find(key);
          if (found == reading.meshes->end())
            found = reading.meshes->emplace(key, Shape::mesh(load_mesh(file, scale))).first;
          shapes.push_back(found->second.placed(at));
          break;
        }
      }
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      if (message.rfind("urdf: ", 0) == 0) throw;
      fail(where + message);
    }
    if (shapes.size() > before) shapes.back() = shapes.back().with_source(ShapeSource{link.name, index, c->name});
  }
  return shapes;
}

// `link`'s mass and shapes, at `pose` in the part's frame, added into the part.
void fold(const urdf::Link& link, const Pose& pose, const GeometryReading& reading, Part& part) {
  if (link.inertial) part.body.add(link_body(link).moved(pose));
  for (const Shape& s : link_shapes(link, reading)) part.shapes.push_back(s.placed(pose * s.pose()));
}

// The links rigidly attached to `link` through fixed joints (not through
// `skip`, the path's next joint), added into `body` (frame of `link`).
void add_fixed_subtree(const urdf::Link& link, const Pose& pose, const urdf::Joint* skip, const std::string& finger_link,
                       const GeometryReading& reading, Part& part) {
  for (size_t k = 0; k < link.child_joints.size(); ++k) {
    const auto& j = link.child_joints[k];
    if (j.get() == skip) continue;
    check_joint(*j);
    if (moving(*j))
      fail("joint " + in_quotes(j->name) + " moves link " + in_quotes(j->child_link_name) + ", which hangs off finger link " +
           in_quotes(finger_link) + " but is not on the palm-to-tip path: the finger would drop its mass");
    if (const urdf::Link* c = child_of(link, k)) {
      const Pose at = pose * to_pose(j->parent_to_joint_origin_transform);
      fold(*c, at, reading, part);
      add_fixed_subtree(*c, at, nullptr, finger_link, reading, part);
    }
  }
}

// One finger; its links' shapes (each in its link's frame) into `shapes` when geometry is read.
// `palm_mount`: the palm link's frame in the hand frame (a hand of several URDFs).
Finger convert(const urdf::ModelInterface& model, const std::string& palm, const std::string& tip,
               const GeometryReading& reading, std::vector<std::vector<Shape>>& shapes,
               const Pose& palm_mount = Pose::Identity(), std::vector<OffPathMimic>* off_path = nullptr) {
  const urdf::LinkConstSharedPtr palm_link = model.getLink(palm), tip_link = model.getLink(tip);
  if (!palm_link) fail("palm: no link " + in_quotes(palm) + " in the URDF");
  if (!tip_link) fail("tip: no link " + in_quotes(tip) + " in the URDF");
  if (palm == tip) fail("tip " + in_quotes(tip) + " is the palm itself: a finger needs at least one joint");

  // The path, tip first, up to the palm.
  std::vector<urdf::LinkConstSharedPtr> path{tip_link};
  while (path.back() != palm_link) {
    const urdf::LinkConstSharedPtr parent = path.back()->getParent();
    if (!parent) {
      for (urdf::LinkConstSharedPtr l = palm_link->getParent(); l; l = l->getParent())
        if (l == tip_link)
          fail("tip " + in_quotes(tip) + " is above palm " + in_quotes(palm) + " (an ancestor of it), not below it");
      fail("palm " + in_quotes(palm) + " is not an ancestor of tip " + in_quotes(tip) +
           ": they lie on different branches of the URDF tree");
    }
    path.push_back(parent);
  }
  std::reverse(path.begin(), path.end());  // palm first

  KDL::Chain chain;
  std::vector<double> lower, upper, effort;
  std::vector<const urdf::Joint*> joints;  // the moving ones, one per segment
  Pose mount = Pose::Identity();
  Pose to_here = Pose::Identity();  // from the current segment's link (or the palm) to the current link
  bool started = false;
  std::string seg_link;
  KDL::Joint seg_joint;
  Part seg;

  auto finish_segment = [&](const Pose& f_tip) {
    // KDL wants the segment's inertia in its tip frame (docs/decisions.md, "KDL's conventions").
    const Body b = seg.body.moved(f_tip.inverse());
    const Eigen::Matrix3d& I = b.inertia;
    const KDL::RigidBodyInertia inertia(b.mass, KDL::Vector(b.com.x(), b.com.y(), b.com.z()),
                                        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    chain.addSegment(KDL::Segment(seg_link, seg_joint, to_kdl(f_tip), inertia));
    shapes.push_back(std::move(seg.shapes));
  };

  for (size_t i = 1; i < path.size(); ++i) {
    const urdf::Link& link = *path[i];
    const urdf::Joint& j = *link.parent_joint;
    check_joint(j);
    const Pose origin = to_pose(j.parent_to_joint_origin_transform);
    if (!moving(j)) {  // folded into the pose to the next joint, its mass into the current segment
      to_here = to_here * origin;
      if (started) fold(link, to_here, reading, seg);
    } else {
      if (started)
        finish_segment(to_here * origin);
      else
        mount = to_here * origin;
      const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
      if (!(axis.norm() > 1e-12)) fail("joint " + in_quotes(j.name) + ": its <axis> is zero");
      const Eigen::Vector3d a = axis.normalized();
      const bool prismatic = j.type == urdf::Joint::PRISMATIC;
      seg_joint = KDL::Joint(j.name, KDL::Vector::Zero(), KDL::Vector(a.x(), a.y(), a.z()),
                             prismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
      joints.push_back(&j);
      seg_link = link.name;
      if (!link.inertial)
        fail("link " + in_quotes(link.name) + " (moved by joint " + in_quotes(j.name) +
             ") has no <inertial>: its mass is needed for M_r and g_r");
      seg = Part{link_body(link), link_shapes(link, reading)};
      to_here = Pose::Identity();
      started = true;
      if (j.type == urdf::Joint::CONTINUOUS) {
        lower.push_back(-kInf), upper.push_back(kInf);  // unbounded
      } else {
        if (!j.limits)
          fail("joint " + in_quotes(j.name) + ": a " + type_name(j.type) + " joint needs <limit lower upper>");
        if (!(j.limits->lower <= j.limits->upper))
          fail("joint " + in_quotes(j.name) + ": <limit> lower > upper");
        lower.push_back(j.limits->lower), upper.push_back(j.limits->upper);
      }
      effort.push_back(j.limits && j.limits->effort > 0.0 ? j.limits->effort : kInf);
    }
    // Fixed-attached links off the path, on a moving link or one fixed to it.
    if (started) {
      const urdf::Joint* next = i + 1 < path.size() ? path[i + 1]->parent_joint.get() : nullptr;
      add_fixed_subtree(link, to_here, next, seg_link, reading, seg);
    }
  }
  if (!started) fail("no moving joint between palm " + in_quotes(palm) + " and tip " + in_quotes(tip));
  finish_segment(to_here);  // the last segment ends at the tip link's frame

  auto vec = [](const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()).eval(); };
  return Finger(chain, vec(lower), vec(upper), vec(effort), palm_mount * mount, tip, couplings_of(joints, off_path));
}

// The palm's shapes: its own and those of every link fixed to it (directly
// or through other fixed links), in the palm's frame; moving joints lead to fingers.
void add_palm_shapes(const urdf::Link& link, const Pose& pose, const GeometryReading& reading,
                     std::vector<Shape>& shapes) {
  for (const Shape& s : link_shapes(link, reading)) shapes.push_back(s.placed(pose * s.pose()));
  for (size_t k = 0; k < link.child_joints.size(); ++k) {
    const auto& j = link.child_joints[k];
    if (moving(*j)) continue;
    if (const urdf::Link* c = child_of(link, k))
      add_palm_shapes(*c, pose * to_pose(j->parent_to_joint_origin_transform), reading, shapes);
  }
}

// Finger tips[i] of `model` (from `palm`, the palm at `palm_mount`) and its links' shapes into `parts`;
// its errors blame finger `blame`. `off_path` (when given) takes its <mimic>s whose leader is off its path.
void add_finger(UrdfHandParts& parts, const urdf::ModelInterface& model, const std::string& palm,
                const std::vector<std::string>& tips, size_t i, const GeometryReading& reading, const Pose& palm_mount,
                int blame, std::vector<OffPathMimic>* off_path = nullptr) {
  std::vector<std::vector<Shape>> shapes;
  try {
    parts.fingers.push_back(convert(model, palm, tips[i], reading, shapes, palm_mount, off_path));
  } catch (const MimicOffPath& e) {
    // A hand of several URDFs (no off_path): each file is its own robot, and its <mimic>s stay inside it.
    std::string on;
    for (size_t other = 0; other < tips.size() && on.empty(); ++other) {
      const std::vector<std::string> names = path_joints(model, palm, tips[other]);
      if (other != i && std::find(names.begin(), names.end(), e.leader) != names.end())
        on = " (it moves finger " + std::to_string(other + 1) + ", tip " + in_quotes(tips[other]) + ")";
    }
    throw UrdfHandError(UrdfHandError::Part::Finger, blame,
                        std::string("urdf: ") + e.what() + on +
                            ": in a hand of several URDFs a <mimic> ties joints of one finger only (fingers "
                            "that share an actuator come from one [hand] urdf), and graspopt will not drive the "
                            "two joints apart");
  } catch (const std::invalid_argument& e) {
    throw UrdfHandError(UrdfHandError::Part::Finger, blame, e.what());
  }
  parts.geometry.links.push_back(std::move(shapes));
  std::vector<std::string> names;
  for (unsigned k = 0; k < parts.fingers.back().chain().getNrOfSegments(); ++k)
    names.push_back(parts.fingers.back().chain().getSegment(k).getName());
  parts.geometry.link_names.push_back(std::move(names));
}

// The palm link's shapes (and its fixed links'), placed at `palm_mount`, into `parts`; errors blame the palm.
void add_palm(UrdfHandParts& parts, const urdf::ModelInterface& model, const std::string& palm,
              const GeometryReading& reading, const Pose& palm_mount, int blame) {
  try {
    if (reading.wanted) add_palm_shapes(*model.getLink(palm), palm_mount, reading, parts.geometry.palm);
  } catch (const std::invalid_argument& e) {
    throw UrdfHandError(UrdfHandError::Part::Palm, blame, e.what());
  }
}

// Finger i's joint m.follower tied to the listed finger whose path moves m.leader (through that finger's
// own coupling when the leader follows a joint of it): q = multiplier · q_leader + offset, by variable.
FingerCoupling finger_coupling(const std::vector<Finger>& fingers, size_t i, const OffPathMimic& m) {
  const Finger& follower = fingers[i];
  FingerCoupling c;
  c.follower_finger = static_cast<int>(i);
  const std::vector<int>& own = follower.joint_segments();
  c.follower_joint = static_cast<int>(std::find(own.begin(), own.end(), m.segment) - own.begin());
  for (size_t j = 0; j < fingers.size() && c.leader_finger < 0; ++j) {
    if (j == i) continue;
    const KDL::Chain& chain = fingers[j].chain();
    for (unsigned t = 0; t < chain.getNrOfSegments(); ++t) {
      if (chain.getSegment(t).getJoint().getName() != m.leader) continue;
      // q_t = C(t, k) q_k + c0(t): one independent joint k per segment's row.
      Eigen::Index k = 0;
      fingers[j].coupling().row(t).cwiseAbs().maxCoeff(&k);
      c.leader_finger = static_cast<int>(j);
      c.leader_joint = static_cast<int>(k);
      c.multiplier = m.multiplier * fingers[j].coupling()(t, k);
      c.offset = m.multiplier * fingers[j].coupling_offset()[t] + m.offset;
      break;
    }
  }
  if (c.leader_finger < 0)
    throw UrdfHandError(UrdfHandError::Part::Finger, static_cast<int>(i),
                        "urdf: joint " + in_quotes(m.follower) + " mimics joint " + in_quotes(m.leader) +
                            ", which is on neither this finger's palm-to-tip path nor another listed finger's: "
                            "a <mimic> ties joints of the fingers the hand lists");
  return c;
}

UrdfHandParts convert_all(const urdf::ModelInterfaceSharedPtr& model, const std::string& palm,
                          const std::vector<std::string>& tips, const GeometryReading& reading) {
  if (tips.empty()) fail("tips: name at least one tip link");
  if (!model->getLink(palm)) throw UrdfHandError(UrdfHandError::Part::Palm, -1, "urdf: palm: no link " + in_quotes(palm) + " in the URDF");
  UrdfHandParts parts;
  std::vector<std::vector<OffPathMimic>> off_path(tips.size());
  for (size_t i = 0; i < tips.size(); ++i)
    add_finger(parts, *model, palm, tips, i, reading, Pose::Identity(), static_cast<int>(i), &off_path[i]);
  for (size_t i = 0; i < tips.size(); ++i)
    for (const OffPathMimic& m : off_path[i]) parts.couplings.push_back(finger_coupling(parts.fingers, i, m));
  for (const FingerCoupling& c : parts.couplings)
    for (const FingerCoupling& d : parts.couplings)
      if (c.leader_finger == d.follower_finger && c.leader_joint == d.follower_joint)
        throw UrdfHandError(UrdfHandError::Part::Finger, c.follower_finger,
                            "urdf: joint " + in_quotes(joint_names(parts.fingers[c.follower_finger])[c.follower_joint]) +
                                " mimics a joint of another finger that mimics in turn: a <mimic> across fingers "
                                "must name a joint that moves on its own");
  add_palm(parts, *model, palm, reading, Pose::Identity(), -1);
  return parts;
}

// urdfdom's model of `text`, after graspopt's own checks of the text (urdf_checks.hpp) and
// before the links' shapes are trusted; `what` names the text in messages ("file 'x'").
urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& text, const std::string& what) {
  auto refuse = [&what](const std::string& problem) {
    return UrdfHandError(UrdfHandError::Part::File, -1, "urdf: " + what + ", " + problem);
  };
  internal::UrdfLinkCounts counts;
  try {
    counts = internal::check_urdf_text(text);
  } catch (const internal::UrdfTextError& e) {
    throw refuse(e.what());
  }
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model)
    throw UrdfHandError(UrdfHandError::Part::File, -1,
                        "urdf: " + what + " is not a valid URDF (urdfdom could not parse it; its message is on stderr)");
  try {
    internal::check_urdf_model(counts, *model);
  } catch (const internal::UrdfTextError& e) {
    throw refuse(e.what());
  }
  return model;
}

urdf::ModelInterfaceSharedPtr parse_file(const std::string& path) {
  std::string text;
  try {
    text = internal::read_input_file(path, kMaxUrdfFileBytes, "a URDF file");
  } catch (const internal::InputFileError& e) {
    throw UrdfHandError(UrdfHandError::Part::File, -1, "urdf: cannot open file " + in_quotes(path) + ": " + e.what());
  }
  return parse_urdf(text, "file " + in_quotes(path));
}

urdf::ModelInterfaceSharedPtr parse_text(const std::string& xml) { return parse_urdf(xml, "the URDF text"); }

}  // namespace

std::vector<Finger> urdf_fingers_from_string(const std::string& xml, const std::string& palm,
                                             const std::vector<std::string>& tips) {
  return convert_all(parse_text(xml), palm, tips, GeometryReading{}).fingers;
}

std::vector<Finger> load_urdf_fingers(const std::string& path, const std::string& palm,
                                      const std::vector<std::string>& tips) {
  return convert_all(parse_file(path), palm, tips, GeometryReading{}).fingers;
}

UrdfHandParts load_urdf_hand_parts(const std::string& path, const std::string& palm,
                                   const std::vector<std::string>& tips) {
  return convert_all(parse_file(path), palm, tips,
                     GeometryReading{true, std::filesystem::path(path).parent_path()});
}

UrdfHandParts urdf_hand_parts_from_string(const std::string& xml, const std::string& palm,
                                          const std::vector<std::string>& tips, const std::string& base_dir) {
  return convert_all(parse_text(xml), palm, tips, GeometryReading{true, std::filesystem::path(base_dir)});
}

UrdfHandParts load_urdf_hand_parts(const std::vector<UrdfFingerSource>& sources) {
  if (sources.empty()) fail("fingers: name at least one finger");
  std::map<std::string, urdf::ModelInterfaceSharedPtr> models;  // each file parsed once
  MeshCache meshes;
  UrdfHandParts parts;
  std::vector<size_t> palms_placed;  // the sources whose palm shapes are in (one per file, palm and mount)
  for (size_t i = 0; i < sources.size(); ++i) {
    const UrdfFingerSource& s = sources[i];
    const int blame = static_cast<int>(i);
    auto found = models.find(s.urdf);
    if (found == models.end()) {
      try {
        found = models.emplace(s.urdf, parse_file(s.urdf)).first;
      } catch (const UrdfHandError& e) {
        throw UrdfHandError(e.part(), blame, e.what());
      }
    }
    const urdf::ModelInterface& model = *found->second;
    if (!model.getLink(s.palm))
      throw UrdfHandError(UrdfHandError::Part::Palm, blame,
                          "urdf: palm: no link " + in_quotes(s.palm) + " in the URDF " + in_quotes(s.urdf));
    const GeometryReading reading{true, std::filesystem::path(s.urdf).parent_path(), &meshes};
    add_finger(parts, model, s.palm, {s.tip}, 0, reading, s.mount, blame);
    const bool placed = std::any_of(palms_placed.begin(), palms_placed.end(), [&](size_t k) {
      return sources[k].urdf == s.urdf && sources[k].palm == s.palm && sources[k].mount.matrix() == s.mount.matrix();
    });
    if (!placed) {
      add_palm(parts, model, s.palm, reading, s.mount, blame);
      palms_placed.push_back(i);
    }
  }
  return parts;
}

std::vector<std::string> joint_names(const Finger& finger) {
  std::vector<std::string> names;
  for (int s : finger.joint_segments()) names.push_back(finger.chain().getSegment(s).getJoint().getName());
  return names;
}

}  // namespace graspopt
