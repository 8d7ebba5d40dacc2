// graspopt: real hands from URDF. Each finger is the serial chain from a
// named palm link to a named tip link, converted by graspopt's own code (not
// kdl_parser) into a Finger: a KDL chain with one revolute or prismatic joint
// per segment, plus what KDL drops (position and effort limits, <mimic>). docs/decisions.md,
// "Hands from URDF, and inverse kinematics", gives the rules.
#pragma once

#include "graspopt/collision.hpp"
#include "graspopt/finger.hpp"

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspopt {

/// The largest URDF file read (a regular file only: a FIFO or a device is refused before it is read).
inline constexpr std::size_t kMaxUrdfFileBytes = std::size_t{64} << 20;
/// What a URDF's text may hold, checked in one pass before urdfdom (and its TinyXML, which
/// recurses per element) reads it; docs/decisions.md, "URDF limits".
/// Elements open at once: robot/link/collision/geometry/box is 5.
inline constexpr int kMaxUrdfDepth = 64;
/// XML nodes (elements, attributes, texts, comments): TinyXML keeps each (about 220 bytes).
inline constexpr std::size_t kMaxUrdfNodes = 1'000'000;
/// Attributes of one element (TinyXML compares each with every earlier one).
inline constexpr int kMaxUrdfAttributes = 256;
/// Joints from the root link down to any link.
inline constexpr int kMaxUrdfChainJoints = 1000;

/// \brief The fingers of the URDF file at `path`, one per tip link, each from
/// `palm` to its tip. Finger k is named tips[k]; its hand frame is the palm
/// link's frame, its mount the first moving joint's frame in it; KDL joint and
/// segment names are the URDF joint and child link names; the chain's last
/// tip frame is the tip link's frame.
/// Continuous joints get limits ±inf; effort limits come from <limit effort>
/// (+inf where it is 0 or absent; N for a prismatic joint). A joint that
/// <mimic>s another of the same path is coupled to it (Finger's couplings).
/// The fingers' joint values are their independent joints' (rad or m).
/// \throws std::invalid_argument for a missing or malformed file, a link that
///   is not there, a tip not below the palm, and each unsupported construct
///   (floating and planar joints, a <mimic> whose leader is not on the
///   finger's path, e.g. on another finger, a moving link without
///   <inertial>, a moving joint hanging off a finger's path), naming the joint
///   or link and what is wrong; and, for any link or joint of the file, for
///   text beyond the limits above, a number graspopt uses that is not finite
///   (or a negative mass or size), a joint from a link to itself, a link with
///   two parents and joints forming a cycle, naming the line, link or joint
///   and attribute.
std::vector<Finger> load_urdf_fingers(const std::string& path, const std::string& palm,
                                      const std::vector<std::string>& tips);

/// \brief The same from URDF text.
std::vector<Finger> urdf_fingers_from_string(const std::string& xml, const std::string& palm,
                                             const std::vector<std::string>& tips);

/// \brief What load_urdf_hand_parts throws: the message, and which part of
/// the request is to blame (so a scenario reader can name its own field).
class UrdfHandError : public std::invalid_argument {
 public:
  enum class Part { File, Palm, Finger };
  UrdfHandError(Part part, int finger, const std::string& message)
      : std::invalid_argument(message), part_(part), finger_(finger) {}
  Part part() const noexcept { return part_; }
  /// The index into `tips` (Part::Finger), else -1; for a hand of several URDFs the finger asking, for every part.
  int finger() const noexcept { return finger_; }

 private:
  Part part_;
  int finger_;
};

/// \brief The fingers and their collision geometry, read in one pass.
struct UrdfHandParts {
  std::vector<Finger> fingers;
  HandGeometry geometry;  ///< link names are the URDF links moved by each joint
  /// The <mimic>s between two listed fingers of one URDF (a parallel gripper's); the follower is a
  /// variable of its finger, tied to the leader by step 1 and the vertex LP.
  std::vector<FingerCoupling> couplings;
};

/// \brief load_urdf_fingers plus every <collision> (box, sphere, cylinder,
/// mesh) of the palm, the finger links and the links fixed to them, folded
/// like the inertias (docs/decisions.md, "Collision geometry"). Mesh files:
/// `package://pkg/rest` is `rest` inside the first directory named `pkg` at or
/// above the URDF's directory (or a folder `pkg` in one of them); other names
/// are relative to the URDF's directory.
/// \throws UrdfHandError as load_urdf_fingers, and for a bad shape or a mesh
///   that cannot be found or read, naming the link and the file.
UrdfHandParts load_urdf_hand_parts(const std::string& path, const std::string& palm,
                                   const std::vector<std::string>& tips);
/// The same from URDF text; meshes relative to `base_dir`.
UrdfHandParts urdf_hand_parts_from_string(const std::string& xml, const std::string& palm,
                                          const std::vector<std::string>& tips, const std::string& base_dir = ".");

/// \brief One finger of a hand of several URDF files: the chain from link
/// `palm` to link `tip` of the file `urdf`, the palm link placed at `mount`
/// in the hand frame.
struct UrdfFingerSource {
  std::string urdf;
  std::string palm;
  std::string tip;
  Pose mount = Pose::Identity();
};

/// \brief A hand of several URDF files (or of one file several times, each copy
/// at its own mount): per source, its finger (its mount `mount` times the
/// URDF's own) and its links' shapes as load_urdf_hand_parts gives them; the
/// palm's shapes are each source's palm link and the links fixed to it, placed
/// by its mount (once per file, palm and mount). Each file is parsed, and each
/// mesh read, once. docs/decisions.md, "A hand of several URDFs".
/// \throws UrdfHandError as load_urdf_hand_parts, its finger() the index of
///   the source to blame whatever the part.
UrdfHandParts load_urdf_hand_parts(const std::vector<UrdfFingerSource>& sources);

/// \brief The URDF names of a finger's independent joints (its variables), base first.
std::vector<std::string> joint_names(const Finger& finger);

}  // namespace graspopt
