// graspopt: collision geometry and its queries, in FCL. A Shape is one solid
// (box, sphere, cylinder, capsule, triangle mesh, or any FCL geometry) at a
// pose in the frame of what carries it (a finger link, the palm, the object).
// A HandGeometry holds the shapes of a hand's palm and of each finger link;
// the queries place them at joint angles q and a palm pose and ask FCL.
// docs/decisions.md, "Collision geometry", gives the rules: the
// tolerances, which pairs are checked, how URDF meshes are found.
#pragma once

#include "graspopt/finger.hpp"
#include "graspopt/mesh.hpp"
#include "graspopt/types.hpp"

#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace fcl {
template <typename S>
class CollisionGeometry;
}

namespace graspopt {

/// \brief Where a shape read from a URDF comes from: its URDF link, the
/// index of its <collision> element among that link's (0-based, file
/// order) and the element's `name` attribute (empty when it has none).
/// A shape made otherwise has link "" and index −1.
struct ShapeSource {
  std::string link;
  int index = -1;
  std::string name;
};

/// \brief One solid and its pose in its carrier's frame. Its FCL geometry is
/// built once (a mesh's bounding-volume tree too) and shared by copies.
class Shape {
 public:
  enum class Kind { Box, Sphere, Cylinder, Capsule, Mesh, Fcl };
  /// Side lengths along x, y, z, centred on the pose (URDF <box size>).
  static Shape box(const Eigen::Vector3d& sides, const Pose& pose = Pose::Identity());
  static Shape sphere(double radius, const Pose& pose = Pose::Identity());
  /// Axis z, centred on the pose, `length` end to end (URDF <cylinder>).
  static Shape cylinder(double radius, double length, const Pose& pose = Pose::Identity());
  /// Axis z, centred; `length` between the centres of the end spheres (FCL's capsule).
  static Shape capsule(double radius, double length, const Pose& pose = Pose::Identity());
  /// The triangles as a surface (fcl::BVHModel<OBBRSS>): distances are to the
  /// surface, and a shape wholly inside a closed mesh does not collide with it.
  static Shape mesh(const TriangleMesh& mesh, const Pose& pose = Pose::Identity());
  /// Any FCL geometry (a convex, a halfspace, ...), taken as it is.
  static Shape fcl(std::shared_ptr<const fcl::CollisionGeometry<double>> geometry, const Pose& pose = Pose::Identity());

  Kind kind() const { return kind_; }
  const Pose& pose() const { return pose_; }
  /// The same solid at another pose in its carrier's frame.
  Shape placed(const Pose& pose) const;
  const std::shared_ptr<const fcl::CollisionGeometry<double>>& geometry() const { return geometry_; }
  /// E.g. "box 0.04 x 0.01 x 0.01", for messages and reports.
  const std::string& description() const { return description_; }
  /// Where it was read from (URDF shapes), else link "" and index −1.
  const ShapeSource& source() const { return source_; }
  /// The same shape, its source recorded.
  Shape with_source(ShapeSource source) const;
  /// A sphere holding the whole solid, in the carrier's frame (radius +inf
  /// for an FCL geometry of unknown extent): a cheap test before FCL.
  Eigen::Vector3d bound_centre() const { return pose_ * local_centre_; }
  double bound_radius() const { return bound_radius_; }

