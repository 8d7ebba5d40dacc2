// graspopt: a mesh Shape's own triangles, read back from its FCL model (what
// a figure draws; the queries never need them).
#pragma once

#include "graspopt/collision.hpp"
#include "graspopt/mesh.hpp"

#include <optional>

namespace graspopt {

/// \brief The triangles of a Shape::mesh, in the shape's own frame (its pose
/// not applied); none for the other kinds.
std::optional<TriangleMesh> shape_triangles(const Shape& shape);

}  // namespace graspopt
