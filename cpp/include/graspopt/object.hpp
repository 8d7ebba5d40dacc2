// graspopt: the grasped object: a simple polygon (planar) with its mass,
// inertia, friction and candidate contact points, all in the object frame
// Σ_O (origin at the centre of mass).
#pragma once

#include "graspopt/mesh.hpp"
#include "graspopt/types.hpp"

#include <vector>

namespace graspopt {

/// \brief A candidate contact point on the object surface.
struct CandidatePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< object frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit, pointing into the object
};

/// \brief A rigid object. Planar objects have z = 0 everywhere and are
/// their polygon; spatial objects are the solid their surface bounds.
struct Object {
  std::vector<Eigen::Vector3d> vertices;            ///< simple polygon (convex or not), counter-clockwise about z (planar)
  /// Spatial: the closed surface (outward triangles) in Σ_O; empty for planar objects.
  TriangleMesh surface;
  double mass = 0.0;                                ///< kg
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the centre of mass (kg m²)
  double friction = 0.0;                            ///< μ at every contact
  std::vector<CandidatePoint> candidates;
};

/// \brief A uniform rectangle of `width` (x) × `height` (y) centred on Σ_O,
/// with no candidate points yet.
Object rectangle_object(double width, double height, double mass, double friction);

/// \brief Make each candidate's normal a unit vector (a zero normal is left
/// for validate to refuse). Run it on an object made from user input,
/// before validate.
void normalize_normals(Object& object);

/// \brief Check an object (it only checks: normalize_normals fills in).
/// \throws FieldError (a std::invalid_argument) naming the field that is wrong.
void validate(const Object& object);

/// \brief M_B of eq. (6) (D × D): diag(m, m, m, I) restricted to `space`,
/// I about the centre of mass in the object's axes (Σ_O).
Eigen::MatrixXd object_mass_matrix(const Object& object, Space space);
/// \brief The same in the hand frame with the object at `pose`: I turned
/// to R I Rᵀ (spatial; a planar pose turns about z, which leaves I_zz).
Eigen::MatrixXd object_mass_matrix(const Object& object, Space space, const Pose& pose);

/// \brief The polygon's vertices placed at `pose`.
std::vector<Eigen::Vector3d> placed_vertices(const Object& object, const Pose& pose);

}  // namespace graspopt
