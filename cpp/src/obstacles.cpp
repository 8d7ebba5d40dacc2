// The scene's obstacles placed for step 1 (obstacles.hpp; docs/decisions.md,
// "Obstacles and a table").
#include "obstacles.hpp"

#include "graspopt/errors.hpp"
#include "graspopt/solid.hpp"

#include <algorithm>
#include <optional>
#include <string>

namespace graspopt {

const char* to_string(Obstacle::Kind kind) {
  switch (kind) {
    case Obstacle::Kind::Plane: return "plane";
    case Obstacle::Kind::Box: return "box";
    case Obstacle::Kind::Mesh: return "mesh";
  }
  return "?";
}

const char* to_string(Obstacle::Frame frame) { return frame == Obstacle::Frame::World ? "world" : "object"; }

namespace detail {

PlacedObstacles::PlacedObstacles(const Scenario& s) : touch_(s.search.touch_tolerance), count_(s.obstacles.size()) {
  moving_.resize(s.poses.size() + 1);
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const std::string field = "obstacles[" + std::to_string(i) + "]";
    // Made once in the obstacle's own frame, then placed.
    std::optional<geometry::ConvexSolid> box;
    std::shared_ptr<const geometry::MeshSolid> mesh;
    std::optional<Shape> shape;
    if (o.kind == Obstacle::Kind::Box) {
      Box b;
      b.half_extents = o.size / 2.0;
      box = geometry::convex_solid_if_convex(surface_mesh(b));
      shape = Shape::box(o.size);
    } else if (o.kind == Obstacle::Kind::Mesh) {
      try {
        mesh = std::make_shared<const geometry::MeshSolid>(o.surface);
        shape = Shape::mesh(o.surface);
      } catch (const std::invalid_argument& e) {
        throw FieldError(field + ".file", std::string("must bound a solid: ") + e.what());
      }
    }
    auto place = [&](const Pose& frame) {
      Placed p{o.kind, frame * o.point, (frame.linear() * o.normal).normalized(), {}, mesh, {}, Shape::sphere(1.0)};
      const Pose to_hand = frame * o.pose;
      if (box) p.box = geometry::placed(*box, to_hand);
      if (mesh) p.inverse = to_hand.inverse();
      if (shape) p.shape = shape->placed(to_hand);
      return p;
    };
    if (o.frame == Obstacle::Frame::World) {
      world_.push_back(place(Pose::Identity()));
    } else {
      moves_ = true;
      moving_[0].push_back(place(s.reference_pose));
      for (size_t k = 0; k < s.poses.size(); ++k) moving_[k + 1].push_back(place(s.poses[k]));
    }
  }
}

bool PlacedObstacles::segment_clear(const Placed& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  switch (o.kind) {
    case Obstacle::Kind::Plane: return std::min(o.normal.dot(a - o.point), o.normal.dot(b - o.point)) > touch_;
    case Obstacle::Kind::Box: return geometry::segment_solid_distance(o.box, a, b) > touch_;
    case Obstacle::Kind::Mesh: return !o.mesh->segment_within(o.inverse * a, o.inverse * b, touch_);
  }
  return false;
}

bool PlacedObstacles::shapes_clear(const Placed& o, const std::vector<Shape>& shapes, const Pose& frame) const {
  if (o.kind == Obstacle::Kind::Plane) {
    for (const Shape& sh : shapes) {
      // The bounding sphere above the plane first: a mesh's exact height visits every vertex.
      if (o.normal.dot(frame * sh.bound_centre() - o.point) - sh.bound_radius() > touch_) continue;
      if (!(plane_height(sh, frame, o.point, o.normal) > touch_)) return false;
    }
    return true;
  }
  if (!shapes_apart(shapes, frame, {o.shape}, Pose::Identity(), touch_)) return false;
  // FCL sees a mesh as its surface: a shape wholly inside the solid meets none of it.
  if (o.kind == Obstacle::Kind::Mesh)
    for (const Shape& sh : shapes)
      if (o.mesh->contains(o.inverse * (frame * sh.bound_centre()))) return false;
  return true;
}

bool PlacedObstacles::segment_clear(int pose, const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  for (const Placed& o : world_)
    if (!segment_clear(o, a, b)) return false;
  for (const Placed& o : moving_at(pose))
    if (!segment_clear(o, a, b)) return false;
  return true;
}

bool PlacedObstacles::palm_clear(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& segments,
                                 const std::vector<Shape>* shapes, const Pose& palm) const {
  const int last = moves_ ? static_cast<int>(moving_.size()) - 2 : -1;
  for (int pose = -1; pose <= last; ++pose) {
    for (const auto& seg : segments)
      if (!segment_clear(pose, palm * seg.first, palm * seg.second)) return false;
    if (shapes && !shapes_clear(pose, *shapes, palm)) return false;
  }
  return true;
}

bool PlacedObstacles::shapes_clear(int pose, const std::vector<Shape>& shapes, const Pose& frame) const {
  if (shapes.empty()) return true;
  for (const Placed& o : world_)
    if (!shapes_clear(o, shapes, frame)) return false;
  for (const Placed& o : moving_at(pose))
    if (!shapes_clear(o, shapes, frame)) return false;
  return true;
}

}  // namespace detail
}  // namespace graspopt
