// graspopt: step 1 of the search (paper §4.1): is a candidate grasp
// feasible at every pose? (rules: docs/decisions.md, "Step 1"). Per-finger
// work depends only on (base, that finger's point, pose), so it is done
// once per finger and shared by every tuple of points; fingers are paired
// afterwards.
//
// The search asks step 1 through one interface, `Step1`; make_step1 picks
// the kind the scenario needs (today the planar one: exact 2-D geometry and
// closed-form inverse kinematics of two-link fingers).
#pragma once

#include "graspopt/detail/step1_storage.hpp"
#include "graspopt/finger.hpp"
#include "graspopt/scenario.hpp"
#include "graspopt/subproblem2.hpp"

#include <cstddef>
#include <memory>
#include <optional>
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
  FingerPalm,     ///< a URDF finger's collision shapes touch the palm's, or its own links' two or more joints apart
  Obstacle,       ///< the palm or a finger touches one of the scene's obstacles (Scenario::obstacles)
  CoupledJoints,  ///< a joint driven by another finger's (FingerCoupling) is not where the coupling puts it
  FingerFinger,   ///< two fingers touch (keep last: kRejectionKinds counts up to it)
};
constexpr size_t kRejectionKinds = static_cast<size_t>(Rejection::FingerFinger) + 1;
const char* to_string(Rejection rejection);

/// \brief One finger at one pose.
struct FingerPose {
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, detail::kMaxStepLinks, 1> q;
  /// Columns: the joint origins, then the fingertip (hand frame).
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, detail::kMaxStepLinks + 1> points;
  /// Per link: the object vertex it envelops, or −1.
  Eigen::Matrix<int, Eigen::Dynamic, 1, 0, detail::kMaxStepLinks, 1> enveloping;
  // Made on demand and kept out of line (shared, never changed once made):
  // a search keeps a track at every pose but needs these at a few.
  /// Mechanics with its contacts (fingertip first), from Step1::add_mechanics; null before.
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
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< the palm's orientation
  Rejection rejection = Rejection::None;
  int failed_pose = -1;           ///< −1: at B_r
  FingerPose reference;           ///< at B_r
  std::vector<FingerPose> poses;  ///< at each pose of S_B (empty when rejected)
  bool feasible() const { return rejection == Rejection::None; }
  bool enveloping() const;
  Pose palm() const { return palm_pose(base, rotation); }
};

/// \brief Step 1 for one scenario: what the search asks of it. An
/// implementation holds what it precomputes (the object placed at every
/// pose, per-finger solvers) and is used from several threads at once, each
/// with its own FingerWorkspace and tracks.
class Step1 {
 public:
  virtual ~Step1() = default;

  /// Does the hand base placed at `palm` stay clear of the object
  /// (Rejection::BaseObject otherwise) and of the obstacles
  /// (Rejection::Obstacle) at B_r and every pose? None when it does. (The
  /// planar kind uses only its translation: planar palms do not turn.)
  virtual Rejection base_rejection(const Pose& palm) const = 0;
  /// base_rejection is None.
  bool base_clear(const Pose& palm) const { return base_rejection(palm) == Rejection::None; }
  /// Track finger `finger` from the palm at `palm` with its fingertip at candidate
  /// `point`: its geometry and contacts at B_r and every pose (no mechanics
  /// yet), into `track`, reusing the storage it holds. When rejected, its
  /// `poses` are scratch: their contents mean nothing.
  virtual void track_finger(int finger, const Pose& palm, int point, FingerWorkspace& ws,
                            FingerTrack& track) const = 0;
  /// Do the fingers stay clear of each other at B_r and every pose?
  virtual bool fingers_clear(const std::vector<const FingerTrack*>& fingers) const = 0;
  /// Do the fingers' joints keep the hand's couplings across fingers (Hand::couplings, to
  /// kCouplingTolerance) at B_r and every pose? True for a hand without any.
  bool couplings_hold(const std::vector<const FingerTrack*>& fingers) const;
  /// What the fingers of a candidate break together: CoupledJoints, FingerFinger, or None.
  Rejection fingers_rejection(const std::vector<const FingerTrack*>& fingers) const;
  /// Add the mechanics (FingerState: M_r, g_r basis, contacts, J) at B_r
  /// and every pose, and the LP blocks at every pose, to a feasible track.
  virtual void add_mechanics(FingerWorkspace& ws, FingerTrack& track) const = 0;
  /// The search's lighter kind: only the LP blocks at one pose, unless they
  /// are there already (the FingerState they come from is not kept: a
  /// search holds thousands of tracks).
  virtual void add_lp_blocks_at(FingerWorkspace& ws, FingerTrack& track, int pose) const = 0;

  /// track_finger into a new track (its `poses` empty when rejected).
  FingerTrack track_finger(int finger, const Pose& palm, int point, FingerWorkspace& ws) const;
  /// The first step-1 rule a candidate breaks (Rejection::None if feasible),
  /// given its base's verdict (base_rejection) and its fingers' tracks.
  Rejection check_candidate(Rejection base, const std::vector<const FingerTrack*>& fingers) const;

 protected:
  explicit Step1(std::vector<FingerCoupling> couplings) : couplings_(std::move(couplings)) {}

 private:
  std::vector<FingerCoupling> couplings_;  // the hand's couplings across fingers
};

/// \brief Where a candidate's fingers break a coupling across fingers: which
/// (an index into the couplings), at which pose (−1: B_r), the follower's
/// joint value and the value the coupling wants (rad or m).
struct BrokenCoupling {
  int coupling = -1, pose = -1;
  double value = 0.0, wanted = 0.0;
};
/// The first coupling the tracks (one per finger, in finger order) break, at B_r then pose by pose; none: nullopt.
std::optional<BrokenCoupling> broken_coupling(const std::vector<FingerCoupling>& couplings,
                                              const std::vector<const FingerTrack*>& fingers);

/// \brief The step 1 of the scenario's kind (it must outlive the result).
/// Throws std::invalid_argument when no kind of step 1 takes the scenario.
std::unique_ptr<const Step1> make_step1(const Scenario& scenario);

}  // namespace graspopt
