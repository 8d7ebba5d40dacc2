// Collision geometry and its queries through FCL (docs/decisions.md,
// "Collision geometry").
#include "graspopt/collision.hpp"
#include "graspopt/shape_triangles.hpp"

#include "convex_solid.hpp"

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

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace graspopt {
namespace {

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
             std::string description, Eigen::Vector3d local_centre, double bound_radius)
    : kind_(kind),
      geometry_(std::move(geometry)),
      pose_(pose),
      description_(std::move(description)),
      local_centre_(local_centre),
      bound_radius_(bound_radius) {}

Shape Shape::box(const Eigen::Vector3d& sides, const Pose& pose) {
  for (int i = 0; i < 3; ++i) require_size(sides[i], "box", "each side");
  require_pose(pose, "box");
  return Shape(Kind::Box, std::make_shared<fcl::Boxd>(sides), pose,
               "box " + numbers({sides.x(), sides.y(), sides.z()}, " x "), Eigen::Vector3d::Zero(), 0.5 * sides.norm());
}

Shape Shape::sphere(double radius, const Pose& pose) {
  require_size(radius, "sphere", "radius");
  require_pose(pose, "sphere");
  return Shape(Kind::Sphere, std::make_shared<fcl::Sphered>(radius), pose, "sphere r " + numbers({radius}, ""),
               Eigen::Vector3d::Zero(), radius);
}

Shape Shape::cylinder(double radius, double length, const Pose& pose) {
  require_size(radius, "cylinder", "radius");
  require_size(length, "cylinder", "length");
  require_pose(pose, "cylinder");
  return Shape(Kind::Cylinder, std::make_shared<fcl::Cylinderd>(radius, length), pose,
               "cylinder r " + numbers({radius}, "") + " length " + numbers({length}, ""), Eigen::Vector3d::Zero(),
               std::hypot(radius, 0.5 * length));
}

Shape Shape::capsule(double radius, double length, const Pose& pose) {
  require_size(radius, "capsule", "radius");
  if (!(std::isfinite(length) && length >= 0.0))
    throw std::invalid_argument("capsule: length must be finite and non-negative");
  require_pose(pose, "capsule");
  return Shape(Kind::Capsule, std::make_shared<fcl::Capsuled>(radius, length), pose,
               "capsule r " + numbers({radius}, "") + " length " + numbers({length}, ""), Eigen::Vector3d::Zero(),
               radius + 0.5 * length);
}

std::optional<TriangleMesh> shape_triangles(const Shape& shape) {
  const auto* model = shape.kind() == Shape::Kind::Mesh
                          ? dynamic_cast<const fcl::BVHModel<fcl::OBBRSSd>*>(shape.geometry().get())
                          : nullptr;
  if (!model) return std::nullopt;
  TriangleMesh out;
  out.vertices.assign(model->vertices, model->vertices + model->num_vertices);
  for (int t = 0; t < model->num_tris; ++t) {
    const fcl::Triangle& tri = model->tri_indices[t];
    out.triangles.emplace_back(static_cast<int>(tri[0]), static_cast<int>(tri[1]), static_cast<int>(tri[2]));
  }
  return out;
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
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  double radius = 0.0;
  for (const auto& v : mesh.vertices) radius = std::max(radius, (v - centre).norm());
  return Shape(Kind::Mesh, model, pose, "mesh of " + std::to_string(mesh.triangles.size()) + " triangles", centre,
               radius * (1.0 + 1e-12));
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

Shape Shape::with_source(ShapeSource source) const {
  Shape s = *this;
  s.source_ = std::move(source);
  return s;
}

namespace {

// Does the ray p + t d (t > 0) cross triangle (a, b, c)? (Möller–Trumbore.)
bool ray_crosses(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 const Eigen::Vector3d& c) {
  double t = 0.0;
  return geometry::line_meets_triangle(p, d, a, b, c, t) && t > 0.0;
}

// The distance from p to triangle (a, b, c) (Ericson, Real-Time Collision Detection, 5.1.5).
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

}  // namespace

double signed_distance(const Shape& shape, const Eigen::Vector3d& point) {
  if (!point.allFinite()) throw std::invalid_argument("signed_distance: the point is not finite");
  const Eigen::Vector3d p = shape.pose().inverse() * point;  // in the solid's own frame
  const fcl::CollisionGeometry<double>& g = *shape.geometry();
  switch (shape.kind()) {
    case Shape::Kind::Box: {
      const Eigen::Vector3d h = 0.5 * static_cast<const fcl::Boxd&>(g).side;
      const Eigen::Vector3d q = p.cwiseAbs() - h;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case Shape::Kind::Sphere: return p.norm() - static_cast<const fcl::Sphered&>(g).radius;
    case Shape::Kind::Cylinder: {
      const auto& c = static_cast<const fcl::Cylinderd&>(g);
      const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - c.radius, std::abs(p.z()) - 0.5 * c.lz);
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case Shape::Kind::Capsule: {
      const auto& c = static_cast<const fcl::Capsuled&>(g);
      const double z = std::clamp(p.z(), -0.5 * c.lz, 0.5 * c.lz);
      return (p - Eigen::Vector3d(0.0, 0.0, z)).norm() - c.radius;
    }
    case Shape::Kind::Mesh: {
      const auto& m = static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(g);
      double d = kInf;
      int crossings = 0;
      const Eigen::Vector3d ray = Eigen::Vector3d(0.5773, 0.6137, 0.5389).normalized();  // no axis, no diagonal
      for (int t = 0; t < m.num_tris; ++t) {
        const fcl::Triangle& tri = m.tri_indices[t];
        const Eigen::Vector3d &a = m.vertices[tri[0]], &b = m.vertices[tri[1]], &c = m.vertices[tri[2]];
        d = std::min(d, point_triangle_distance(p, a, b, c));
        crossings += ray_crosses(p, ray, a, b, c) ? 1 : 0;
      }
      return crossings % 2 == 1 ? -d : d;
    }
    case Shape::Kind::Fcl: break;
  }
  const Shape probe = Shape::sphere(1e-12, Pose(Eigen::Translation3d(point)));
  const Clearance c = shape_clearance(shape, Pose::Identity(), probe, Pose::Identity());
  return c.colliding ? 0.0 : c.distance + 1e-12;
}

double plane_height(const Shape& shape, const Pose& frame, const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  const Pose at = frame * shape.pose();
  const Eigen::Vector3d n = at.linear().transpose() * normal;  // the normal in the shape's own frame
  const double centre = normal.dot(at.translation() - point);
  const fcl::CollisionGeometry<double>& g = *shape.geometry();
  switch (shape.kind()) {
    case Shape::Kind::Box: {
      const Eigen::Vector3d h = 0.5 * static_cast<const fcl::Boxd&>(g).side;
      return centre - n.cwiseAbs().dot(h);
    }
    case Shape::Kind::Sphere: return centre - static_cast<const fcl::Sphered&>(g).radius;
    case Shape::Kind::Cylinder: {  // axis z: the rim's lowest point
      const auto& c = static_cast<const fcl::Cylinderd&>(g);
      return centre - 0.5 * c.lz * std::abs(n.z()) - c.radius * std::hypot(n.x(), n.y());
    }
    case Shape::Kind::Capsule: {
      const auto& c = static_cast<const fcl::Capsuled&>(g);
      return centre - 0.5 * c.lz * std::abs(n.z()) - c.radius;
    }
    case Shape::Kind::Mesh: {
      const auto& m = static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(g);
      double lowest = kInf;
      for (int v = 0; v < m.num_vertices; ++v) lowest = std::min(lowest, n.dot(m.vertices[v]));
      return centre + lowest;
    }
    case Shape::Kind::Fcl: break;
  }
  return normal.dot(frame * shape.bound_centre() - point) - shape.bound_radius();
}

void DisabledPairs::add(const std::string& link1, const std::string& link2) {
  auto key = link1 < link2 ? std::make_pair(link1, link2) : std::make_pair(link2, link1);
  const auto at = std::lower_bound(pairs_.begin(), pairs_.end(), key);
  if (at == pairs_.end() || *at != key) pairs_.insert(at, std::move(key));
}

bool DisabledPairs::contains(const std::string& link1, const std::string& link2) const {
  const auto key = link1 < link2 ? std::make_pair(link1, link2) : std::make_pair(link2, link1);
  return std::binary_search(pairs_.begin(), pairs_.end(), key);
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

namespace {

bool pair_disabled(const DisabledPairs* disabled, const Shape& a, const Shape& b) {
  return disabled && !disabled->empty() && disabled->contains(a.source().link, b.source().link);
}

// shapes_clearance leaving out the pairs `disabled` holds, and a's shape `skip_a` (≥ 0).
Clearance shapes_clearance_except(const std::vector<Shape>& a, const Pose& frame_a, const std::vector<Shape>& b,
                                  const Pose& frame_b, const DisabledPairs* disabled, int skip_a = -1) {
  Clearance best;
  best.distance = kInf;
  for (size_t ia = 0; ia < a.size(); ++ia) {
    if (static_cast<int>(ia) == skip_a) continue;
    const Shape& sa = a[ia];
    for (const Shape& sb : b) {
      if (pair_disabled(disabled, sa, sb)) continue;
      const Clearance c = shape_clearance(sa, frame_a, sb, frame_b);
      if (c.distance < best.distance || (c.colliding && !best.colliding)) best = c;
      if (best.colliding) return best;  // nothing is nearer than an overlap
    }
  }
  return best;
}

}  // namespace

Clearance shapes_clearance(const std::vector<Shape>& a, const Pose& frame_a, const std::vector<Shape>& b,
                           const Pose& frame_b) {
  return shapes_clearance_except(a, frame_a, b, frame_b, nullptr);
}

bool shapes_apart(const std::vector<Shape>& a, const Pose& frame_a, const std::vector<Shape>& b, const Pose& frame_b,
                  double touch, const DisabledPairs* disabled) {
  for (const Shape& sa : a) {
    const Eigen::Vector3d ca = frame_a * sa.bound_centre();
    for (const Shape& sb : b) {
      // The spheres more than `touch` apart: so are the solids inside them.
      if ((ca - frame_b * sb.bound_centre()).norm() - sa.bound_radius() - sb.bound_radius() > touch) continue;
      if (pair_disabled(disabled, sa, sb)) continue;
      const Clearance c = shape_clearance(sa, frame_a, sb, frame_b);
      if (c.colliding || c.distance <= touch) return false;
    }
  }
  return true;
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
  Eigen::VectorXd coupled;  // only a coupled finger pays for the copy
  if (finger.coupled()) coupled = finger.full_configuration(q);
  const Eigen::VectorXd& q_full = finger.coupled() ? coupled : q;
  for (unsigned k = 0; k < chain.getNrOfSegments(); ++k) {
    const KDL::Segment& seg = chain.getSegment(k);
    // Not seg.pose(q): KDL joints cache their last pose, which races between threads.
    const KDL::Vector axis = seg.getJoint().JointAxis();
    const Eigen::Vector3d a = Eigen::Vector3d(axis.x(), axis.y(), axis.z()).normalized();
    if (finger.segment_kinds()[k] == JointKind::Prismatic)
      at = at * Eigen::Translation3d(q_full[k] * a);
    else
      at = at * Eigen::AngleAxisd(q_full[k], a);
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
    if (static_cast<int>(g.links[i].size()) != fingers[i].segments() ||
        static_cast<int>(g.link_names[i].size()) != fingers[i].segments())
      throw std::invalid_argument("hand geometry: finger " + fingers[i].name() + " has " +
                                  std::to_string(fingers[i].segments()) + " links, its geometry " +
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
          keep_nearer(best,
                      shapes_clearance_except(geometry.links[i][k], frames[i][k], geometry.links[j][m], frames[j][m],
                                              &geometry.disabled),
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
      keep_nearer(best, shapes_clearance_except(geometry.palm, base, geometry.links[i][k], frames[k], &geometry.disabled),
                  "palm",
                  link_label(fingers, geometry, i, k));
      if (best.colliding) return best;
    }
  }
  return best;
}

std::vector<Clearance> finger_object_clearances(const std::vector<Finger>& fingers, const HandGeometry& geometry,
                                                int finger, const Eigen::VectorXd& q, const Pose& base,
                                                const std::vector<Shape>& object, const Pose& object_pose,
                                                int skip_tip_shape) {
  check_fits(fingers, geometry, nullptr);
  if (finger < 0 || finger >= static_cast<int>(fingers.size()))
    throw std::invalid_argument("finger index " + std::to_string(finger) + " is not among the " +
                                std::to_string(fingers.size()) + " fingers");
  const std::vector<std::vector<Shape>>& links = geometry.links[finger];
  if (skip_tip_shape >= static_cast<int>(links.back().size()))
    throw std::invalid_argument("skip_tip_shape " + std::to_string(skip_tip_shape) + ": the last link has " +
                                std::to_string(links.back().size()) + " shapes");
  const std::vector<Pose> frames = link_frames(fingers[finger], base, q);
  std::vector<Clearance> out;
  for (size_t k = 0; k + 1 < frames.size(); ++k) {
    const int skip = k + 2 == frames.size() ? skip_tip_shape : -1;  // the last link's
    Clearance c = nothing_yet();
    keep_nearer(c, shapes_clearance_except(links[k], frames[k], object, object_pose, nullptr, skip),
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
