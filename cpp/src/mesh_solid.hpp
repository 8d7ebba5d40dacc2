// graspopt internals: segment links against the solid a closed triangle
// mesh bounds, convex or not (the spatial step 1's object when its surface
// is not convex; docs/decisions.md, "Non-convex objects in spatial step 1").
// FCL's bounding-volume tree (BVHModel<OBBRSS>) finds the triangles near a
// segment; the tests on those triangles are exact, as convex_solid.hpp's are
// (GJK's ~1e-6 cannot resolve the touching distance 1e-9 or a δ-depth).
// Everything is in the solid's own frame.
#pragma once

#include "graspopt/mesh.hpp"
#include "graspopt/types.hpp"

#include <array>
#include <memory>
#include <utility>
#include <vector>

namespace fcl {
template <typename S>
class OBBRSS;
template <typename BV>
class BVHModel;
}  // namespace fcl

namespace graspopt {
namespace geometry {

class MeshSolid {
 public:
  /// \throws std::invalid_argument when the mesh does not bound a solid (check_closed_mesh).
  explicit MeshSolid(const TriangleMesh& mesh);

  /// \brief Ridges: the sharp edges (between triangles not coplanar, by
  /// convex_solid's test) where the solid is convex, in convex_solid's
  /// order of sharp edges (so a convex mesh gives its edges the same indices).
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& ridges() const { return ridges_; }

  /// Is the distance from the segment [a, b] to the solid at most `tol` (0 when they meet)?
  bool segment_within(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) const;
  /// Does the segment reach deeper than `depth` into the solid (a point of it
  /// inside, farther than `depth` from the surface)?
  bool reaches_deeper(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double depth) const;
  /// Is p inside the solid (ray parity; the winding number when a ray grazes an edge)?
  bool contains(const Eigen::Vector3d& p) const;
  /// The ridges within `delta` of the segment, ascending.
  std::vector<int> ridges_within(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double delta) const;
  /// \brief The last link's rule: `contact` is within `touch` of the surface,
  /// `joint` lies more than `touch` outside the plane of every triangle the
  /// contact is on, and the segment stays more than `touch` from every other triangle.
  bool meets_only_at(const Eigen::Vector3d& joint, const Eigen::Vector3d& contact, double touch) const;
  /// Does `direction` from a point of ridge r point into the solid (below both its triangles' planes)?
  bool enters_at_ridge(int r, const Eigen::Vector3d& direction) const;
  /// The triangles (indices into the mesh's) whose bounding volumes come within `margin` of p: a superset of
  /// those within `margin` of it (a scenario's check that its candidate points lie on the surface).
  std::vector<int> triangles_near(const Eigen::Vector3d& p, double margin) const {
    std::vector<int> out;
    near(p, p, margin, out);
    return out;
  }

 private:
  struct Triangle {
    Eigen::Vector3d a, b, c, n;  // n: outward unit normal
  };
  // The triangles whose bounding volumes come within `margin` of [a, b] (a superset of those within margin).
  void near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double margin, std::vector<int>& out) const;
  double segment_triangle_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Triangle& t) const;
  double winding_number(const Eigen::Vector3d& p) const;

  std::vector<Triangle> triangles_;
  std::vector<std::array<int, 3>> ridge_of_;  // per triangle, edge v_k → v_{k+1}: its ridge or −1
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> ridges_;
  std::vector<std::array<int, 2>> ridge_triangles_;
  std::shared_ptr<const fcl::BVHModel<fcl::OBBRSS<double>>> bvh_;
  Eigen::Vector3d lo_, hi_;  // the bounding box
  double pad_ = 0.0;         // rounding allowance of the tree's boxes
};

}  // namespace geometry
}  // namespace graspopt
