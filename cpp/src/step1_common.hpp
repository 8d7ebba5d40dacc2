// graspopt internals: what every kind of step 1 shares: fingers against
// each other (capsules around their link segments, through FCL's closed form).
#pragma once

#include "graspopt/step1.hpp"

#include <vector>

namespace graspopt {
namespace detail {

/// Are the fingers at these poses (one per finger, in finger order) clear of each other?
bool finger_poses_clear(const Scenario& s, const std::vector<const FingerPose*>& poses);
/// The same at B_r and at every pose of S_B.
bool tracks_clear(const Scenario& s, const std::vector<const FingerTrack*>& fingers);

}  // namespace detail
}  // namespace graspopt
