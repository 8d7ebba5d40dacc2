// graspopt: builders of the spatial (D = 6) workspace S_B and required sets:
// poses on a translation grid or turned about an axis, REFS vertices that
// hold the object against gravity from directions on a spherical cap, and
// RAS vertices of angular accelerations about an axis. Deterministic: the
// same arguments give the same doubles in the same order.
#pragma once

#include "graspopt/scenario.hpp"
#include "graspopt/types.hpp"

#include <vector>

namespace graspopt {

/// \brief The object translated by (x, y, z) for every triple, at the fixed
/// orientation `rotation`: x outer, z inner (index (ix · ny + iy) · nz + iz).
std::vector<Pose> translation_grid_workspace(const std::vector<double>& xs, const std::vector<double>& ys,
                                             const std::vector<double>& zs,
                                             const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());

/// \brief The object (at the reference pose: identity) turned by each angle
/// about the axis along `axis` through `point` (hand frame): rotation
/// R = AngleAxis(θ, axis/|axis|), origin point − R point. With axis z this is
/// planar_rotation_about.
/// \throws std::invalid_argument if axis is zero or not finite.
std::vector<Pose> axis_rotation_workspace(const Eigen::Vector3d& axis, const Eigen::Vector3d& point,
                                          const std::vector<double>& angles);

/// \brief `count` unit directions on the spherical cap of half-angle
/// `cap_angle` (rad, in [0, π]) about `centre` (normalised): a Fibonacci
/// spiral at equal areas, direction i at polar angle θ_i with
/// cos θ_i = 1 − (1 − cos cap_angle) · i / (count − 1) (i = 0: the centre,
/// i = count − 1: on the rim) and azimuth i · π (3 − √5) (the golden angle)
/// from centre.unitOrthogonal() towards centre × that. count = 1: the centre.
std::vector<Eigen::Vector3d> spherical_cap_directions(const Eigen::Vector3d& centre, double cap_angle, int count);

/// \brief REFS vertices holding a `mass` against gravity of magnitude
/// `gravity` (m/s²) from any direction on a cap: for each direction u_i of
/// spherical_cap_directions(up, cap_angle, count) the wrench
/// w_i = (m g u_i, 0, 0, 0) with gravity g̃_i = −g u_i (so g̃ = −w/m, as the
/// planar counteracted_gravity). `up` is where the fingers must push: the
/// opposite of the nominal gravity.
std::vector<WrenchVertex> gravity_cap_wrenches(double mass, double gravity, const Eigen::Vector3d& up,
                                               double cap_angle, int count);

/// \brief RAS vertices of angular accelerations about the axis along `axis`
/// through `point` (stationary: no centripetal terms): at a pose with origin
/// (the centre of mass) c, r̈ = (α u × (c − p), α u) for each α in `alphas`
/// (give both signs), u = axis/|axis|. With axis z its planar rows are
/// rotation_accelerations'.
std::vector<std::vector<Eigen::VectorXd>> axis_rotation_accelerations(const std::vector<Pose>& poses,
                                                                      const Eigen::Vector3d& axis,
                                                                      const Eigen::Vector3d& point,
                                                                      const std::vector<double>& alphas);

}  // namespace graspopt
