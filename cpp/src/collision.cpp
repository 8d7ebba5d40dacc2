// Collision geometry and its queries through FCL (docs/decisions.md,
// "Collision geometry (issue 14)").
#include "graspopt/collision.hpp"

#include <kdl/chain.hpp>
#include <kdl/segment.hpp>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace graspopt {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void require_size(double value, const char* shape, const char* what) {
  if (!(std::isfinite(value) && value > 0.0))
    throw std::invalid_argument(std::string(shape) + ": " + what + " must be finite and positive");
}

void require_pose(const Pose& pose, const char* shape) {
  if (!pose.matrix().allFinite()) throw std::invalid_argument(std::string(shape) + ": its pose is not finite");
}

std::string numbers(std::initializer_list<double> values, const char* between) {
  std::ostringstream s;
  bool first = true;
  for (double v : values) {
    s << (first ? "" : between) << v;
    first = false;
  }
  return s.str();
}

}  // namespace

Shape::Shape(Kind kind, std::shared_ptr<const fcl::CollisionGeometry<double>> geometry, const Pose& pose,
             std::string description)
    : kind_(kind), geometry_(std::move(geometry)), pose_(pose), description_(std::move(description)) {}

Shape Shape::box(const Eigen::Vector3d& sides, const Pose& pose) {
  for (int i = 0; i < 3; ++i) require_size(sides[i], "box", "each side");
  require_pose(pose, "box");
  return Shape(Kind::Box, std::make_shared<fcl::Boxd>(sides), pose,
               "box " + numbers({sides.x(), sides.y(), sides.z()}, " x "));
}

Shape Shape::sphere(double radius, const Pose& pose) {
  require_size(radius, "sphere", "radius");
  require_pose(pose, "sphere");
  return Shape(Kind::Sphere, std::make_shared<fcl::Sphered>(radius), pose, "sphere r " + numbers({radius}, ""));
}

Shape Shape::cylinder(double radius, double length, const Pose& pose) {
  require_size(radius, "cylinder", "radius");
  require_size(length, "cylinder", "length");
  require_pose(pose, "cylinder");
  return Shape(Kind::Cylinder, std::make_shared<fcl::Cylinderd>(radius, length), pose,
               "cylinder r " + numbers({radius}, "") + " length " + numbers({length}, ""));
}

Shape Shape::capsule(double radius, double length, const Pose& pose) {
  require_size(radius, "capsule", "radius");
  if (!(std::isfinite(length) && length >= 0.0))
    throw std::invalid_argument("capsule: length must be finite and non-negative");
  require_pose(pose, "capsule");
  return Shape(Kind::Capsule, std::make_shared<fcl::Capsuled>(radius, length), pose,
               "capsule r " + numbers({radius}, "") + " length " + numbers({length}, ""));
}

Shape Shape::mesh(const TriangleMesh& mesh, const Pose& pose) {
  require_pose(pose, "mesh");
  if (mesh.triangles.empty()) throw std::invalid_argument("mesh: it has no triangles");
  const int n = static_cast<int>(mesh.vertices.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      if (mesh.triangles[t][c] < 0 || mesh.triangles[t][c] >= n)
        throw std::invalid_argument("mesh: triangle " + std::to_string(t) + " refers to vertex " +
                                    std::to_string(mesh.triangles[t][c]) + ", not among its " + std::to_string(n));
  for (const auto& v : mesh.vertices)
    if (!v.allFinite()) throw std::invalid_argument("mesh: a vertex is not finite");
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t.x(), t.y(), t.z());
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(triangles.size()), n);
  model->addSubModel(mesh.vertices, triangles);
  model->endModel();
  model->computeLocalAABB();
  return Shape(Kind::Mesh, model, pose,
               "mesh of " + std::to_string(mesh.triangles.size()) + " triangles");
}

Shape Shape::fcl(std::shared_ptr<const fcl::CollisionGeometry<double>> geometry, const Pose& pose) {
  if (!geometry) throw std::invalid_argument("fcl shape: the geometry is null");
  require_pose(pose, "fcl shape");
  return Shape(Kind::Fcl, std::move(geometry), pose, "fcl geometry");
}

