// graspopt: a scenario is everything a search needs: the hand, the object,
// the workspace poses S_B, the required sets (RAS and REFS, per pose) and
// the search space S_C. Plain descriptions, no behaviour.
#pragma once

#include "graspopt/finger.hpp"
#include "graspopt/object.hpp"
#include "graspopt/obstacle.hpp"
#include "graspopt/subproblem2.hpp"
#include "graspopt/types.hpp"

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace graspopt {

class HandModel;

/// \brief The hand: fingers mounted on one rigid base. Mounts and base
/// geometry are relative to the base's reference point, which the search
/// places at each candidate base position.
struct Hand {
  std::vector<Finger> fingers;
  /// Segments (start, end) of the base's geometry; it must never touch the object.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> base_segments;
  /// The URDF hand the fingers come from (`[hand] urdf = ...`); null for a hand of links.
  std::shared_ptr<const HandModel> urdf;
  /// The joints of one finger that another finger's joint drives (the URDF's <mimic>s across fingers,
  /// HandModel::couplings); none for a hand of links.
  const std::vector<FingerCoupling>& couplings() const;
};

/// \brief A vertex of the REFS and the gravity it counteracts: the fingers'
/// gravity torques at this vertex use `gravity` (paper §4, assumption 5).
struct WrenchVertex {
  Eigen::VectorXd wrench;   ///< w_d (D)
  Eigen::Vector3d gravity;  ///< g̃ (m/s², hand frame)
};

/// \brief The required sets at every pose: vertex lists of convex polytopes.
struct RequiredSets {
  std::vector<std::vector<Eigen::VectorXd>> accelerations;  ///< [pose][j]: RAS vertex r̈_d (D)
  std::vector<std::vector<WrenchVertex>> wrenches;          ///< [pose][ξ]: REFS vertex
};

/// \brief The palm pose of a base at `position` turned by `rotation`.
Pose palm_pose(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation);

/// \brief The candidate grasps S_C: every palm placement (base) × one
/// candidate point per finger (distinct points), and step 1's tolerances.
struct SearchSpace {
  std::vector<Eigen::Vector3d> bases;  ///< candidate base positions, hand frame
  /// Per base: the palm's orientation (hand frame); empty: identity for
  /// every base (planar scenarios: must be empty).
  std::vector<Eigen::Matrix3d> rotations;
  /// Base grid shape (for figures): bases[ix * grid_ny + iy]; 0 when not a grid.
  int grid_nx = 0, grid_ny = 0;
  double enveloping_tolerance = 0.001;  ///< δ: a vertex this near a link is an enveloping contact
  double touch_tolerance = 1e-9;        ///< distances at most this are touching
  /// Base b's palm pose: its position, turned by its rotation.
  Pose palm(size_t b) const;
};

/// \brief One candidate grasp C_r: a base position and a candidate point per finger.
struct Candidate {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  std::vector<int> points;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< the palm's orientation
  Pose palm() const { return palm_pose(base, rotation); }
};

/// \brief What Subproblem 2 minimises at a vertex (docs/decisions.md,
/// "Per-joint torque limits in the objective").
enum class Objective {
  MaxTorque,       ///< φ = max_k |τ_k| (N m): the paper's
  MaxTorqueRatio,  ///< φ = max_k |τ_k| / τ_max,k: each joint against its own limit (no unit)
};
const char* to_string(Objective objective);

/// \brief Everything a search needs.
struct Scenario {
  std::string name;
  Space space = Space::Planar;
  Hand hand;
  Object object;
  Pose reference_pose = Pose::Identity();  ///< B_r
  std::vector<Pose> poses;                 ///< S_B
  RequiredSets sets;
  SearchSpace search;
  ConeModel cones;
  Objective objective = Objective::MaxTorque;
  std::optional<Candidate> reference;  ///< a grasp to compare the optimum with
  /// Static obstacles (a table, boxes, meshes) the palm and the fingers must stay clear of; empty: none.
  std::vector<Obstacle> obstacles;
};

/// \brief Check a scenario; throws std::invalid_argument naming the field.
void validate(const Scenario& scenario);

/// \brief The τ_max of every joint, fingers in order, when the objective is
/// MaxTorqueRatio (each finite: validate checks); empty for MaxTorque.
Eigen::VectorXd objective_torque_limits(const Scenario& scenario);

}  // namespace graspopt
