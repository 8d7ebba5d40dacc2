#include "graspopt/scenario.hpp"

#include "graspopt/candidates.hpp"
#include "graspopt/errors.hpp"
#include "graspopt/geometry.hpp"
#include "graspopt/hand_model.hpp"
#include "graspopt/urdf_hand.hpp"

#include "convex_solid.hpp"
#include "mesh_solid.hpp"

#include <kdl/chain.hpp>
#include <kdl/segment.hpp>

#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace graspopt {

const std::vector<FingerCoupling>& Hand::couplings() const {
  static const std::vector<FingerCoupling> none;
  return urdf ? urdf->couplings() : none;
}

Pose palm_pose(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) {
  Pose p = Pose::Identity();
  p.linear() = rotation;
  p.translation() = position;
  return p;
}

Pose SearchSpace::palm(size_t b) const {
  return palm_pose(bases[b], rotations.empty() ? Eigen::Matrix3d::Identity() : rotations[b]);
}

const char* to_string(Objective objective) {
  return objective == Objective::MaxTorque ? "max_torque" : "max_torque_ratio";
}

Eigen::VectorXd objective_torque_limits(const Scenario& s) {
  if (s.objective == Objective::MaxTorque) return Eigen::VectorXd();
  int joints = 0;
  for (const Finger& f : s.hand.fingers) joints += f.joints();
  Eigen::VectorXd limits(joints);
  int at = 0;
  for (const Finger& f : s.hand.fingers) limits.segment(at, f.joints()) = f.effort_limits(), at += f.joints();
  return limits;
}

namespace {

// A URDF finger's numbers (its links' masses, inertias and frames) within
// kMaxMagnitude, named by the URDF's own link; a finger of links checks its
// links when it is made.
void check_urdf_magnitudes(const Finger& f, size_t i) {
  for (const KDL::Segment& segment : f.chain().segments) {
    const KDL::RigidBodyInertia& inertia = segment.getInertia();
    const KDL::RotationalInertia rot = inertia.getRotationalInertia();
    const KDL::Frame origin = segment.getFrameToTip();
    const double numbers[] = {inertia.getMass(), inertia.getCOG().x(), inertia.getCOG().y(), inertia.getCOG().z(),
                              rot.data[0], rot.data[1], rot.data[2], rot.data[4], rot.data[5], rot.data[8],
                              origin.p.x(), origin.p.y(), origin.p.z()};
    for (double x : numbers)
      if (!(std::abs(x) <= kMaxMagnitude)) {
        std::ostringstream msg;
        msg << "link '" << segment.getName() << "' (finger " << i + 1 << "): a mass, inertia or origin of " << x
            << ", beyond the largest magnitude graspopt accepts (" << kMaxMagnitude << " in SI units)";
        throw FieldError("hand.urdf", msg.str());
      }
  }
}

// One obstacle as step 1 takes it (the reader names the same fields).
void validate_obstacle(const Scenario& s, const Obstacle& o, const std::string& name) {
  const bool planar = s.space == Space::Planar;
  if (o.kind == Obstacle::Kind::Plane) {
    check::bounded(o.point, name + ".point");
    check::bounded(o.normal, name + ".normal");
    if (!(std::abs(o.normal.norm() - 1.0) <= 1e-9)) throw FieldError(name + ".normal", "must be a unit vector");
    if (planar && (o.point.z() != 0.0 || o.normal.z() != 0.0))
      throw FieldError(name, "a planar scenario's plane is a line in z = 0 (no z components)");
    return;
  }
  check::bounded(Eigen::MatrixXd(o.pose.matrix()), name + ".pose");
  if (o.kind == Obstacle::Kind::Box) {
    check::bounded(o.size, name + ".size");
    if (!(o.size.minCoeff() > 0.0)) throw FieldError(name + ".size", "expected positive side lengths");
  } else {
    if (planar) throw FieldError(name + ".shape", "a planar scenario takes planes and boxes, not meshes");
    if (o.surface.triangles.empty()) throw FieldError(name + ".file", "the mesh has no triangles");
  }
}

}  // namespace

