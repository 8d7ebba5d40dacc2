// Triangle meshes cross into Python as two numpy arrays (vertices N×3 float,
// triangles M×3 int), not as a class of their own.
#pragma once

#include "graspopt/mesh.hpp"

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

namespace graspopt_python {

using VertexArray = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using TriangleArray = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

inline graspopt::TriangleMesh to_mesh(const VertexArray& vertices, const TriangleArray& triangles) {
  graspopt::TriangleMesh m;
  for (Eigen::Index i = 0; i < vertices.rows(); ++i) m.vertices.push_back(vertices.row(i).transpose());
  for (Eigen::Index i = 0; i < triangles.rows(); ++i) m.triangles.push_back(triangles.row(i).transpose());
  return m;
}

inline pybind11::tuple from_mesh(const graspopt::TriangleMesh& m) {
  VertexArray v(static_cast<Eigen::Index>(m.vertices.size()), 3);
  TriangleArray t(static_cast<Eigen::Index>(m.triangles.size()), 3);
  for (size_t i = 0; i < m.vertices.size(); ++i) v.row(static_cast<Eigen::Index>(i)) = m.vertices[i].transpose();
  for (size_t i = 0; i < m.triangles.size(); ++i) t.row(static_cast<Eigen::Index>(i)) = m.triangles[i].transpose();
  return pybind11::make_tuple(v, t);
}

}  // namespace graspopt_python
