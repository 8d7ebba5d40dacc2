#include "graspopt/object.hpp"

#include "graspopt/solid.hpp"

#include "graspopt/errors.hpp"
#include "graspopt/geometry.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace graspopt {

Object rectangle_object(double width, double height, double mass, double friction) {
  check::positive(width, "width");
  check::positive(height, "height");
  check::positive(mass, "mass");
  check::non_negative(friction, "friction");
  Object o;
  const double w = width / 2.0, h = height / 2.0;
  o.vertices = {{-w, -h, 0.0}, {w, -h, 0.0}, {w, h, 0.0}, {-w, h, 0.0}};
  o.mass = mass;
  const double iz = mass * (width * width + height * height) / 12.0;
  o.inertia = Eigen::Vector3d(mass * height * height / 12.0, mass * width * width / 12.0, iz).asDiagonal();
  o.friction = friction;
  return o;
}

void normalize_normals(Object& object) {
  for (CandidatePoint& c : object.candidates)
    if (std::isfinite(c.normal.norm()) && c.normal.norm() >= 1e-12) c.normal.normalize();
}

void validate(const Object& object) {
  if (!object.surface.triangles.empty()) {  // a solid: its surface, not a polygon
    try {
      check_closed_mesh(object.surface);
    } catch (const std::invalid_argument& e) {
      throw FieldError("object.surface", e.what());
    }
  } else {
    for (size_t i = 0; i < object.vertices.size(); ++i)
      check::bounded(object.vertices[i], "object.vertices[" + std::to_string(i) + "]");
    const std::string problem = geometry::simple_polygon_problem(object.vertices);
    if (!problem.empty()) throw FieldError("object.vertices", problem);
  }
  check::positive(object.mass, "object.mass");
  check::bounded(object.mass, "object.mass");
  check::bounded(object.inertia, "object.inertia");
  if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(object.inertia).eigenvalues().minCoeff() <= 0.0)
    throw FieldError("object.inertia", "must be symmetric positive definite");
  check::non_negative(object.friction, "object.friction");
  check::bounded(object.friction, "object.friction");
  for (size_t i = 0; i < object.candidates.size(); ++i) {
    const CandidatePoint& c = object.candidates[i];
    const std::string name = "object.candidates[" + std::to_string(i) + "]";
    check::bounded(c.point, name + ".point");
    check::finite(c.normal, name + ".normal");
    if (c.normal.norm() < 1e-12) throw FieldError(name + ".normal", "must not be zero");
    if (std::abs(c.normal.norm() - 1.0) > 1e-12)
      throw FieldError(name + ".normal", "must be a unit vector (normalize_normals makes it one)");
  }
}

Eigen::MatrixXd object_mass_matrix(const Object& object, Space space) {
  // diag(m I, I_B), restricted to the wrench rows of `space` (planar: f_x, f_y, m_z).
  if (space == Space::Planar) return Eigen::Vector3d(object.mass, object.mass, object.inertia(2, 2)).asDiagonal();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(6, 6);
  M.topLeftCorner<3, 3>().diagonal().setConstant(object.mass);
  M.bottomRightCorner<3, 3>() = object.inertia;
  return M;
}

Eigen::MatrixXd object_mass_matrix(const Object& object, Space space, const Pose& pose) {
  Eigen::MatrixXd M = object_mass_matrix(object, space);
  if (space == Space::Spatial) {
    const Eigen::Matrix3d R = pose.linear();
    M.bottomRightCorner<3, 3>() = R * object.inertia * R.transpose();
  }
  return M;
}

std::vector<Eigen::Vector3d> placed_vertices(const Object& object, const Pose& pose) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(object.vertices.size());
  for (const auto& v : object.vertices) out.push_back(pose * v);
  return out;
}

}  // namespace graspopt