void validate(const Scenario& s) {
  if (s.hand.fingers.empty()) throw FieldError("hand.fingers", "a hand needs at least one finger");
  for (size_t i = 0; i < s.hand.fingers.size(); ++i) {
    if (s.hand.fingers[i].links().empty()) check_urdf_magnitudes(s.hand.fingers[i], i);
    check::bounded(Eigen::MatrixXd(s.hand.fingers[i].mount().matrix()),
                   "hand.fingers[" + std::to_string(i) + "].mount");
  }
  if (s.objective == Objective::MaxTorqueRatio)
    for (size_t i = 0; i < s.hand.fingers.size(); ++i)
      for (int k = 0; k < s.hand.fingers[i].joints(); ++k)
        if (!std::isfinite(s.hand.fingers[i].effort_limits()[k])) {
          const std::string why = "the objective max_torque_ratio needs a torque limit on every joint";
          if (s.hand.fingers[i].links().empty())  // from a URDF: its joint names the place
            throw FieldError(s.hand.urdf && s.hand.urdf->urdf().empty() ? "hand.fingers[" + std::to_string(i) + "].urdf"
                                                                       : std::string("hand.urdf"),
                             "joint '" + joint_names(s.hand.fingers[i])[static_cast<size_t>(k)] +
                                              "' (finger " + std::to_string(i + 1) + ") has no <limit effort>; " + why);
          throw FieldError("hand.fingers[" + std::to_string(i) + "].links[" + std::to_string(k) + "].torque_limit", why);
        }
  for (size_t i = 0; i < s.hand.base_segments.size(); ++i) {
    check::bounded(s.hand.base_segments[i].first, "hand.base_segments[" + std::to_string(i) + "]");
    check::bounded(s.hand.base_segments[i].second, "hand.base_segments[" + std::to_string(i) + "]");
  }
  validate(s.object);
  if (s.object.candidates.size() < s.hand.fingers.size())
    throw FieldError("object.candidates", "fewer candidate points than fingers");
  if (s.poses.empty()) throw FieldError("poses", "the workspace needs at least one pose");
  check::bounded(Eigen::MatrixXd(s.reference_pose.matrix()), "reference_pose");
  for (size_t p = 0; p < s.poses.size(); ++p) check::bounded(Eigen::MatrixXd(s.poses[p].matrix()), "poses[" + std::to_string(p) + "]");
  const int D = wrench_dim(s.space);
  if (s.sets.accelerations.size() != s.poses.size())
    throw FieldError("sets.accelerations", "expected one vertex list per pose (" +
                                std::to_string(s.poses.size()) + "), got " + std::to_string(s.sets.accelerations.size()));
  if (s.sets.wrenches.size() != s.poses.size())
    throw FieldError("sets.wrenches", "expected one vertex list per pose (" + std::to_string(s.poses.size()) +
                                "), got " + std::to_string(s.sets.wrenches.size()));
  for (size_t p = 0; p < s.poses.size(); ++p) {
    const std::string ip = "[" + std::to_string(p) + "]";
    if (s.sets.accelerations[p].empty()) throw FieldError("sets.accelerations" + ip, "empty vertex list");
    if (s.sets.wrenches[p].empty()) throw FieldError("sets.wrenches" + ip, "empty vertex list");
    for (size_t j = 0; j < s.sets.accelerations[p].size(); ++j) {
      const std::string name = "sets.accelerations" + ip + "[" + std::to_string(j) + "]";
      check::size(s.sets.accelerations[p][j], D, name);
      check::bounded(s.sets.accelerations[p][j], name);
    }
    for (size_t j = 0; j < s.sets.wrenches[p].size(); ++j) {
      const std::string name = "sets.wrenches" + ip + "[" + std::to_string(j) + "]";
      check::size(s.sets.wrenches[p][j].wrench, D, name + ".wrench");
      check::bounded(s.sets.wrenches[p][j].wrench, name + ".wrench");
      check::bounded(s.sets.wrenches[p][j].gravity, name + ".gravity");
    }
  }
  if (s.search.bases.empty()) throw FieldError("search.bases", "the base grid has no points");
  for (size_t b = 0; b < s.search.bases.size(); ++b) check::bounded(s.search.bases[b], "search.bases[" + std::to_string(b) + "]");
  if (!s.search.rotations.empty()) {
    if (s.space == Space::Planar) throw FieldError("search.rotations", "a planar palm does not turn (leave it empty)");
    if (s.search.rotations.size() != s.search.bases.size())
      throw FieldError("search.rotations", "expected one rotation per base (" + std::to_string(s.search.bases.size()) +
                                               "), got " + std::to_string(s.search.rotations.size()));
    for (size_t b = 0; b < s.search.rotations.size(); ++b) {
      const Eigen::Matrix3d& r = s.search.rotations[b];
      const std::string name = "search.rotations[" + std::to_string(b) + "]";
      check::finite(r, name);
      if (!(r.transpose() * r).isIdentity(1e-9) || !(r.determinant() > 0.0))
        throw FieldError(name, "must be a rotation (orthonormal, determinant +1)");
    }
  }
  if (s.search.grid_nx * s.search.grid_ny != 0 &&
      static_cast<size_t>(s.search.grid_nx) * static_cast<size_t>(s.search.grid_ny) != s.search.bases.size())
    throw FieldError("search.grid", "nx · ny must equal the number of bases");
  count_candidates(s);  // refuses, at load time, a search space too large to count
  check::non_negative(s.search.enveloping_tolerance, "search.enveloping_tolerance");
  check::bounded(s.search.enveloping_tolerance, "search.enveloping_tolerance");
  check::non_negative(s.search.touch_tolerance, "search.touch_tolerance");
  check::bounded(s.search.touch_tolerance, "search.touch_tolerance");
  for (size_t i = 0; i < s.obstacles.size(); ++i) validate_obstacle(s, s.obstacles[i], "obstacles[" + std::to_string(i) + "]");
  if (s.space == Space::Planar) {
    // A fingertip contact is a point of a side with the side's inward normal.
    const geometry::ConvexPolygon polygon(s.object.vertices);
    for (size_t i = 0; i < s.object.candidates.size(); ++i) {
      const CandidatePoint& c = s.object.candidates[i];
      const std::string name = "object.candidates[" + std::to_string(i) + "]";
      bool on_side = false, inward = false;
      for (size_t e = 0; e < polygon.normals.size(); ++e) {
        const Eigen::Vector2d a = polygon.vertices[e], b = polygon.vertices[(e + 1) % polygon.vertices.size()];
        const double t = (c.point.head<2>() - a).dot(b - a) / (b - a).squaredNorm();
        if (std::abs(polygon.edge_distance(static_cast<int>(e), c.point.head<2>())) <= s.search.touch_tolerance &&
            t >= -1e-12 && t <= 1.0 + 1e-12) {
          on_side = true;
          inward = inward || c.normal.head<2>().dot(-polygon.normals[e]) > 0.0;
        }
      }
      if (!on_side) throw FieldError(name + ".point", "must lie on a side of the object's polygon");
      if (!inward) throw FieldError(name + ".normal", "must point into the object");
    }
  }
  if (s.space == Space::Spatial && s.object.surface.triangles.empty())
    throw FieldError("object.surface", "a spatial object is a solid: give its surface");
  if (s.space == Space::Planar && !s.object.surface.triangles.empty())
    throw FieldError("object.surface", "a planar object is its polygon (object.vertices), not a solid");
  if (s.space == Space::Spatial) {
    // A fingertip contact is a point of the surface (within the touching
    // distance) with a normal into the object there.
    // The triangles near each point come from the mesh's bounding-volume tree (every triangle was tried for
    // every point: 82,000 triangles and as many points took a minute, issue 24); all of them where the tree
    // cannot be built (a surface that is no closed mesh, refused elsewhere) or the tolerance spans the mesh.
    const TriangleMesh& m = s.object.surface;
    std::optional<geometry::MeshSolid> tree;
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    if (!m.vertices.empty()) lo = hi = m.vertices.front();
    for (const auto& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    if (s.search.touch_tolerance < (hi - lo).norm()) {
      try {
        tree.emplace(m);
      } catch (const std::invalid_argument&) {
      }
    }
    std::vector<int> every(m.triangles.size());
    for (size_t t = 0; t < every.size(); ++t) every[t] = static_cast<int>(t);
    for (size_t i = 0; i < s.object.candidates.size(); ++i) {
      const CandidatePoint& c = s.object.candidates[i];
      const std::string name = "object.candidates[" + std::to_string(i) + "]";
      bool on_surface = false, inward = false;
      const std::vector<int> near = tree ? tree->triangles_near(c.point, s.search.touch_tolerance) : std::vector<int>();
      for (int t : tree ? near : every) {
        const Eigen::Vector3i& f = m.triangles[t];
        const Eigen::Vector3d &a = m.vertices[f[0]], &b = m.vertices[f[1]], &d = m.vertices[f[2]];
        if ((geometry::nearest_on_triangle(c.point, a, b, d) - c.point).norm() > s.search.touch_tolerance) continue;
        on_surface = true;
        inward = inward || c.normal.dot((b - a).cross(d - a)) < 0.0;  // the triangle's outward normal
      }
      if (!on_surface)
        throw FieldError(name + ".point", "must lie on the object's surface (within search.touch_tolerance)");
      if (!inward) throw FieldError(name + ".normal", "must point into the object");
    }
  }
  if (s.space == Space::Spatial && (s.cones.sides < 3 || s.cones.sides > kMaxConeSides))
    throw FieldError("cones.sides", "a friction pyramid has 3 to " + std::to_string(kMaxConeSides) + " sides, got " +
                                        std::to_string(s.cones.sides));
  if (s.reference) {
    if (s.reference->points.size() != s.hand.fingers.size())
      throw FieldError("reference.points", "expected one point per finger");
    for (int p : s.reference->points)
      if (p < 0 || p >= static_cast<int>(s.object.candidates.size()))
        throw FieldError("reference.points", "index out of range");
    check::bounded(s.reference->base, "reference.base");
    check::finite(s.reference->rotation, "reference.rotation");
  }
}

}  // namespace graspopt
