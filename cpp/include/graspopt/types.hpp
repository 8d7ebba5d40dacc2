// graspopt: the space a problem lives in, and the argument checks every
// user-facing entry shares.
//
// The planar case is the spatial one restricted: every quantity is computed in
// 3-D (points with z = 0, rotations about z) and then the planar rows are
// selected: points (x, y), wrenches and accelerations (f_x, f_y, m_z).
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <limits>
#include <string>
#include <vector>

namespace graspopt {

/// π, and the infinity that stands for "no limit" (one definition for every source).
inline constexpr double kPi = 3.141592653589793238462643383279502884;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Planar (D = 3, d = 2) or spatial (D = 6, d = 3).
enum class Space { Planar, Spatial };

/// D: the dimension of a wrench or of an object acceleration.
inline int wrench_dim(Space space) { return space == Space::Planar ? 3 : 6; }
/// d: the dimension of a contact force or of a point.
inline int point_dim(Space space) { return space == Space::Planar ? 2 : 3; }

/// Rows of a spatial wrench (f_x, f_y, f_z, m_x, m_y, m_z) kept by `space`.
const std::vector<int>& wrench_rows(Space space);
/// Rows of a spatial point or force (x, y, z) kept by `space`.
const std::vector<int>& point_rows(Space space);

/// Select `rows` of a spatial matrix (all columns).
Eigen::MatrixXd select_rows(const Eigen::MatrixXd& m, const std::vector<int>& rows);
/// Select `columns` of a spatial matrix (all rows).
Eigen::MatrixXd select_columns(const Eigen::MatrixXd& m, const std::vector<int>& columns);

/// Lift a planar (x, y) or spatial (x, y, z) vector to 3-D (z = 0 for planar).
Eigen::Vector3d lift_point(const Eigen::VectorXd& v, const std::string& what);

/// A rigid placement in the hand (reference) frame. Planar poses are
/// rotations about z with z = 0 translation.
using Pose = Eigen::Isometry3d;

/// The planar pose (x, y, θ).
Pose planar_pose(double x, double y, double theta);

/// The planar pose of a body at the reference pose turned by θ about `point`
/// (hand frame): rotation θ, origin point + R(θ)(0 − point).
Pose planar_rotation_about(const Eigen::Vector3d& point, double theta);

/// The skew matrix [a×] with [a×] b = a × b.
Eigen::Matrix3d skew(const Eigen::Vector3d& a);

/// The largest magnitude a physical input may have, in SI units (m, kg, N, s):
/// far beyond any grasp, and far enough below double's range that the
/// products the vertex LPs form cannot overflow (docs/decisions.md, "Magnitudes").
inline constexpr double kMaxMagnitude = 1e9;

namespace check {
// Each throws std::invalid_argument with a message that names the argument.
void finite(double value, const std::string& name);
// Ref: any dense matrix or vector is checked where it is, without a copy.
void finite(const Eigen::Ref<const Eigen::MatrixXd>& value, const std::string& name);
/// Finite and at most kMaxMagnitude in magnitude: a physical input.
void bounded(double value, const std::string& name);
void bounded(const Eigen::Ref<const Eigen::MatrixXd>& value, const std::string& name);
void positive(double value, const std::string& name);
void non_negative(double value, const std::string& name);
/// A count of at least `minimum`.
void at_least(int value, int minimum, const std::string& name);
void size(const Eigen::MatrixXd& value, Eigen::Index rows, Eigen::Index cols, const std::string& name);
void size(const Eigen::VectorXd& value, Eigen::Index rows, const std::string& name);
}  // namespace check

}  // namespace graspopt
