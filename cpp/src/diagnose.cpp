// Step 1 counted rule by rule (graspopt/diagnose.hpp): the same Step1 calls
// a search makes, kept per finger, pose and rule instead of only "feasible".
#include "graspopt/diagnose.hpp"

#include "graspopt/candidates.hpp"
#include "graspopt/general_ik.hpp"
#include "graspopt/geometry.hpp"
#include "graspopt/hand_model.hpp"
#include "convex_solid.hpp"
#include "mesh_solid.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <memory>
#include <optional>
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

std::string coupling_detail(const Scenario& s, const std::vector<const FingerTrack*>& fingers) {
  const std::vector<FingerCoupling>& couplings = s.hand.couplings();
  const std::optional<BrokenCoupling> b = broken_coupling(couplings, fingers);
  if (!b) return "";
  const FingerCoupling& c = couplings[static_cast<size_t>(b->coupling)];
  const Finger &follower = s.hand.fingers[c.follower_finger], &leader = s.hand.fingers[c.leader_finger];
  const char* unit = follower.joint_kinds()[static_cast<size_t>(c.follower_joint)] == JointKind::Prismatic ? " m" : " rad";
  std::ostringstream out;
  out.precision(6);
  out << "finger " << c.follower_finger + 1 << "'s joint " << c.follower_joint + 1 << " (" << follower.name()
      << ") is at " << b->value << unit << ", but its <mimic> of finger " << c.leader_finger + 1 << "'s joint "
      << c.leader_joint + 1 << " (" << leader.name() << ") puts it at " << b->wanted << unit << " ("
      << (b->pose < 0 ? std::string("at the reference pose B_r") : "at pose " + std::to_string(b->pose)) << ")";
  return out.str();
}