 private:
  Shape(Kind kind, std::shared_ptr<const fcl::CollisionGeometry<double>> geometry, const Pose& pose,
        std::string description, Eigen::Vector3d local_centre = Eigen::Vector3d::Zero(),
        double bound_radius = std::numeric_limits<double>::infinity());
  Kind kind_;
  std::shared_ptr<const fcl::CollisionGeometry<double>> geometry_;
  Pose pose_;
  std::string description_;
  ShapeSource source_;
  Eigen::Vector3d local_centre_;  // the bounding sphere's centre in the shape's own frame
  double bound_radius_;
};

/// \brief The signed distance from `point` (in the carrier's frame) to the
/// solid: < 0 inside (minus the depth), 0 on its surface, > 0 outside.
/// Exact for box, sphere, cylinder and capsule; a mesh's magnitude is FCL's
/// distance to its surface, its sign by ray parity (a closed mesh); an FCL
/// geometry gives 0 when FCL finds the point in it, else FCL's distance.
double signed_distance(const Shape& shape, const Eigen::Vector3d& point);

/// \brief How high the lowest point of `shape` (carried by a frame at
/// `frame`) lies over the plane through `point` with unit normal `normal`:
/// min over the solid of normal · (x − point), negative when it reaches
/// behind the plane. Exact (support functions; a mesh's lowest vertex); an
/// FCL geometry is taken as its bounding sphere.
double plane_height(const Shape& shape, const Pose& frame, const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

/// \brief How far apart two things are. FCL's GJK converges to 1e-6 m: a
/// distance is good to ±1e-6 m; FCL's closed forms (sphere with sphere, box,
/// capsule or cylinder; capsule–capsule) and mesh distances are exact to
/// rounding (docs/decisions.md, "Collision geometry").
struct Clearance {
  double distance = 0.0;  ///< m, ≥ 0; 0 when they touch or overlap; +inf when one side has no shapes
  bool colliding = false; ///< they overlap: FCL's distance ≤ 0 (for a mesh or FCL geometry: its collide())
  std::string first, second;  ///< the nearest pair: "palm", "object" or "<finger>/<link>"
};

/// \brief The distance between shape `a` carried by a frame at `frame_a` and
/// `b` at `frame_b` (both poses in one common frame).
Clearance shape_clearance(const Shape& a, const Pose& frame_a, const Shape& b, const Pose& frame_b);
/// The nearest pair between two sets (+inf and not colliding when one is empty).
Clearance shapes_clearance(const std::vector<Shape>& a, const Pose& frame_a, const std::vector<Shape>& b,
                           const Pose& frame_b);

/// \brief Pairs of URDF links whose shapes are never checked against each
/// other (an SRDF's <disable_collisions link1= link2=/>), by link name.
class DisabledPairs {
 public:
  void add(const std::string& link1, const std::string& link2);
  bool contains(const std::string& link1, const std::string& link2) const;
  bool empty() const { return pairs_.empty(); }
  size_t size() const { return pairs_.size(); }

 private:
  std::vector<std::pair<std::string, std::string>> pairs_;  // sorted, each (smaller, larger)
};

/// \brief Is every shape of `a` (at frame_a) more than `touch` from every
/// shape of `b` (at frame_b), and overlapping none? Bounding spheres first:
/// FCL sees only the pairs whose spheres come within `touch`. Pairs whose
/// sources' links `disabled` holds are left out.
bool shapes_apart(const std::vector<Shape>& a, const Pose& frame_a, const std::vector<Shape>& b, const Pose& frame_b,
                  double touch, const DisabledPairs* disabled = nullptr);

/// \brief A hand's collision shapes: the palm's in the palm (hand) frame, and
/// per finger, per joint k, link k's in link k's frame (the frame of the URDF
/// link moved by joint k; links fixed to it folded in).
struct HandGeometry {
  std::vector<Shape> palm;
  std::vector<std::vector<std::vector<Shape>>> links;  ///< [finger][link] → shapes
  std::vector<std::vector<std::string>> link_names;    ///< [finger][link] → the URDF link moved by joint k
  /// Link pairs the finger–finger and finger–palm checks leave out (an SRDF's; empty: none).
  DisabledPairs disabled;
};

/// \brief The frame of each link k of `finger` (joint k's rotation applied)
/// in the world, for a palm at `base`, then the tip link's frame: joints + 1
/// poses. Pure arithmetic on the chain's constant data: safe from several threads.
/// \throws std::invalid_argument if q has not one angle per joint.
std::vector<Pose> link_frames(const Finger& finger, const Pose& base, const Eigen::VectorXd& q);

/// \brief Queries on a hand at joint angles q[i] (one per finger) and palm
/// pose `base` (hand frame in the world). Pairs checked (decisions.md):
/// finger–finger: every link pair of two different fingers, and links k, m of
/// one finger with |k − m| ≥ 2 (adjacent links share a joint and touch by
/// construction); finger–palm: the palm against every link but each finger's
/// first (which sits on the palm). Links without shapes are skipped, and so
/// are shape pairs whose URDF links `geometry.disabled` holds.
/// \throws std::invalid_argument when q or the geometry does not fit the fingers.
Clearance finger_finger_clearance(const std::vector<Finger>& fingers, const HandGeometry& geometry,
                                  const std::vector<Eigen::VectorXd>& q, const Pose& base = Pose::Identity());
Clearance finger_palm_clearance(const std::vector<Finger>& fingers, const HandGeometry& geometry,
                                const std::vector<Eigen::VectorXd>& q, const Pose& base = Pose::Identity());
/// Per link of finger `finger`: its clearance from the object (shapes in the
/// object frame, placed at `object_pose` in the world). `skip_tip_shape` ≥ 0
/// leaves that shape of the last link out (its contact's shape,
/// HandModel::contact_shape): the last link's clearance is then its other
/// shapes' (+inf when it has no other).
std::vector<Clearance> finger_object_clearances(const std::vector<Finger>& fingers, const HandGeometry& geometry,
                                                int finger, const Eigen::VectorXd& q, const Pose& base,
                                                const std::vector<Shape>& object, const Pose& object_pose,
                                                int skip_tip_shape = -1);
Clearance palm_object_clearance(const HandGeometry& geometry, const Pose& base, const std::vector<Shape>& object,
                                const Pose& object_pose);

}  // namespace graspopt
