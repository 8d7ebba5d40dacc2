#include "graspopt/candidates.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace graspopt {
namespace {

Pose translation(const Eigen::Vector3d& t) {
  Pose p = Pose::Identity();
  p.translation() = t;
  return p;
}

PlacedObject place(const Object& object, const Pose& pose) {
  const auto v = placed_vertices(object, pose);
  return PlacedObject{pose, v, geometry::ConvexPolygon(v)};
}

// The unit normal of the segment a→b on the side of `toward`.
Eigen::Vector3d normal_toward(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& toward,
                              const Eigen::Vector3d& at) {
  const Eigen::Vector3d d = (b - a).normalized();
  Eigen::Vector3d n(-d.y(), d.x(), 0.0);
  if (n.dot(toward - at) < 0.0) n = -n;
  return n;
}

// One finger at one pose; Rejection::None and `out` filled when it is allowed.
// `to_finger`: hand frame → the finger's frame (ik.finger_frame of the base).
Rejection finger_at_pose(const Scenario& s, const PlacedObject& obj, const PlanarTwoLinkIk& ik, const Pose& to_finger,
                         int finger_index, const Eigen::Vector3d& base, int point, FingerWorkspace& ws,
                         FingerPose& out) {
  // Geometry only: the mechanics come from add_mechanics_at or
  // add_lp_blocks_at, per pose, only where they are needed.
  const Finger& finger = s.hand.fingers[finger_index];
  const CandidatePoint& cp = s.object.candidates[point];
  const Eigen::Vector3d target = obj.pose * cp.point;
  const Pose base_pose = translation(base);
  Eigen::Vector2d q;
  const IkStatus found = ik.solve_local(to_finger * target, q);
  if (found == IkStatus::Unreachable) return Rejection::Unreachable;
  if (found == IkStatus::OutsideLimits) return Rejection::JointLimits;

  const int links = finger.joints();
  out.q = q;
  out.points.resize(3, links + 1);
  link_points(finger, ws, base_pose, out.q, out.points);
  const double delta = s.search.enveloping_tolerance, touch = s.search.touch_tolerance;
  out.enveloping.setConstant(links, -1);

  // Links before the last: clear of the object, or enveloping one vertex
  // within δ and reaching no deeper than δ into the object.
  for (int k = 0; k + 1 < links; ++k) {
    const Eigen::Vector3d a = out.points.col(k), b = out.points.col(k + 1);
    int near = -1, count = 0;
    for (size_t v = 0; v < obj.vertices.size(); ++v) {
      if (geometry::point_segment_distance(obj.vertices[v], a, b) <= delta) {
        near = static_cast<int>(v);
        ++count;
      }
    }
    if (count > 1) return Rejection::LinkObject;
    if (count == 1) {
      if (geometry::segment_penetration_depth(obj.polygon, a, b) > delta) return Rejection::LinkObject;
      out.enveloping[k] = near;
    } else if (geometry::segment_polygon_distance(obj.polygon, a, b) <= touch) {
      return Rejection::LinkObject;
    }
  }

  // The last link meets the object only at its fingertip: its joint lies
  // strictly outside the line of the side the fingertip is on (the object is
  // convex, so the whole link but the tip is then outside it).
  const Eigen::Vector3d joint = out.points.col(links - 1);
  double outside = -std::numeric_limits<double>::infinity();
  bool on_side = false;
  for (size_t e = 0; e < obj.polygon.normals.size(); ++e) {
    if (std::abs(obj.polygon.edge_distance(static_cast<int>(e), target.head<2>())) <= touch) {
      on_side = true;
      outside = std::max(outside, obj.polygon.edge_distance(static_cast<int>(e), joint.head<2>()));
    }
  }
  if (!on_side || !(outside > touch)) return Rejection::LinkObject;

  return Rejection::None;
}

// The contacts of an allowed finger pose: the fingertip first, then one per enveloping link.
std::vector<Contact> contacts_of(const Scenario& s, const PlacedObject& obj, int finger_index, int point,
                                 const FingerPose& fp) {
  const int links = static_cast<int>(fp.enveloping.size());
  const CandidatePoint& cp = s.object.candidates[point];
  std::vector<Contact> contacts;
  contacts.push_back(Contact{finger_index, links - 1, obj.pose * cp.point, obj.pose.linear() * cp.normal,
                             s.object.friction, ContactKind::Fingertip});
  for (int k = 0; k + 1 < links; ++k) {
    if (fp.enveloping[k] < 0) continue;
    const Eigen::Vector3d& v = obj.vertices[fp.enveloping[k]];
    contacts.push_back(Contact{finger_index, k, v,
                               normal_toward(fp.points.col(k), fp.points.col(k + 1), obj.pose.translation(), v),
                               s.object.friction, ContactKind::Enveloping});
  }
  return contacts;
}

bool boxes_apart(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                 const Eigen::Vector3d& b1, double margin) {
  const Eigen::Array3d amin = a0.cwiseMin(a1).array(), amax = a0.cwiseMax(a1).array();
  const Eigen::Array3d bmin = b0.cwiseMin(b1).array(), bmax = b0.cwiseMax(b1).array();
  return ((amin - margin) > bmax).any() || ((bmin - margin) > amax).any();
}

bool poses_clear(const Scenario& s, const std::vector<const FingerPose*>& fp) {
  const double touch = s.search.touch_tolerance;
  for (size_t i = 0; i < fp.size(); ++i) {
    for (size_t j = i + 1; j < fp.size(); ++j) {
      const auto& li = s.hand.fingers[i].links();
      const auto& lj = s.hand.fingers[j].links();
      for (Eigen::Index a = 0; a + 1 < fp[i]->points.cols(); ++a) {
        for (Eigen::Index b = 0; b + 1 < fp[j]->points.cols(); ++b) {
          const double margin = touch + li[a].radius + lj[b].radius;
          const Eigen::Vector3d a0 = fp[i]->points.col(a), a1 = fp[i]->points.col(a + 1);
          const Eigen::Vector3d b0 = fp[j]->points.col(b), b1 = fp[j]->points.col(b + 1);
          if (boxes_apart(a0, a1, b0, b1, margin)) continue;  // cheap filter before FCL
          if (geometry::capsule_distance(a0, a1, li[a].radius, b0, b1, lj[b].radius) <= touch) return false;
        }
      }
    }
  }
  return true;
}

}  // namespace

