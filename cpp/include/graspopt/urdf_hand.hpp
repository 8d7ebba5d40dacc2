// graspopt: real hands from URDF. Each finger is the serial chain from a
// named palm link to a named tip link, converted by graspopt's own code (not
// kdl_parser) into a Finger: a KDL chain with one revolute joint per segment,
// plus what KDL drops (position and effort limits). docs/decisions.md,
// "Hands from URDF, and inverse kinematics", gives the rules.
#pragma once

#include "graspopt/finger.hpp"

#include <string>
#include <vector>

namespace graspopt {

/// \brief The fingers of the URDF file at `path`, one per tip link, each from
/// `palm` to its tip. Finger k is named tips[k]; its hand frame is the palm
/// link's frame, its mount the first moving joint's frame in it; KDL joint and
/// segment names are the URDF joint and child link names; the chain's last
/// tip frame is the tip link's frame.
/// Continuous joints get limits ±inf; effort limits come from <limit effort>
/// (+inf where it is 0 or absent).
/// \throws std::invalid_argument for a missing or malformed file, a link that
///   is not there, a tip not below the palm, and each unsupported construct
///   (prismatic, floating, planar joints, mimic joints, a moving link without
///   <inertial>, a moving joint hanging off a finger's path), naming the joint
///   or link and what is wrong.
std::vector<Finger> load_urdf_fingers(const std::string& path, const std::string& palm,
                                      const std::vector<std::string>& tips);

/// \brief The same from URDF text.
std::vector<Finger> urdf_fingers_from_string(const std::string& xml, const std::string& palm,
                                             const std::vector<std::string>& tips);

/// \brief The URDF names of a finger's joints (its KDL joint names), base first.
std::vector<std::string> joint_names(const Finger& finger);

}  // namespace graspopt
