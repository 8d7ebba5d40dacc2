// graspopt: a hand read from URDF, as one thing: its fingers (palm → tip
// chains), where each finger touches (a sphere or a point fixed in its tip
// link), a rest posture for redundant inverse kinematics, and the collision
// geometry of the palm and links. Kinematics, dynamics, IK and collision
// queries for finger i at joint angles q and a palm pose `base` (the hand
// frame in the world; identity: results in the palm frame).
#pragma once

#include "graspopt/collision.hpp"
#include "graspopt/finger.hpp"
#include "graspopt/general_ik.hpp"
#include "graspopt/urdf_hand.hpp"

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace graspopt {

/// \brief Where a finger touches: a sphere fixed in its tip link (radius 0: a
/// point), and the collision shape that carries it (docs/decisions.md, "The
/// contact's shape, and the whole finger checked").
struct TipContact {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< in the tip link's frame (m)
  double radius = 0.0;                               ///< m, ≥ 0
  /// The contact's shape: an int K is the tip link's K-th <collision> element
  /// (0-based, URDF order), a string the `name` attribute of a <collision> of
  /// the tip link or of a link rigidly fixed to it (one only). Unset: the tip
  /// link's shape the centre lies deepest in, else the one nearest it
  /// (HandModel::contact_shape).
  std::optional<std::variant<int, std::string>> shape;
};

/// \brief One finger of load_hand: its tip link, contact and rest posture.
struct FingerSpec {
  std::string tip;
  TipContact contact;
  /// The IK's rest posture (one value per independent joint, rad or m); default the limits' midpoint.
  std::optional<Eigen::VectorXd> rest;
  std::string name;  ///< what outputs call the finger; empty: its tip link's name
};

class HandModel {
 public:
  /// \throws FieldError (a std::invalid_argument) naming `fingers[i].contact.radius`,
  ///   `.contact.centre` or `.rest` when they do not fit (a negative or
  ///   non-finite radius, a rest of the wrong size).
  HandModel(std::string urdf, std::string palm, std::vector<FingerSpec> specs, UrdfHandParts parts,
            const IkOptions& ik_options = {});

  const std::string& urdf() const { return urdf_; }
  const std::string& palm() const { return palm_; }
  const std::vector<Finger>& fingers() const { return fingers_; }
  const std::vector<FingerSpec>& specs() const { return specs_; }
  const HandGeometry& geometry() const { return geometry_; }
  /// The joints of one finger that a joint of another drives (a <mimic> across fingers).
  const std::vector<FingerCoupling>& couplings() const { return couplings_; }
  /// The contact's shape of finger i: an index into geometry().links[i].back()
  /// (the last link's shapes, the tip link's and those fixed with it), or −1
  /// when that link has no shapes. The only shape of the finger allowed to
  /// touch the object (besides an enveloping link's).
  int contact_shape(int i) const;
  int size() const { return static_cast<int>(fingers_.size()); }
  const Finger& finger(int i) const;

  /// Joint origins and the tip link's origin (3 × (segments + 1)), world frame.
  Eigen::Matrix3Xd joint_points(int i, const Eigen::VectorXd& q, const Pose& base = Pose::Identity()) const;
  /// The tip link's frame in the world.
  Pose tip_frame(int i, const Eigen::VectorXd& q, const Pose& base = Pose::Identity()) const;
  /// The contact sphere's centre in the world.
  Eigen::Vector3d contact_centre(int i, const Eigen::VectorXd& q, const Pose& base = Pose::Identity()) const;
  /// Where the sphere touches a surface of inward unit normal n: centre + r n.
  Eigen::Vector3d contact_point(int i, const Eigen::VectorXd& q, const Eigen::Vector3d& inward_normal,
                                const Pose& base = Pose::Identity()) const;
  /// ṗ = J q̇ (3 × joints) of the contact centre (fixed in the tip link).
  Eigen::MatrixXd contact_jacobian(int i, const Eigen::VectorXd& q, const Pose& base = Pose::Identity()) const;
  /// Of a world point attached to link `link` (a segment, as graspopt::point_jacobian).
  Eigen::MatrixXd point_jacobian(int i, const Eigen::VectorXd& q, int link, const Eigen::Vector3d& point,
                                 const Pose& base = Pose::Identity()) const;
  /// M_r(q).
  Eigen::MatrixXd joint_inertia(int i, const Eigen::VectorXd& q) const;
  /// g_r(q, g), gravity g in the world.
  Eigen::VectorXd gravity_torques(int i, const Eigen::VectorXd& q, const Eigen::Vector3d& gravity,
                                  const Pose& base = Pose::Identity()) const;

  /// \brief Joint angles that put the contact on `target` (world) where the
  /// object's inward unit normal is `inward_normal`: the centre goes to
  /// target − r·n (a point contact: to the target), redundancy by the rest.
  /// \throws std::invalid_argument when the normal is not unit (to 1e-6) and r > 0.
  GeneralIkResult inverse_kinematics(int i, const Eigen::Vector3d& target, const Eigen::Vector3d& inward_normal,
                                     const Pose& base = Pose::Identity()) const;

  /// Collision queries (collision.hpp: the pairs, the tolerance); q[i] per finger.
  Clearance finger_finger(const std::vector<Eigen::VectorXd>& q, const Pose& base = Pose::Identity()) const;
  Clearance finger_palm(const std::vector<Eigen::VectorXd>& q, const Pose& base = Pose::Identity()) const;
  std::vector<Clearance> finger_object(int i, const Eigen::VectorXd& q, const std::vector<Shape>& object,
                                       const Pose& object_pose, const Pose& base = Pose::Identity()) const;
  /// The same with the contact's shape left out of the last link's (step 1's rule).
  std::vector<Clearance> finger_object_except_contact(int i, const Eigen::VectorXd& q, const std::vector<Shape>& object,
                                                      const Pose& object_pose, const Pose& base = Pose::Identity()) const;
  Clearance palm_object(const std::vector<Shape>& object, const Pose& object_pose,
                        const Pose& base = Pose::Identity()) const;

 private:
  std::string urdf_, palm_;
  std::vector<FingerSpec> specs_;
  std::vector<Finger> fingers_;
  HandGeometry geometry_;
  std::vector<FingerCoupling> couplings_;
  std::vector<GeneralIk> ik_;
  std::vector<int> contact_shapes_;
};

/// \brief Reads the URDF at `path` (load_urdf_hand_parts) and makes the hand;
/// `srdf` (optional, "" none) names an SRDF file whose disabled pairs
/// (read_srdf_disabled_pairs) the finger–finger and finger–palm checks skip.
/// \throws UrdfHandError (a std::invalid_argument) saying whether the file,
///   the palm or finger k is to blame; std::invalid_argument for a bad spec;
///   SrdfError for an SRDF that cannot be read.
HandModel load_hand(const std::string& path, const std::string& palm, const std::vector<FingerSpec>& fingers,
                    const IkOptions& ik_options = {}, const std::string& srdf = "");

/// \brief A hand of several URDF files (load_urdf_hand_parts of `sources`):
/// finger i is sources[i]'s, its contact and rest fingers[i]'s (fingers[i].tip
/// empty or sources[i].tip). HandModel::urdf() and palm() are then empty. No
/// SRDF: its link names would not say which copy of a file they mean.
/// \throws UrdfHandError (its finger() the source to blame), std::invalid_argument
///   for a bad spec, FieldError naming `fingers[i].name` for a name two fingers
///   share (copies of one file must be named apart: outputs call fingers by name).
HandModel load_hand(const std::vector<UrdfFingerSource>& sources, std::vector<FingerSpec> fingers,
                    const IkOptions& ik_options = {});

/// \brief What read_srdf_disabled_pairs throws (a std::invalid_argument).
class SrdfError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The largest SRDF file read (a regular file only).
inline constexpr std::size_t kMaxSrdfFileBytes = std::size_t{16} << 20;

/// \brief The link pairs of an SRDF (MoveIt's semantic description) whose
/// collisions are disabled: every `<disable_collisions link1="a" link2="b"
/// .../>` element (any `reason`), outside XML comments. Nothing else of the
/// SRDF is read (groups, end effectors, virtual joints are ignored).
/// \throws SrdfError naming the file for one that cannot be read, and for a
///   <disable_collisions> without both links.
DisabledPairs read_srdf_disabled_pairs(const std::string& path);
/// The same from SRDF text.
DisabledPairs srdf_disabled_pairs_from_string(const std::string& xml);

}  // namespace graspopt