const char* to_string(Rejection r) {
  switch (r) {
    case Rejection::None: return "none";
    case Rejection::BaseObject: return "base_object";
    case Rejection::Unreachable: return "unreachable";
    case Rejection::JointLimits: return "joint_limits";
    case Rejection::LinkObject: return "link_object";
    case Rejection::ContactChange: return "contact_change";
    case Rejection::FingerFinger: return "finger_finger";
  }
  return "?";
}

bool FingerTrack::enveloping() const {
  for (Eigen::Index k = 0; k < reference.enveloping.size(); ++k)
    if (reference.enveloping[k] >= 0) return true;
  return false;
}

Step1Context::Step1Context(const Scenario& scenario) : reference(place(scenario.object, scenario.reference_pose)) {
  if (scenario.space != Space::Planar)
    throw std::invalid_argument("scenario.space: step 1 (candidate feasibility) supports planar scenarios only");
  for (const Pose& p : scenario.poses) poses.push_back(place(scenario.object, p));
  for (const Finger& f : scenario.hand.fingers) {
    if (f.joints() > kMaxStepLinks)
      throw std::invalid_argument("hand.fingers: step 1 takes fingers of at most " + std::to_string(kMaxStepLinks) +
                                  " links, got " + std::to_string(f.joints()));
    ik.emplace_back(f);
  }
}

void track_finger(const Scenario& s, const Step1Context& c, int finger, const Eigen::Vector3d& base, int point,
                  FingerWorkspace& ws, FingerTrack& t) {
  t.finger = finger;
  t.point = point;
  t.base = base;
  t.failed_pose = -1;
  const Pose to_finger = c.ik[finger].finger_frame(translation(base));
  t.rejection = finger_at_pose(s, c.reference, c.ik[finger], to_finger, finger, base, point, ws, t.reference);
  if (!t.feasible()) return;
  t.poses.resize(c.poses.size());
  for (size_t i = 0; i < c.poses.size(); ++i) {
    Rejection r = finger_at_pose(s, c.poses[i], c.ik[finger], to_finger, finger, base, point, ws, t.poses[i]);
    if (r == Rejection::None && t.poses[i].enveloping != t.reference.enveloping) r = Rejection::ContactChange;
    if (r != Rejection::None) {
      t.rejection = r;
      t.failed_pose = static_cast<int>(i);
      return;
    }
  }
}

FingerTrack track_finger(const Scenario& s, const Step1Context& c, int finger, const Eigen::Vector3d& base,
                         int point, FingerWorkspace& ws) {
  FingerTrack t;
  track_finger(s, c, finger, base, point, ws, t);
  if (!t.feasible()) t.poses.clear();
  return t;
}

