// graspopt: a triangle mesh, the one form every surface takes once read:
// URDF collision meshes of the hand and mesh objects (OBJ, STL, PLY, DAE,
// read with assimp). Plain data; geometry on it lives with its users.
#pragma once

#include <Eigen/Dense>

#include <cstddef>
#include <string>
#include <vector>

namespace graspopt {

/// The largest mesh file read (a regular file only: a FIFO or a device is refused before it is read).
inline constexpr std::size_t kMaxMeshFileBytes = std::size_t{256} << 20;

/// \brief Vertices and counter-clockwise (outward-facing) triangles.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices
};

/// \brief Every mesh of the file at `path` (assimp), merged into one, each
/// vertex multiplied component-wise by `scale` (URDF's <mesh scale>).
/// \throws std::invalid_argument naming the file and what is wrong (missing,
///   unreadable, no triangles, a non-finite vertex).
TriangleMesh load_mesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace graspopt
