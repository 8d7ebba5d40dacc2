// graspopt internals: what every kind of step 1 shares: fingers against
// each other (capsules around their link segments, through FCL's closed form),
// and the mechanics and LP blocks added to a feasible track.
#pragma once

#include "graspopt/step1.hpp"

#include <functional>
#include <vector>

namespace graspopt {
namespace detail {

/// Are the fingers at these poses (one per finger, in finger order) clear of each other?
bool finger_poses_clear(const Scenario& s, const std::vector<const FingerPose*>& poses);
/// The same at B_r and at every pose of S_B.
bool tracks_clear(const Scenario& s, const std::vector<const FingerTrack*>& fingers);

/// The pose loop of Step1::track_finger, after B_r: `at_pose(i, fp)` (the
/// first rule finger pose i breaks) at every pose of S_B in order, then the
/// same contacts as at B_r; the track records the first failure and stops.
/// A template: it runs for every track of a search.
template <class AtPose>
void track_poses(size_t poses, FingerTrack& t, AtPose&& at_pose) {
  t.poses.resize(poses);
  for (size_t i = 0; i < poses; ++i) {
    FingerPose& fp = t.poses[i];
    Rejection r = at_pose(i, fp);
    if (r == Rejection::None && fp.enveloping != t.reference.enveloping) r = Rejection::ContactChange;
    if (r != Rejection::None) {
      t.rejection = r;
      t.failed_pose = static_cast<int>(i);
      return;
    }
  }
}

/// How a kind of step 1 makes the mechanics of one finger pose of a track:
/// `pose` indexes S_B, −1 is B_r.
using FingerStateAt = std::function<FingerState(int pose, const FingerPose& fp)>;
/// Step1::add_mechanics: the FingerState at B_r and every pose, and the LP
/// blocks at every pose (none at B_r: it has no vertices).
void add_mechanics(const Scenario& s, FingerTrack& track, const FingerStateAt& state_at);
/// Step1::add_lp_blocks_at: the LP blocks at one pose, unless there already.
void add_lp_blocks_at(const Scenario& s, FingerTrack& track, int pose, const FingerStateAt& state_at);

}  // namespace detail
}  // namespace graspopt