namespace {
FingerState mechanics_of(const Scenario& s, const PlacedObject& obj, FingerWorkspace& ws, const FingerTrack& t,
                         const FingerPose& fp) {
  return finger_state(s.space, s.hand.fingers[t.finger], ws, translation(t.base), fp.q,
                      contacts_of(s, obj, t.finger, t.point, fp));
}
}  // namespace

void add_mechanics(const Scenario& s, const Step1Context& c, FingerWorkspace& ws, FingerTrack& track) {
  if (!track.feasible()) return;
  // No LP blocks at B_r: it has no vertices.
  track.reference.state = std::make_shared<const FingerState>(mechanics_of(s, c.reference, ws, track, track.reference));
  for (size_t i = 0; i < c.poses.size(); ++i) add_mechanics_at(s, c, ws, track, static_cast<int>(i));
}

void add_mechanics_at(const Scenario& s, const Step1Context& c, FingerWorkspace& ws, FingerTrack& track, int pose) {
  if (!track.feasible() || track.poses[pose].has_mechanics()) return;
  FingerPose& fp = track.poses[pose];
  auto state = std::make_shared<const FingerState>(mechanics_of(s, c.poses[pose], ws, track, fp));
  fp.lp = std::make_shared<const FingerLpBlocks>(
      finger_lp_blocks(s.space, *state, c.poses[pose].pose.translation(), s.cones));
  fp.state = std::move(state);
}

void add_lp_blocks_at(const Scenario& s, const Step1Context& c, FingerWorkspace& ws, FingerTrack& track, int pose) {
  if (!track.feasible() || track.poses[pose].has_lp_blocks()) return;
  FingerPose& fp = track.poses[pose];
  fp.lp = std::make_shared<const FingerLpBlocks>(finger_lp_blocks(
      s.space, mechanics_of(s, c.poses[pose], ws, track, fp), c.poses[pose].pose.translation(), s.cones));
}

bool base_clear(const Scenario& s, const Step1Context& c, const Eigen::Vector3d& base) {
  auto clear_at = [&](const PlacedObject& obj) {
    for (const auto& seg : s.hand.base_segments)
      if (geometry::segment_polygon_distance(obj.polygon, base + seg.first, base + seg.second) <=
          s.search.touch_tolerance)
        return false;
    return true;
  };
  if (!clear_at(c.reference)) return false;
  for (const auto& obj : c.poses)
    if (!clear_at(obj)) return false;
  return true;
}

bool fingers_clear(const Scenario& s, const std::vector<const FingerTrack*>& fingers) {
  std::vector<const FingerPose*> fp(fingers.size());
  for (size_t i = 0; i < fingers.size(); ++i) fp[i] = &fingers[i]->reference;
  if (!poses_clear(s, fp)) return false;
  for (size_t p = 0; p < s.poses.size(); ++p) {
    for (size_t i = 0; i < fingers.size(); ++i) fp[i] = &fingers[i]->poses[p];
    if (!poses_clear(s, fp)) return false;
  }
  return true;
}

Rejection check_candidate(const Scenario& s, bool base_is_clear, const std::vector<const FingerTrack*>& fingers) {
  if (!base_is_clear) return Rejection::BaseObject;
  for (const FingerTrack* t : fingers)
    if (!t->feasible()) return t->rejection;
  if (!fingers_clear(s, fingers)) return Rejection::FingerFinger;
  return Rejection::None;
}

long count_candidates(const Scenario& s) {
  const long P = static_cast<long>(s.object.candidates.size());
  long tuples = 1;
  for (size_t i = 0; i < s.hand.fingers.size(); ++i) tuples *= std::max(0L, P - static_cast<long>(i));
  return static_cast<long>(s.search.bases.size()) * tuples;
}

void point_tuple(int points, int fingers, long k, int* out) {
  // Lexicographic order of tuples of distinct points: a mixed-radix number
  // whose i-th digit d chooses the d-th point not taken by fingers before i.
  for (int i = fingers - 1; i >= 0; --i) {
    out[i] = static_cast<int>(k % (points - i));
    k /= points - i;
  }
  for (int i = 1; i < fingers; ++i) {
    const int d = out[i];
    int p = d;
    for (;;) {  // p = d + (earlier points ≤ p), found by fixed-point iteration
      int below = 0;
      for (int j = 0; j < i; ++j) below += out[j] <= p ? 1 : 0;
      if (d + below == p) break;
      p = d + below;
    }
    out[i] = p;
  }
}

std::vector<int> point_tuple(int points, int fingers, long k) {
  std::vector<int> out(static_cast<size_t>(fingers));
  point_tuple(points, fingers, k, out.data());
  return out;
}

}  // namespace graspopt
