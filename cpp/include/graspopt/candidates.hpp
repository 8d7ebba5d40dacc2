// graspopt: step 1 of the search (paper §4.1): which candidate grasps are
// feasible at every pose. Rules: shared/design/paper-examples.md ("Candidate
// grasps"). Per-finger work depends only on (base, that finger's point,
// pose), so it is done once per finger and shared by every pair.
#pragma once

#include "graspopt/geometry.hpp"
#include "graspopt/inverse_kinematics.hpp"
#include "graspopt/scenario.hpp"
#include "graspopt/subproblem2.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace graspopt {

/// Why step 1 rejects a candidate (the first rule that fails).
enum class Rejection {
  None,
  BaseObject,     ///< the base touches the object
  Unreachable,    ///< no inverse kinematics for a fingertip
  JointLimits,    ///< reachable only outside the joint limits
  LinkObject,     ///< a link crosses or touches the object other than as allowed
  ContactChange,  ///< a finger's contacts differ from those at B_r
  FingerFinger,   ///< two fingers touch (keep last: kRejectionKinds counts up to it)
};
constexpr size_t kRejectionKinds = static_cast<size_t>(Rejection::FingerFinger) + 1;
const char* to_string(Rejection rejection);

/// Most links a finger may have in step 1 (whose inverse kinematics is for
/// two). Its geometry is kept inline, with this capacity: a search keeps
/// thousands of finger tracks, and each heap block in them costs time to
/// make and again to free.
constexpr int kMaxStepLinks = 4;

/// \brief One finger at one pose.
struct FingerPose {
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStepLinks, 1> q;
  /// Columns: the joint origins, then the fingertip (hand frame).
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxStepLinks + 1> points;
  /// Per link: the object vertex it envelops, or −1.
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, kMaxStepLinks, 1> enveloping;
  // Made on demand and kept out of line (shared, never changed once made):
  // a search keeps a track at every pose but needs these at a few.
  /// Mechanics with its contacts (fingertip first), from add_mechanics; null before.
  std::shared_ptr<const FingerState> state;
  /// What it brings to a vertex LP at this pose, from add_mechanics or add_lp_blocks_at; null before.
  std::shared_ptr<const FingerLpBlocks> lp;
  bool has_mechanics() const { return state != nullptr; }
  bool has_lp_blocks() const { return lp != nullptr; }
};

/// \brief One finger with its fingertip at one candidate point, over all poses.
struct FingerTrack {
  int finger = 0;                                  ///< which finger
  int point = 0;                                   ///< its candidate point
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  ///< the hand base's position
  Rejection rejection = Rejection::None;
  int failed_pose = -1;        ///< −1: at B_r
  FingerPose reference;        ///< at B_r
  std::vector<FingerPose> poses;  ///< at each pose of S_B (empty when rejected)
  bool feasible() const { return rejection == Rejection::None; }
  bool enveloping() const;
};

/// \brief The object placed at B_r and at every pose, ready for step 1's tests.
struct PlacedObject {
  Pose pose;
  std::vector<Eigen::Vector3d> vertices;
  geometry::ConvexPolygon polygon;
};

/// \brief Step 1's shared geometry: the object at B_r and every pose.
struct Step1Context {
  PlacedObject reference;
  std::vector<PlacedObject> poses;
  std::vector<PlanarTwoLinkIk> ik;  ///< per finger
  explicit Step1Context(const Scenario& scenario);
};

/// \brief Track finger `finger` from `base` with its fingertip at candidate
/// `point`: its geometry and contacts at B_r and every pose (no mechanics yet).
FingerTrack track_finger(const Scenario& scenario, const Step1Context& context, int finger,
                         const Eigen::Vector3d& base, int point, FingerWorkspace& ws);
/// \brief The same into `track`, reusing the storage it holds (step 1 runs it
/// on one scratch track per thread). When rejected, its `poses` are scratch:
/// their contents mean nothing.
void track_finger(const Scenario& scenario, const Step1Context& context, int finger, const Eigen::Vector3d& base,
                  int point, FingerWorkspace& ws, FingerTrack& track);

/// \brief Add the mechanics (FingerState: M_r, g_r basis, contacts, J) at
/// B_r and every pose, and the LP blocks at every pose, to a feasible track
/// made by track_finger.
void add_mechanics(const Scenario& scenario, const Step1Context& context, FingerWorkspace& ws, FingerTrack& track);

/// \brief The same at one pose of S_B only, unless it is there already
/// (the search needs most candidates at a few poses only).
void add_mechanics_at(const Scenario& scenario, const Step1Context& context, FingerWorkspace& ws, FingerTrack& track,
                      int pose);

/// \brief The search's lighter kind: only the LP blocks at one pose, unless
/// they are there already (the FingerState they come from is not kept: a
/// search holds thousands of tracks).
void add_lp_blocks_at(const Scenario& scenario, const Step1Context& context, FingerWorkspace& ws, FingerTrack& track,
                      int pose);

/// \brief Does the hand base at `base` stay clear of the object at every pose?
bool base_clear(const Scenario& scenario, const Step1Context& context, const Eigen::Vector3d& base);

/// \brief Do the fingers stay clear of each other at B_r and every pose?
bool fingers_clear(const Scenario& scenario, const std::vector<const FingerTrack*>& fingers);

/// \brief The first step-1 rule a candidate breaks (Rejection::None if feasible),
/// given its fingers' tracks.
Rejection check_candidate(const Scenario& scenario, bool base_is_clear, const std::vector<const FingerTrack*>& fingers);

/// \brief Every candidate in the search space, in its fixed order: bases in
/// order, then finger 1's point, finger 2's point, … (all distinct).
/// Counts P!/(P−N)! per base for P candidate points and N fingers.
long count_candidates(const Scenario& scenario);
/// The points of the `k`-th point tuple (0 ≤ k < P!/(P−N)!) in that order.
std::vector<int> point_tuple(int points, int fingers, long k);
/// The same, written to out[0 … fingers − 1] without allocating.
void point_tuple(int points, int fingers, long k, int* out);

}  // namespace graspopt