Shape Shape::placed(const Pose& pose) const {
  require_pose(pose, "shape");
  Shape s = *this;
  s.pose_ = pose;
  return s;
}

Clearance shape_clearance(const Shape& a, const Pose& frame_a, const Shape& b, const Pose& frame_b) {
  const fcl::Transform3d ta = frame_a * a.pose(), tb = frame_b * b.pose();
  Clearance c;
  // FCL 0.7's distance between a mesh and an overlapping shape is not
  // defined (it can return an unset value): ask collide() first there.
  if (a.kind() == Shape::Kind::Mesh || b.kind() == Shape::Kind::Mesh || a.kind() == Shape::Kind::Fcl ||
      b.kind() == Shape::Kind::Fcl) {
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    if (fcl::collide(a.geometry().get(), ta, b.geometry().get(), tb, request, result) > 0) {
      c.colliding = true;
      return c;
    }
  }
  fcl::DistanceRequestd request;  // GJK to its default 1e-6 m; exact closed forms where FCL has them
  fcl::DistanceResultd result;
  fcl::distance(a.geometry().get(), ta, b.geometry().get(), tb, request, result);
  // FCL reports an overlap as a distance ≤ 0 (−1 or a depth, by pair); graspopt reports 0 and colliding.
  c.colliding = !(result.min_distance > 0.0);
  c.distance = c.colliding ? 0.0 : result.min_distance;
  return c;
}

Clearance shapes_clearance(const std::vector<Shape>& a, const Pose& frame_a, const std::vector<Shape>& b,
                           const Pose& frame_b) {
  Clearance best;
  best.distance = kInf;
  for (const Shape& sa : a)
    for (const Shape& sb : b) {
      const Clearance c = shape_clearance(sa, frame_a, sb, frame_b);
      if (c.distance < best.distance || (c.colliding && !best.colliding)) best = c;
      if (best.colliding) return best;  // nothing is nearer than an overlap
    }
  return best;
}

std::vector<Pose> link_frames(const Finger& finger, const Pose& base, const Eigen::VectorXd& q) {
  if (q.size() != finger.joints())
    throw std::invalid_argument("finger " + finger.name() + ": q has " + std::to_string(q.size()) + " angles, not " +
                                std::to_string(finger.joints()));
  // FCL aborts the process on a NaN transform: every query reaches it through here.
  if (!q.allFinite()) throw std::invalid_argument("finger " + finger.name() + ": q is not finite");
  if (!base.matrix().allFinite()) throw std::invalid_argument("base: the pose is not finite");
  std::vector<Pose> frames;
  Pose at = base * finger.mount();
  const KDL::Chain& chain = finger.chain();
  for (unsigned k = 0; k < chain.getNrOfSegments(); ++k) {
    const KDL::Segment& seg = chain.getSegment(k);
    // Not seg.pose(q): KDL joints cache their last pose, which races between threads.
    const KDL::Vector axis = seg.getJoint().JointAxis();
    at = at * Eigen::AngleAxisd(q[k], Eigen::Vector3d(axis.x(), axis.y(), axis.z()).normalized());
    frames.push_back(at);
    const KDL::Frame& f = seg.getFrameToTip();
    Pose tip = Pose::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) tip.linear()(r, c) = f.M(r, c);
    tip.translation() = Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z());
    at = at * tip;
  }
  frames.push_back(at);  // the tip link's frame
  return frames;
}

