// graspopt: why a scenario has few or no feasible candidates. Step 1's rules
// counted where they bite: per rule, finger and pose for the finger tracks
// (a finger from a base to a candidate point), per base for the base, and
// per rule for whole candidates, with a few example failures of each.
#pragma once

#include "graspopt/scenario.hpp"
#include "graspopt/step1.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace graspopt {

/// \brief One failure, as an example of its rule.
struct Step1Example {
  Rejection rule = Rejection::None;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< the palm's orientation
  int finger = -1;      ///< −1 for the base's and the pair's rules
  std::vector<int> points;  ///< the finger's point (track rules) or the candidate's points
  int pose = -1;        ///< the first pose where it fails; −1 at B_r (and for the pair's rule, which says only whether)
  std::string detail;   ///< the numbers (joint limits: which joint, by how much)
};

/// \brief The counts. Poses are numbered as in the scenario; column 0 of
/// `tracks` is B_r, column p + 1 pose p.
struct Step1Diagnosis {
  std::int64_t bases = 0;
  std::int64_t bases_touching = 0;  ///< bases whose hand base touches the object at some pose
  std::int64_t bases_blocked = 0;   ///< bases clear of the object whose palm touches an obstacle at some pose
  /// tracks[rule][finger][pose + 1]: finger tracks (over every base clear of
  /// the object × candidate point) whose first failing rule is `rule`, first
  /// failing at that pose. tracks[None][finger][0] counts the feasible ones.
  std::vector<std::vector<std::vector<std::int64_t>>> tracks;
  /// candidates[rule]: candidates (every base × point tuple) whose first failing rule it is; [None]: feasible.
  std::vector<std::int64_t> candidates;
  std::vector<Step1Example> examples;  ///< up to `examples` per rule, in search order
};

/// \brief Step 1 over the whole search space, counted rule by rule.
/// \param[in] examples how many example failures to keep per rule.
/// \param[in] count_candidates also classify every candidate (it costs what
///   step 1 of a search costs); false: track and base counts only.
Step1Diagnosis diagnose_step1(const Scenario& scenario, int examples = 3, bool count_candidates = true);

/// \brief Which joint a finger needs outside its limits to put its
/// fingertip on `point` from `base` at `pose` (−1: B_r), and by how much, in
/// words ("" when the general inverse kinematics finds no such solution).
std::string joint_limits_detail(const Scenario& scenario, int finger, const Pose& palm, int point, int pose);
/// \brief How far `point` (at `pose`, −1: B_r) is from the finger's first
/// joint against its links' reach end to end, in words.
std::string unreachable_detail(const Scenario& scenario, int finger, const Pose& palm, int point, int pose);
/// \brief The detail of a finger's rejection by `rule`: joint_limits_detail
/// or unreachable_detail ("" for the other rules).
std::string rejection_detail(const Scenario& scenario, Rejection rule, int finger, const Pose& palm, int point, int pose);
/// \brief Of a track rejected as link_object, at the configuration step 1 found where it failed:
/// which link reaches how deep into the object (or touches it), or which URDF collision shape meets it.
std::string link_object_detail(const Scenario& scenario, const FingerTrack& track);
/// \brief The detail of a rejected track: link_object_detail, or rejection_detail by its rule.
std::string rejection_detail(const Scenario& scenario, const FingerTrack& track);
/// \brief Of fingers rejected as coupled_joints: which joint, where, its value and the coupling's, in words.
std::string coupling_detail(const Scenario& scenario, const std::vector<const FingerTrack*>& fingers);

}  // namespace graspopt
