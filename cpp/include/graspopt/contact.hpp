// graspopt: contacts, the grasp matrix G and the contact Jacobian J of
// eq. (1)-(2), and friction cones as sets of generators.
#pragma once

#include "graspopt/finger.hpp"
#include "graspopt/types.hpp"

#include <string>
#include <vector>

namespace graspopt {

enum class ContactKind { Fingertip, Enveloping };
const char* to_string(ContactKind kind);

/// \brief A frictional point contact between a finger link and the object.
struct Contact {
  int finger = 0;                                    ///< which finger
  int link = 0;                                      ///< which link of it (0 = at the base)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< hand frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit, into the object, hand frame
  double friction = 0.0;                             ///< μ
  ContactKind kind = ContactKind::Fingertip;
};

/// \brief G_ij = [I; [(p − p_o)×]] (D × d): contact force to object wrench.
/// Planar: rows (f_x, f_y, m_z), moment row (−(p_y − o_y), p_x − o_x).
Eigen::MatrixXd grasp_matrix_block(Space space, const Eigen::Vector3d& point, const Eigen::Vector3d& object_origin);

/// \brief G = (G_11 … G_NL) (D × L d), columns in the order of `contacts`.
Eigen::MatrixXd grasp_matrix(Space space, const std::vector<Contact>& contacts,
                             const Eigen::Vector3d& object_origin);

/// \brief A block-diagonal matrix of `blocks`.
Eigen::MatrixXd block_diagonal(const std::vector<Eigen::MatrixXd>& blocks);

/// \brief J_i (L_i d × M_i): the stacked point Jacobians of one finger's contacts.
Eigen::MatrixXd finger_contact_jacobian(Space space, const Finger& finger, FingerWorkspace& ws, const Pose& base,
                                        const Eigen::VectorXd& q, const std::vector<Contact>& contacts);

/// \brief The Jacobian J of eq. (2) (L d × M), block diagonal over fingers.
/// \param[in] contacts grouped by finger, in finger order; any number per finger.
Eigen::MatrixXd contact_jacobian(Space space, const std::vector<Finger>& fingers, const Pose& base,
                                 const std::vector<Eigen::VectorXd>& q, const std::vector<Contact>& contacts);

/// How a spatial friction cone is replaced by an m-sided pyramid.
enum class ConeApproximation { Inscribed, Circumscribed };

/// \brief Generators E (d × m) of the friction cone at a contact: f in the
/// cone ⇔ f = E λ, λ ≥ 0. Planar: the two edges n ± μ t (exact). Spatial:
/// an m-sided pyramid, inscribed in the cone or circumscribed about it.
Eigen::MatrixXd friction_cone_generators(Space space, const Eigen::Vector3d& normal, double friction, int sides = 8,
                                         ConeApproximation approximation = ConeApproximation::Inscribed);

}  // namespace graspopt
