// graspopt: static obstacles of a scene (a table, boxes, meshes) that the
// palm and the fingers must stay clear of at B_r and at every pose of S_B
// (docs/decisions.md, "Obstacles and a table"). Plain descriptions; step 1
// places them (cpp/src/obstacles.hpp).
#pragma once

#include "graspopt/mesh.hpp"
#include "graspopt/types.hpp"

#include <string>

namespace graspopt {

/// \brief One static obstacle, given in one of two frames.
struct Obstacle {
  enum class Kind {
    Plane,  ///< the half-space behind a plane is solid (a table top): `point`, `normal`
    Box,    ///< a box of side lengths `size` centred on `pose`
    Mesh,   ///< the solid a closed triangle mesh bounds (`surface`, placed by `pose`)
  };
  enum class Frame {
    World,   ///< the frame of the palm placements and of the object's poses (hand frame): fixed while the object moves
    Object,  ///< Σ_O: carried with the object to B_r and to every pose of S_B
  };
  Kind kind = Kind::Plane;
  Frame frame = Frame::World;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< plane: a point on it
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); ///< plane: unit normal pointing to the free side
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    ///< box: side lengths along its axes
  Pose pose = Pose::Identity();                      ///< box, mesh: its pose in `frame`
  TriangleMesh surface;                              ///< mesh: in its own frame (before `pose`); box: empty
  std::string file;                                  ///< mesh: the file it was read from (for reports)
};

const char* to_string(Obstacle::Kind kind);
const char* to_string(Obstacle::Frame frame);

}  // namespace graspopt
