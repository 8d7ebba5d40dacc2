#include "graspopt/inverse_kinematics.hpp"

#include <kdl/chain.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace graspopt {
namespace {

// |cos| of the elbow beyond 1 by this much is still reachable (rounding).
constexpr double kReachTolerance = 1e-12;
// A target farther than this from the finger's plane is unreachable (m).
constexpr double kPlaneTolerance = 1e-9;

// The angle a + 2πk within [lower, upper] (with tolerance), nearest to the
// middle of the range when several fit; false if none does.
bool wrap_into(double a, double lower, double upper, double& out) {
  const double mid = 0.5 * (lower + upper);
  const double k = std::round((mid - a) / (2.0 * kPi));
  bool found = false;
  double best = 0.0;
  for (double dk = -1.0; dk <= 1.0; dk += 1.0) {
    const double v = a + 2.0 * kPi * (k + dk);
    if (v >= lower - kJointLimitTolerance && v <= upper + kJointLimitTolerance) {
      if (!found || std::abs(v - mid) < std::abs(best - mid)) best = v;
      found = true;
    }
  }
  out = best;
  return found;
}

}  // namespace

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::Ok: return "ok";
    case IkStatus::Unreachable: return "unreachable";
    case IkStatus::OutsideLimits: return "outside_limits";
    case IkStatus::NoConvergence: return "no_convergence";
  }
  return "?";
}

PlanarTwoLinkIk::PlanarTwoLinkIk(const Finger& finger) {
  if (finger.joints() != 2 || !finger.planar())
    throw std::invalid_argument("finger: planar inverse kinematics needs a planar finger of two links");
  // From the chain, so a finger built from a KDL chain works too; for one
  // built from links these are the links' own tips and limits.
  const KDL::Vector a = finger.chain().getSegment(0).getFrameToTip().p;
  const KDL::Vector b = finger.chain().getSegment(1).getFrameToTip().p;
  mount_ = finger.mount();
  l1_ = Eigen::Vector2d(a.x(), a.y()).norm();  // as the links' tip.head<2>().norm(), bit for bit
  l2_ = Eigen::Vector2d(b.x(), b.y()).norm();
  beta1_ = std::atan2(a.y(), a.x());
  beta2_ = std::atan2(b.y(), b.x());
  lower1_ = finger.lower_limits()[0], upper1_ = finger.upper_limits()[0];
  lower2_ = finger.lower_limits()[1], upper2_ = finger.upper_limits()[1];
}

IkStatus PlanarTwoLinkIk::solve(const Pose& base, const Eigen::Vector3d& target, Eigen::Vector2d (&out)[2],
                                int& count) const {
  check::finite(target, "target");
  return solve_in_frame(finger_frame(base) * target, out, count);
}

IkStatus PlanarTwoLinkIk::solve_in_frame(const Eigen::Vector3d& p, Eigen::Vector2d (&out)[2], int& count) const {
  count = 0;
  if (!p.allFinite()) return IkStatus::Unreachable;  // a finite target overflowed into the finger's frame
  if (std::abs(p.z()) > kPlaneTolerance) return IkStatus::Unreachable;  // off the finger's plane

  // Tip = l1 e(u) + l2 e(u + c), u = q1 + β1, c = q2 + β2 - β1.
  const double r2 = p.head<2>().squaredNorm();
  double cos_c = (r2 - l1_ * l1_ - l2_ * l2_) / (2.0 * l1_ * l2_);
  if (std::abs(cos_c) > 1.0 + kReachTolerance) return IkStatus::Unreachable;
  cos_c = std::clamp(cos_c, -1.0, 1.0);
  const double c0 = std::acos(cos_c);
  // The elbows ±c0 share these (sin and atan2 are odd in their first argument).
  const double toward = std::atan2(p.y(), p.x());
  const double offset = std::atan2(l2_ * std::sin(c0), l1_ + l2_ * std::cos(c0));
  const double elbows[2] = {-c0, c0};
  for (int s = 0; s < (c0 == 0.0 ? 1 : 2); ++s) {
    const double c = elbows[s];
    const double u = toward - (s == 0 ? -offset : offset);
    Eigen::Vector2d q;
    if (!wrap_into(u - beta1_, lower1_, upper1_, q[0])) continue;
    if (!wrap_into(c - beta2_ + beta1_, lower2_, upper2_, q[1])) continue;
    out[count++] = q;
  }
  if (count == 2 && out[1][1] < out[0][1]) std::swap(out[0], out[1]);
  return count > 0 ? IkStatus::Ok : IkStatus::OutsideLimits;
}

IkStatus PlanarTwoLinkIk::solve_local(const Eigen::Vector3d& target, Eigen::Vector2d& q) const {
  Eigen::Vector2d solutions[2];
  int count = 0;
  const IkStatus status = solve_in_frame(target, solutions, count);
  if (count > 0) q = solutions[0];
  return status;
}

IkResult inverse_kinematics_planar(const Finger& finger, const Pose& base, const Eigen::Vector3d& target) {
  Eigen::Vector2d q[2];
  int count = 0;
  IkResult result;
  result.status = PlanarTwoLinkIk(finger).solve(base, target, q, count);
  for (int k = 0; k < count; ++k) result.solutions.emplace_back(q[k]);
  if (count > 0) result.q = result.solutions.front();
  return result;
}

}  // namespace graspopt
