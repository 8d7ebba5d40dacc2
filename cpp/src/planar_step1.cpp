// The planar step 1 (docs/decisions.md, "Step 1" and "Non-convex planar
// objects"): exact 2-D geometry of segment links against the polygon,
// closed-form inverse kinematics of two-link fingers, capsules between
// fingers. A convex polygon takes the convex rules (half-planes, clipping);
// any other simple polygon the general ones, chosen once per scenario.
#include "planar_step1.hpp"

#include "obstacles.hpp"
#include "step1_common.hpp"

#include "graspopt/geometry.hpp"
#include "graspopt/general_ik.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace graspopt {
namespace {

// The object placed at B_r or at one pose, ready for step 1's tests.
struct PlacedObject {
  Pose pose;
  std::vector<Eigen::Vector3d> vertices;
  geometry::ConvexPolygon polygon;  // its edges' lines (any polygon); half-planes when convex
  geometry::SimplePolygon simple;
  bool general = false;  // the non-convex rules (a non-convex polygon, or forced)
};

Pose translation(const Eigen::Vector3d& t) {
  Pose p = Pose::Identity();
  p.translation() = t;
  return p;
}

PlacedObject place(const Object& object, const Pose& pose, bool general) {
  const auto v = placed_vertices(object, pose);
  return PlacedObject{pose, v, geometry::ConvexPolygon(v), geometry::SimplePolygon(v), general};
}

double link_object_distance(const PlacedObject& obj, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return obj.general ? geometry::segment_polygon_distance(obj.simple, a, b)
                     : geometry::segment_polygon_distance(obj.polygon, a, b);
}

bool reaches_deeper(const PlacedObject& obj, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double delta) {
  return obj.general ? geometry::segment_reaches_deeper(obj.simple, a, b, delta)
                     : geometry::segment_penetration_depth(obj.polygon, a, b) > delta;
}

// The last link [joint, tip] meets the object only at the fingertip: the
// joint lies strictly outside the line of the side the fingertip is on (of
// one of them, at a convex corner; of both, at a reflex one). A convex
// object then has the whole link but the tip outside it; any other must
// also keep the link clear of every other side.
bool last_link_clear(const PlacedObject& obj, const Eigen::Vector3d& joint, const Eigen::Vector3d& tip, double touch) {
  const int n = static_cast<int>(obj.polygon.normals.size());
  // Convex: near a side's line is near the side. Otherwise near the side itself.
  auto on = [&](int e) {
    return (obj.general ? geometry::point_segment_distance(tip, obj.vertices[e], obj.vertices[(e + 1) % n])
                        : std::abs(obj.polygon.edge_distance(e, tip.head<2>()))) <= touch;
  };
  double outside_any = -std::numeric_limits<double>::infinity(), outside_all = -outside_any;
  bool on_side = false, at_reflex = false;
  for (int e = 0; e < n; ++e) {
    if (!on(e)) continue;
    on_side = true;
    const double out = obj.polygon.edge_distance(e, joint.head<2>());
    outside_any = std::max(outside_any, out);
    outside_all = std::min(outside_all, out);
    // A tip on two sides is at their shared vertex: a reflex one leaves only the wedge outside both lines.
    at_reflex = at_reflex || (obj.simple.reflex[(e + 1) % n] && on((e + 1) % n));
  }
  if (!on_side) return false;
  if (!obj.general) return outside_any > touch;
  if (!((at_reflex ? outside_all : outside_any) > touch)) return false;
  for (int e = 0; e < n; ++e)
    if (!on(e) && geometry::segment_segment_distance(joint, tip, obj.vertices[e], obj.vertices[(e + 1) % n]) <= touch)
      return false;
  return true;
}

// The unit normal of the segment a→b on the side of `toward`.
Eigen::Vector3d normal_toward(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& toward,
                              const Eigen::Vector3d& at) {
  const Eigen::Vector3d d = (b - a).normalized();
  Eigen::Vector3d n(-d.y(), d.x(), 0.0);
  if (n.dot(toward - at) < 0.0) n = -n;
  return n;
}

// One finger at one pose (`pose`: its index in S_B, −1 at B_r); Rejection::None
// and `out` filled when it is allowed. `to_finger`: hand frame → the finger's
// frame (ik.finger_frame of the base); `obstacles`: null when the scene has none.
Rejection finger_at_pose(const Scenario& s, const PlacedObject& obj, int pose, const detail::PlacedObstacles* obstacles,
                         const PlanarFingerIk& ik, const Pose& to_finger, int finger_index, const Eigen::Vector3d& base,
                         int point, FingerWorkspace& ws, FingerPose& out) {
  // Geometry only: the mechanics come from add_mechanics or
  // add_lp_blocks_at, per pose, only where they are needed.
  const Finger& finger = s.hand.fingers[finger_index];
  const CandidatePoint& cp = s.object.candidates[point];
  const Eigen::Vector3d target = obj.pose * cp.point;
  const Pose base_pose = translation(base);
  PlanarFingerIk::StepQ q;
  const IkStatus found = ik.solve_local(to_finger * target, q);
  if (found == IkStatus::OutsideLimits) return Rejection::JointLimits;
  if (found != IkStatus::Ok) return Rejection::Unreachable;  // NoConvergence too: no configuration found

  const int links = finger.segments();
  out.q = q;
  out.points.resize(3, links + 1);
  link_points(finger, ws, base_pose, out.q, out.points);
  const double delta = s.search.enveloping_tolerance, touch = s.search.touch_tolerance;
  out.enveloping.setConstant(links, -1);

  // Links before the last: clear of the object, or enveloping one convex
  // vertex within δ and reaching no deeper than δ into the object (a
  // reflex vertex within δ cannot be enveloped: rejected).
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
      if (obj.simple.reflex[near] || reaches_deeper(obj, a, b, delta)) return Rejection::LinkObject;
      out.enveloping[k] = near;
    } else if (link_object_distance(obj, a, b) <= touch) {
      return Rejection::LinkObject;
    }
  }

  if (!last_link_clear(obj, out.points.col(links - 1), target, touch)) return Rejection::LinkObject;

  if (obstacles)
    for (int k = 0; k < links; ++k)
      if (!obstacles->segment_clear(pose, out.points.col(k), out.points.col(k + 1))) return Rejection::Obstacle;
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
    const int vertex = fp.enveloping[k];
    const Eigen::Vector3d& v = obj.vertices[vertex];
    // Into the object: toward its centre (convex), or into the corner's angle (any polygon).
    Eigen::Vector3d toward = obj.pose.translation();
    if (obj.general) {
      toward = v;
      toward.head<2>() += obj.simple.inward_bisector(vertex);
    }
    contacts.push_back(Contact{finger_index, k, v, normal_toward(fp.points.col(k), fp.points.col(k + 1), toward, v),
                               s.object.friction, ContactKind::Enveloping});
  }
  return contacts;
}

