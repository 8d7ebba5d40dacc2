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
