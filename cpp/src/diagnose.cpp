// Step 1 counted rule by rule (graspopt/diagnose.hpp): the same Step1 calls
// a search makes, kept per finger, pose and rule instead of only "feasible".
#include "graspopt/diagnose.hpp"

#include "graspopt/candidates.hpp"
#include "graspopt/general_ik.hpp"

#include <sstream>

namespace graspopt {

std::string joint_limits_detail(const Scenario& s, int finger_index, const Pose& base, int point, int pose) {
  const Finger& finger = s.hand.fingers[finger_index];
  const Pose& at = pose < 0 ? s.reference_pose : s.poses[pose];
  // The step-1 IK only says "outside"; the general IK's least-outside
  // solution says which joint and how far (the fingertip is the tip frame's origin).
  const GeneralIkResult ik =
      inverse_kinematics(finger, base, Eigen::Vector3d::Zero(), at * s.object.candidates[point].point);
  if (ik.status != IkStatus::OutsideLimits || ik.outside_joint < 0) return "";
  const int k = ik.outside_joint;
  const double q = ik.outside_q[k], lo = finger.lower_limits()[k], hi = finger.upper_limits()[k];
  std::ostringstream out;
  const char* unit = finger.joint_kinds()[static_cast<size_t>(k)] == JointKind::Prismatic ? " m" : " rad";
  out << "joint " << k + 1 << " would need q = " << q << unit << ", " << ik.outside_by << unit << " "
      << (q > hi ? "above its upper" : "below its lower") << " limit " << (q > hi ? hi : lo)
      << " (the least any solution needs)";
  return out.str();
}

std::string unreachable_detail(const Scenario& s, int finger_index, const Pose& base, int point, int pose) {
  const Finger& finger = s.hand.fingers[finger_index];
  const Pose& at = pose < 0 ? s.reference_pose : s.poses[pose];
  const double reach = graspopt::reach(finger);  // the links end to end, a prismatic joint drawn out
  const double distance = (at * s.object.candidates[point].point - (base * finger.mount()).translation()).norm();
  std::ostringstream out;
  out.precision(4);
  out << "the point is " << distance << " m from the finger's first joint, ";
  if (distance > reach)
    out << (distance - reach) << " m beyond its links' reach of " << reach << " m";
  else
    out << "within its links' reach of " << reach << " m, but no configuration puts the fingertip there";
  return out.str();
}

std::string rejection_detail(const Scenario& s, Rejection rule, int finger, const Pose& base, int point, int pose) {
  if (rule == Rejection::JointLimits) return joint_limits_detail(s, finger, base, point, pose);
  if (rule == Rejection::Unreachable) return unreachable_detail(s, finger, base, point, pose);
  return "";
}

Step1Diagnosis diagnose_step1(const Scenario& s, int examples, bool count_candidates) {
  validate(s);
  const std::unique_ptr<const Step1> step1 = make_step1(s);
  const int F = static_cast<int>(s.hand.fingers.size());
  const int P = static_cast<int>(s.object.candidates.size());
  const int poses = static_cast<int>(s.poses.size());
  Step1Diagnosis d;
  d.bases = static_cast<std::int64_t>(s.search.bases.size());
  d.tracks.assign(kRejectionKinds, std::vector<std::vector<std::int64_t>>(F, std::vector<std::int64_t>(poses + 1, 0)));
  d.candidates.assign(kRejectionKinds, 0);
  std::vector<int> kept(kRejectionKinds, 0);
  auto example = [&](Step1Example e) {
    int& n = kept[static_cast<size_t>(e.rule)];
    if (n >= examples) return;
    ++n;
    if (e.finger >= 0) e.detail = rejection_detail(s, e.rule, e.finger, palm_pose(e.base, e.rotation), e.points[0], e.pose);
    d.examples.push_back(std::move(e));
  };

  std::vector<FingerWorkspace> ws;
  for (const Finger& f : s.hand.fingers) ws.emplace_back(f);
  std::vector<std::vector<FingerTrack>> tracks(F, std::vector<FingerTrack>(P));
  const long tuples = count_candidates ? graspopt::count_candidates(s) / static_cast<long>(s.search.bases.size()) : 0;
  std::vector<int> tuple(F);
  std::vector<const FingerTrack*> chosen(F);
  for (size_t b = 0; b < s.search.bases.size(); ++b) {
    const Eigen::Vector3d& base = s.search.bases[b];
    const Pose palm = s.search.palm(b);
    const Eigen::Matrix3d rotation = palm.linear();
    const Rejection base_verdict = step1->base_rejection(palm);
    if (base_verdict != Rejection::None) {
      ++(base_verdict == Rejection::BaseObject ? d.bases_touching : d.bases_blocked);
      d.candidates[static_cast<size_t>(base_verdict)] += tuples;
      example(Step1Example{base_verdict, base, rotation, -1, {}, -1, ""});
      continue;
    }
    for (int i = 0; i < F; ++i)
      for (int p = 0; p < P; ++p) {
        FingerTrack& t = tracks[i][p];
        step1->track_finger(i, palm, p, ws[i], t);
        d.tracks[static_cast<size_t>(t.rejection)][i][t.feasible() ? 0 : t.failed_pose + 1]++;
        if (!t.feasible()) example(Step1Example{t.rejection, base, rotation, i, {p}, t.failed_pose, ""});
      }
    for (long k = 0; k < tuples; ++k) {
      point_tuple(P, F, k, tuple.data());
      for (int i = 0; i < F; ++i) chosen[i] = &tracks[i][tuple[i]];
      const Rejection r = step1->check_candidate(Rejection::None, chosen);
      d.candidates[static_cast<size_t>(r)]++;
      if (r == Rejection::FingerFinger)  // the pair's check says whether, not where
        example(Step1Example{r, base, rotation, -1, tuple, -1, "at B_r or at a pose of S_B"});
    }
  }
  return d;
}

}  // namespace graspopt