std::string link_object_detail(const Scenario& s, const FingerTrack& t) {
  if (t.rejection != Rejection::LinkObject) return "";
  const bool at_reference = t.failed_pose < 0;
  if (!at_reference && static_cast<size_t>(t.failed_pose) >= t.poses.size()) return "";
  const FingerPose& fp = at_reference ? t.reference : t.poses[static_cast<size_t>(t.failed_pose)];
  const Pose& at = at_reference ? s.reference_pose : s.poses[static_cast<size_t>(t.failed_pose)];
  const Eigen::Index links = fp.points.cols() - 1;
  if (links < 1 || fp.q.size() == 0) return "";
  const double touch = s.search.touch_tolerance;
  // The object where the track failed, as step 1's geometry sees it: how deep a segment reaches into it
  // (NaN where the geometry gives no depth: a non-convex object) and whether it comes within `touch`.
  std::function<double(const Eigen::Vector3d&, const Eigen::Vector3d&)> depth_of;
  std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)> touches;
  const double no_depth = std::numeric_limits<double>::quiet_NaN();
  // A convex object's face planes (signed distance, positive outside): the last link's rule.
  std::function<double(size_t, const Eigen::Vector3d&)> face_distance;
  size_t faces = 0;
  if (s.space == Space::Spatial) {
    if (const std::optional<geometry::ConvexSolid> convex = geometry::convex_solid_if_convex(s.object.surface)) {
      auto solid = std::make_shared<const geometry::ConvexSolid>(geometry::placed(*convex, at));
      faces = solid->normals.size();
      face_distance = [solid](size_t i, const Eigen::Vector3d& x) { return solid->plane_distance(i, x); };
      depth_of = [solid](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return geometry::segment_solid_depth(*solid, a, b); };
      touches = [solid, touch](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
        return geometry::segment_solid_distance(*solid, a, b) <= touch;
      };
    } else {
      auto mesh = std::make_shared<const geometry::MeshSolid>(s.object.surface);
      const Pose inverse = at.inverse();
      depth_of = [no_depth](const Eigen::Vector3d&, const Eigen::Vector3d&) { return no_depth; };
      touches = [mesh, inverse, touch](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
        return mesh->segment_within(inverse * a, inverse * b, touch);
      };
    }
  } else {
    std::vector<Eigen::Vector3d> placed;
    for (const Eigen::Vector3d& v : s.object.vertices) placed.push_back(at * v);
    auto simple = std::make_shared<const geometry::SimplePolygon>(placed);
    if (simple->convex) {
      auto poly = std::make_shared<const geometry::ConvexPolygon>(placed);
      faces = poly->normals.size();
      face_distance = [poly](size_t i, const Eigen::Vector3d& x) { return poly->edge_distance(static_cast<int>(i), x.head<2>()); };
      depth_of = [poly](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return geometry::segment_penetration_depth(*poly, a, b); };
    } else {
      depth_of = [no_depth](const Eigen::Vector3d&, const Eigen::Vector3d&) { return no_depth; };
    }
    touches = [simple, touch](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return geometry::segment_polygon_distance(*simple, a, b) <= touch;
    };
  }
  std::ostringstream out;
  out.precision(4);
  // The deepest link, else one that touches (the last link meets the object at its contact by
  // construction, so only its depth counts).
  int deepest = -1, touching = -1;
  double depth = 0.0;
  for (Eigen::Index k = 0; k < links; ++k) {
    const Eigen::Vector3d a = fp.points.col(k), b = fp.points.col(k + 1);
    const double d = depth_of(a, b);
    if (d > depth) depth = d, deepest = static_cast<int>(k);
    if (touching < 0 && k + 1 < links && touches(a, b)) touching = static_cast<int>(k);
  }
  if (deepest >= 0 && depth > touch) {
    out << "link " << deepest + 1 << " (from joint " << deepest + 1 << " to "
        << (deepest + 1 < links ? "joint " + std::to_string(deepest + 2) : std::string("the contact")) << ") reaches "
        << depth * 1e3 << " mm into the object";
    if (fp.enveloping.size() > deepest && fp.enveloping[deepest] >= 0)
      out << " (an enveloping link may reach " << s.search.enveloping_tolerance * 1e3 << " mm)";
    return out.str();
  }
  if (touching >= 0) {
    out << "link " << touching + 1 << " touches " << (std::isnan(depth_of(fp.points.col(touching), fp.points.col(touching + 1))) ? "or crosses " : "")
        << "the object (within search.touch_tolerance, " << touch << " m)";
    if (fp.enveloping.size() > touching && fp.enveloping[touching] < 0) out << " where it envelops no edge";
    return out.str();
  }
  // The last link meets the object only at its contact: it must come from outside the face(s) it is on.
  if (faces > 0) {
    const Eigen::Vector3d joint = fp.points.col(links - 1), contact = fp.points.col(links);
    double outside = -std::numeric_limits<double>::infinity();
    bool on_face = false;
    for (size_t i = 0; i < faces; ++i)
      if (std::abs(face_distance(i, contact)) <= touch) on_face = true, outside = std::max(outside, face_distance(i, joint));
    if (on_face && !(outside > touch)) {
      out << "the last link (from joint " << links << " to the contact) lies along or inside the face its contact is "
          << "on: its joint is " << -outside * 1e3 << " mm inside that face's plane (it must come from outside)";
      return out.str();
    }
  }
  // A URDF finger's collision shapes (FCL), but the contact's own.
  if (s.hand.urdf && s.space == Space::Spatial) {  // the planar step 1 does not use the shapes
    const Eigen::VectorXd q(fp.q);
    const std::vector<Clearance> c = s.hand.urdf->finger_object_except_contact(t.finger, q, {Shape::mesh(s.object.surface)},
                                                                               at, t.palm());
    for (size_t k = 0; k < c.size(); ++k)
      if (c[k].colliding || c[k].distance <= touch) {
        const auto& names = s.hand.urdf->geometry().link_names;
        out << "the collision shape of link " << (t.finger < static_cast<int>(names.size()) && k < names[t.finger].size()
                                                     ? "'" + names[t.finger][k] + "'" : std::to_string(k + 1))
            << (c[k].colliding ? " overlaps the object" : " touches the object") << " (FCL; only the contact's own shape may)";
        return out.str();
      }
  }
  return "";
}

std::string rejection_detail(const Scenario& s, const FingerTrack& t) {
  if (t.rejection == Rejection::LinkObject) return link_object_detail(s, t);
  return rejection_detail(s, t.rejection, t.finger, t.palm(), t.point, t.failed_pose);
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
  auto example = [&](Step1Example e, const FingerTrack* track = nullptr) {
    int& n = kept[static_cast<size_t>(e.rule)];
    if (n >= examples) return;
    ++n;
    if (track) e.detail = rejection_detail(s, *track);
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
        if (!t.feasible()) example(Step1Example{t.rejection, base, rotation, i, {p}, t.failed_pose, ""}, &t);
      }
    for (long k = 0; k < tuples; ++k) {
      point_tuple(P, F, k, tuple.data());
      for (int i = 0; i < F; ++i) chosen[i] = &tracks[i][tuple[i]];
      const Rejection r = step1->check_candidate(Rejection::None, chosen);
      d.candidates[static_cast<size_t>(r)]++;
      if (r == Rejection::FingerFinger)  // the pair's check says whether, not where
        example(Step1Example{r, base, rotation, -1, tuple, -1, "at B_r or at a pose of S_B"});
      if (r == Rejection::CoupledJoints) example(Step1Example{r, base, rotation, -1, tuple, -1, coupling_detail(s, chosen)});
    }
  }
  return d;
}

}  // namespace graspopt