namespace {

void check_fits(const std::vector<Finger>& fingers, const HandGeometry& g, const std::vector<Eigen::VectorXd>* q) {
  if (g.links.size() != fingers.size() || g.link_names.size() != fingers.size())
    throw std::invalid_argument("hand geometry: it describes " + std::to_string(g.links.size()) + " fingers, the hand has " +
                                std::to_string(fingers.size()));
  for (size_t i = 0; i < fingers.size(); ++i)
    if (static_cast<int>(g.links[i].size()) != fingers[i].joints() ||
        static_cast<int>(g.link_names[i].size()) != fingers[i].joints())
      throw std::invalid_argument("hand geometry: finger " + fingers[i].name() + " has " +
                                  std::to_string(fingers[i].joints()) + " links, its geometry " +
                                  std::to_string(g.links[i].size()));
  if (q && q->size() != fingers.size())
    throw std::invalid_argument("q: " + std::to_string(q->size()) + " joint vectors for " +
                                std::to_string(fingers.size()) + " fingers");
}

std::string link_label(const std::vector<Finger>& fingers, const HandGeometry& g, size_t i, size_t k) {
  return fingers[i].name() + "/" + g.link_names[i][k];
}

// Keeps the nearer of `best` and `c`, labelling `c` with its pair.
void keep_nearer(Clearance& best, Clearance c, std::string first, std::string second) {
  if (c.distance < best.distance || (c.colliding && !best.colliding)) {
    c.first = std::move(first);
    c.second = std::move(second);
    best = std::move(c);
  }
}

Clearance nothing_yet() {
  Clearance c;
  c.distance = kInf;
  return c;
}

}  // namespace

Clearance finger_finger_clearance(const std::vector<Finger>& fingers, const HandGeometry& geometry,
                                  const std::vector<Eigen::VectorXd>& q, const Pose& base) {
  check_fits(fingers, geometry, &q);
  std::vector<std::vector<Pose>> frames;
  for (size_t i = 0; i < fingers.size(); ++i) {
    frames.push_back(link_frames(fingers[i], base, q[i]));
    frames.back().pop_back();  // links only, not the tip frame
  }
  Clearance best = nothing_yet();
  for (size_t i = 0; i < fingers.size(); ++i)
    for (size_t k = 0; k < frames[i].size(); ++k)
      for (size_t j = i; j < fingers.size(); ++j)
        for (size_t m = (j == i ? k + 2 : 0); m < frames[j].size(); ++m) {  // same finger: not adjacent
          keep_nearer(best, shapes_clearance(geometry.links[i][k], frames[i][k], geometry.links[j][m], frames[j][m]),
                      link_label(fingers, geometry, i, k), link_label(fingers, geometry, j, m));
          if (best.colliding) return best;
        }
  return best;
}

Clearance finger_palm_clearance(const std::vector<Finger>& fingers, const HandGeometry& geometry,
                                const std::vector<Eigen::VectorXd>& q, const Pose& base) {
  check_fits(fingers, geometry, &q);
  Clearance best = nothing_yet();
  for (size_t i = 0; i < fingers.size(); ++i) {
    const std::vector<Pose> frames = link_frames(fingers[i], base, q[i]);
    for (size_t k = 1; k + 1 < frames.size(); ++k) {  // the first link sits on the palm
      keep_nearer(best, shapes_clearance(geometry.palm, base, geometry.links[i][k], frames[k]), "palm",
                  link_label(fingers, geometry, i, k));
      if (best.colliding) return best;
    }
  }
  return best;
}

std::vector<Clearance> finger_object_clearances(const std::vector<Finger>& fingers, const HandGeometry& geometry,
                                                int finger, const Eigen::VectorXd& q, const Pose& base,
                                                const std::vector<Shape>& object, const Pose& object_pose) {
  check_fits(fingers, geometry, nullptr);
  if (finger < 0 || finger >= static_cast<int>(fingers.size()))
    throw std::invalid_argument("finger index " + std::to_string(finger) + " is not among the " +
                                std::to_string(fingers.size()) + " fingers");
  const std::vector<Pose> frames = link_frames(fingers[finger], base, q);
  std::vector<Clearance> out;
  for (size_t k = 0; k + 1 < frames.size(); ++k) {
    Clearance c = nothing_yet();
    keep_nearer(c, shapes_clearance(geometry.links[finger][k], frames[k], object, object_pose),
                link_label(fingers, geometry, finger, k), "object");
    out.push_back(c);
  }
  return out;
}

Clearance palm_object_clearance(const HandGeometry& geometry, const Pose& base, const std::vector<Shape>& object,
                                const Pose& object_pose) {
  Clearance c = nothing_yet();
  keep_nearer(c, shapes_clearance(geometry.palm, base, object, object_pose), "palm", "object");
  return c;
}

}  // namespace graspopt
