// Step 1's interface (step1.hpp): what every kind shares, and the choice of kind.
#include "graspopt/step1.hpp"

#include "planar_step1.hpp"
#include "spatial_step1.hpp"

#include <cmath>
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
    case Rejection::CoupledJoints: return "coupled_joints";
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
  return fingers_rejection(fingers);
}

std::optional<BrokenCoupling> broken_coupling(const std::vector<FingerCoupling>& couplings,
                                              const std::vector<const FingerTrack*>& fingers) {
  if (couplings.empty()) return std::nullopt;
  const size_t poses = fingers.empty() ? 0 : fingers.front()->poses.size();
  for (int pose = -1; pose < static_cast<int>(poses); ++pose)
    for (size_t k = 0; k < couplings.size(); ++k) {
      const FingerCoupling& c = couplings[k];
      auto q = [pose](const FingerTrack* t, int joint) {
        return (pose < 0 ? t->reference : t->poses[static_cast<size_t>(pose)]).q[joint];
      };
      const double value = q(fingers[c.follower_finger], c.follower_joint);
      const double wanted = c.multiplier * q(fingers[c.leader_finger], c.leader_joint) + c.offset;
      if (!(std::abs(value - wanted) <= kCouplingTolerance)) return BrokenCoupling{static_cast<int>(k), pose, value, wanted};
    }
  return std::nullopt;
}

bool Step1::couplings_hold(const std::vector<const FingerTrack*>& fingers) const {
  return !broken_coupling(couplings_, fingers);
}

Rejection Step1::fingers_rejection(const std::vector<const FingerTrack*>& fingers) const {
  if (!couplings_hold(fingers)) return Rejection::CoupledJoints;  // the cheap test first
  return fingers_clear(fingers) ? Rejection::None : Rejection::FingerFinger;
}

std::unique_ptr<const Step1> make_step1(const Scenario& scenario) {
  if (scenario.space == Space::Planar) return detail::make_planar_step1(scenario);
  return detail::make_spatial_step1(scenario);
}

}  // namespace graspopt