FingerState mechanics_of(const Scenario& s, const PlacedObject& obj, FingerWorkspace& ws, const FingerTrack& t,
                         const FingerPose& fp) {
  return finger_state(s.space, s.hand.fingers[t.finger], ws, translation(t.base), fp.q,
                      contacts_of(s, obj, t.finger, t.point, fp));
}

// The planar kind of step 1: the object placed at B_r and every pose, and
// each finger's closed-form inverse kinematics, made once.
class PlanarStep1 final : public Step1 {
 public:
  PlanarStep1(const Scenario& scenario, bool general)
      : Step1(scenario.hand.couplings()), s_(scenario),
        reference_(place(scenario.object, scenario.reference_pose, general)) {
    for (const Pose& p : scenario.poses) poses_.push_back(place(scenario.object, p, general));
    for (const Finger& f : scenario.hand.fingers) {
      if (f.segments() > detail::kMaxStepLinks)
        throw std::invalid_argument("hand.fingers: step 1 takes fingers of at most " +
                                    std::to_string(detail::kMaxStepLinks) + " links, got " +
                                    std::to_string(f.segments()));
      ik_.emplace_back(f);
    }
    if (!scenario.obstacles.empty()) obstacles_ = std::make_unique<const detail::PlacedObstacles>(scenario);
  }

  Rejection base_rejection(const Pose& palm) const override {
    const Eigen::Vector3d base = palm.translation();
    auto clear_at = [&](const PlacedObject& obj) {
      for (const auto& seg : s_.hand.base_segments)
        if (link_object_distance(obj, base + seg.first, base + seg.second) <= s_.search.touch_tolerance)
          return false;
      return true;
    };
    if (!clear_at(reference_)) return Rejection::BaseObject;
    for (const auto& obj : poses_)
      if (!clear_at(obj)) return Rejection::BaseObject;
    // A planar hand is its segments (a URDF one's shapes are not tested in the plane).
    if (obstacles_ && !obstacles_->palm_clear(s_.hand.base_segments, nullptr, translation(base)))
      return Rejection::Obstacle;
    return Rejection::None;
  }

  void track_finger(int finger, const Pose& palm, int point, FingerWorkspace& ws,
                    FingerTrack& t) const override {
    const Eigen::Vector3d base = palm.translation();
    t.finger = finger;
    t.point = point;
    t.base = base;
    t.rotation.setIdentity();  // a planar palm does not turn
    t.failed_pose = -1;
    const Pose to_finger = ik_[finger].finger_frame(translation(base));
    const detail::PlacedObstacles* obstacles = obstacles_.get();
    t.rejection =
        finger_at_pose(s_, reference_, -1, obstacles, ik_[finger], to_finger, finger, base, point, ws, t.reference);
    if (!t.feasible()) return;
    detail::track_poses(poses_.size(), t, [&](size_t i, FingerPose& fp) {
      return finger_at_pose(s_, poses_[i], static_cast<int>(i), obstacles, ik_[finger], to_finger, finger, base, point,
                            ws, fp);
    });
  }

  bool fingers_clear(const std::vector<const FingerTrack*>& fingers) const override {
    return detail::tracks_clear(s_, fingers);
  }

  void add_mechanics(FingerWorkspace& ws, FingerTrack& track) const override {
    detail::add_mechanics(s_, track, state_at(ws, track));
  }

  void add_lp_blocks_at(FingerWorkspace& ws, FingerTrack& track, int pose) const override {
    detail::add_lp_blocks_at(s_, track, pose, state_at(ws, track));
  }

  detail::FingerStateAt state_at(FingerWorkspace& ws, const FingerTrack& track) const {
    return [this, &ws, &track](int pose, const FingerPose& fp) {
      return mechanics_of(s_, pose < 0 ? reference_ : poses_[pose], ws, track, fp);
    };
  }

 private:
  const Scenario& s_;
  PlacedObject reference_;
  std::vector<PlacedObject> poses_;
  std::vector<PlanarFingerIk> ik_;  // per finger
  std::unique_ptr<const detail::PlacedObstacles> obstacles_;  // null: the scene has none (no work per track)
};

}  // namespace

namespace detail {
std::unique_ptr<const Step1> make_planar_step1(const Scenario& scenario, bool general_rules) {
  // Convexity is kept by every rigid pose: decided once, on Σ_O's polygon.
  const bool general = general_rules || !geometry::SimplePolygon(scenario.object.vertices).convex;
  return std::make_unique<PlanarStep1>(scenario, general);
}
}  // namespace detail

}  // namespace graspopt
