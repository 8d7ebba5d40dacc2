// Step 1's interface (step1.hpp): what every kind shares, and the choice of kind.
#include "graspopt/step1.hpp"

#include "planar_step1.hpp"
#include "spatial_step1.hpp"

#include <stdexcept>

namespace graspopt {

const char* to_string(Rejection r) {
  switch (r) {
    case Rejection::None: return "none";
    case Rejection::BaseObject: return "base_object";
    case Rejection::Unreachable: return "unreachable";
    case Rejection::JointLimits: return "joint_limits";
    case Rejection::LinkObject: return "link_object";
    case Rejection::ContactChange: return "contact_change";
    case Rejection::FingerPalm: return "finger_palm";
    case Rejection::Obstacle: return "obstacle";
    case Rejection::FingerFinger: return "finger_finger";
  }
  return "?";
}

bool FingerTrack::enveloping() const {
  for (Eigen::Index k = 0; k < reference.enveloping.size(); ++k)
    if (reference.enveloping[k] >= 0) return true;
  return false;
}


FingerTrack Step1::track_finger(int finger, const Pose& palm, int point, FingerWorkspace& ws) const {
  FingerTrack t;
  track_finger(finger, palm, point, ws, t);
  if (!t.feasible()) t.poses.clear();
  return t;
}

Rejection Step1::check_candidate(Rejection base, const std::vector<const FingerTrack*>& fingers) const {
  if (base != Rejection::None) return base;
  for (const FingerTrack* t : fingers)
    if (!t->feasible()) return t->rejection;
  if (!fingers_clear(fingers)) return Rejection::FingerFinger;
  return Rejection::None;
}

std::unique_ptr<const Step1> make_step1(const Scenario& scenario) {
  if (scenario.space == Space::Planar) return detail::make_planar_step1(scenario);
  return detail::make_spatial_step1(scenario);
}

}  // namespace graspopt
