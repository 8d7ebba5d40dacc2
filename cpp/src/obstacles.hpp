// graspopt internals: the scene's obstacles placed for step 1 (docs/decisions.md,
// "Obstacles and a table"): a world-frame obstacle once, an object-frame one
// at B_r and at every pose of S_B. Segments (finger links, base segments) are
// tested exactly (a plane's closed form, convex_solid.hpp for a box,
// mesh_solid.hpp for a mesh); URDF collision shapes through collision.hpp
// (plane_height against a plane, FCL against a box or a mesh).
#pragma once

#include "graspopt/collision.hpp"
#include "graspopt/scenario.hpp"

#include "convex_solid.hpp"
#include "mesh_solid.hpp"

#include <memory>
#include <utility>
#include <vector>

namespace graspopt {
namespace detail {

class PlacedObstacles {
 public:
  /// The scenario's obstacles placed; `touch` is search.touch_tolerance.
  /// \throws FieldError naming `obstacles[i]…` for one step 1 cannot take.
  explicit PlacedObstacles(const Scenario& s);
  bool empty() const { return count_ == 0; }
  /// At B_r (pose −1) or pose `pose` of S_B: is the segment [a, b] (hand
  /// frame) more than the touch tolerance from every obstacle?
  bool segment_clear(int pose, const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  /// The same for collision shapes carried by a frame at `frame` (hand frame).
  bool shapes_clear(int pose, const std::vector<Shape>& shapes, const Pose& frame) const;
  /// The palm placed at `palm`: its `segments` (palm frame) and `shapes` (a
  /// URDF palm's; null: none) clear of every obstacle at B_r and every pose.
  /// Asked once when every obstacle is fixed: the palm does not move through S_B.
  bool palm_clear(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& segments,
                  const std::vector<Shape>* shapes, const Pose& palm) const;

 private:
  struct Placed {
    Obstacle::Kind kind;
    Eigen::Vector3d point, normal;              // plane, in the hand frame
    geometry::ConvexSolid box;                  // box, in the hand frame
    std::shared_ptr<const geometry::MeshSolid> mesh;  // mesh, in its own frame
    Pose inverse = Pose::Identity();            // hand frame → the mesh's own frame
    Shape shape = Shape::sphere(1.0);           // box, mesh: for FCL, placed in the hand frame
  };
  const std::vector<Placed>& moving_at(int pose) const { return moving_[static_cast<size_t>(pose + 1)]; }
  bool segment_clear(const Placed& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  bool shapes_clear(const Placed& o, const std::vector<Shape>& shapes, const Pose& frame) const;

  double touch_ = 0.0;
  size_t count_ = 0;
  bool moves_ = false;
  std::vector<Placed> world_;                // fixed in the hand frame
  std::vector<std::vector<Placed>> moving_;  // [pose + 1]: the object-frame ones at B_r, then at each pose
};

}  // namespace detail
}  // namespace graspopt
