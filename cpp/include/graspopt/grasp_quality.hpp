// graspopt: the Ferrari–Canny ε of a grasp, the classical quality measure
// (as GraspIt! reports it). For reference only: the search optimises ρ of
// eq. (13), never ε.
#pragma once

#include "graspopt/contact.hpp"
#include "graspopt/types.hpp"

#include <vector>

namespace graspopt {

/// \brief The primitive wrenches of a grasp (D × K): for every contact, every
/// edge of its friction cone with unit normal force (planar: the two edges of
/// the exact cone; spatial: the `sides` edges of the inscribed pyramid), as a
/// wrench about `reference`, torque rows divided by `torque_scale`.
/// \param[in] contacts      points, inward normals and μ (hand frame)
/// \param[in] reference     the object's reference point the torques are about
/// \param[in] torque_scale  the length that makes torques forces (GraspIt!: the
///                          object's largest radius); > 0
Eigen::MatrixXd primitive_wrenches(Space space, const std::vector<Contact>& contacts,
                                   const Eigen::Vector3d& reference, double torque_scale, int sides = 8);

/// \brief The radius of the largest origin-centred ball inside the convex hull
/// of the columns of `wrenches` (D × K); 0 when the origin is not strictly
/// inside (no force closure) or the hull is flat. Exact: every D-subset of the
/// columns that spans a hyperplane with all columns on one side is a facet;
/// ε is the least distance from the origin to a facet.
/// \throws std::invalid_argument when the subsets to try exceed `max_subsets`
/// (the enumeration grows as K^D: meant for the small sets of a grasp).
double ball_in_hull_radius(const Eigen::MatrixXd& wrenches, double max_subsets = 5e6);

/// \brief Ferrari–Canny ε with the L1 ("sum") metric, GraspIt!'s default
/// "epsilon": ball_in_hull_radius(primitive_wrenches(...)).
double epsilon_quality(Space space, const std::vector<Contact>& contacts, const Eigen::Vector3d& reference,
                       double torque_scale, int sides = 8);

/// \brief The distance from `reference` to the farthest of `vertices`: the
/// torque scale GraspIt! uses (the object's largest radius).
double max_radius(const std::vector<Eigen::Vector3d>& vertices, const Eigen::Vector3d& reference);

}  // namespace graspopt
