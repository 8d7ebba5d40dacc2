// The spatial step 1 (docs/decisions.md, "Spatial step 1"): the planar
// rules (planar_step1.cpp) on a solid in 3-D. Links are the segments
// between a finger's joint origins and its contact point; the object's sharp
// edges play the part of the polygon's vertices (what a link may envelop);
// the palm pose turns the whole hand. A convex object is half-spaces
// (convex_solid.hpp), any other closed mesh a MeshSolid (mesh_solid.hpp:
// "Non-convex objects in spatial step 1").
#include "spatial_step1.hpp"

#include "convex_solid.hpp"
#include "mesh_solid.hpp"
#include "obstacles.hpp"
#include "step1_common.hpp"

#include "graspopt/collision.hpp"
#include "graspopt/errors.hpp"
#include "graspopt/general_ik.hpp"
#include "graspopt/hand_model.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace graspopt {
namespace {

struct PlacedSolid {
  Pose pose;
  Pose inverse;                 // hand frame → object frame (the mesh path's queries)
  geometry::ConvexSolid solid;  // the convex path's solid, placed (empty on the mesh path)
};

// Joint angles of one finger for one target, or why there are none.
Rejection rejection_of(IkStatus status) {
  if (status == IkStatus::OutsideLimits) return Rejection::JointLimits;
  return status == IkStatus::Ok ? Rejection::None : Rejection::Unreachable;  // NoConvergence: none found
}

// The unit vector perpendicular to the link direction `along`, from `at`
// towards `toward` (the object's centre): the planar rule's normal in 3-D.
Eigen::Vector3d normal_toward(const Eigen::Vector3d& along, const Eigen::Vector3d& toward, const Eigen::Vector3d& at) {
  const Eigen::Vector3d d = along.normalized(), c = toward - at;
  const Eigen::Vector3d n = c - c.dot(d) * d;
  return n.norm() > 0.0 ? n.normalized() : c.normalized();  // the link points at the centre: along it
}

class SpatialStep1 final : public Step1 {
 public:
  SpatialStep1(const Scenario& s, detail::SpatialObjectPath path) : Step1(s.hand.couplings()), s_(s) {
    if (s.object.surface.triangles.empty())
      throw FieldError("object.surface", "a spatial scenario's object needs its surface (a box, cylinder, polyhedron or mesh)");
    std::optional<geometry::ConvexSolid> convex;
    if (path == detail::SpatialObjectPath::Automatic) convex = geometry::convex_solid_if_convex(s.object.surface);
    if (!convex) {
      try {
        mesh_ = std::make_shared<const geometry::MeshSolid>(s.object.surface);
      } catch (const std::invalid_argument& e) {
        throw FieldError("object.surface", std::string("must bound a solid: ") + e.what());
      }
    }
    auto place = [&](const Pose& p) {
      return PlacedSolid{p, p.inverse(), convex ? geometry::placed(*convex, p) : geometry::ConvexSolid{}};
    };
    reference_ = place(s.reference_pose);
    for (const Pose& p : s.poses) poses_.push_back(place(p));
    object_shapes_.push_back(Shape::mesh(s.object.surface));
    const HandModel* urdf = s.hand.urdf.get();
    for (size_t i = 0; i < s.hand.fingers.size(); ++i) {
      const Finger& f = s.hand.fingers[i];
      if (f.segments() > detail::kMaxStepLinks)
        throw FieldError("hand.fingers[" + std::to_string(i) + "]",
                         "step 1 takes fingers of at most " + std::to_string(detail::kMaxStepLinks) + " links, got " +
                             std::to_string(f.segments()));
      general_.emplace_back(f);
      // The closed form for a finger of links in one plane; a URDF finger
      // touches with its contact sphere, which only the general solver knows.
      planar_.push_back(!urdf && f.planar() ? std::optional<PlanarFingerIk>(std::in_place, f) : std::nullopt);
      rest_.push_back(urdf ? urdf->specs()[i].rest : std::nullopt);
    }
    if (!s.obstacles.empty()) obstacles_ = std::make_unique<const detail::PlacedObstacles>(s);
    if (urdf) {  // per link, one sphere about all its shapes: the finger pairs' first test
      for (const auto& finger_links : urdf->geometry().links) {
        link_bounds_.emplace_back();
        for (const auto& shapes : finger_links) link_bounds_.back().push_back(bound_of(shapes));
      }
    }
  }

  Rejection base_rejection(const Pose& palm) const override {
    auto clear_at = [&](const PlacedSolid& obj) {
      const double touch = s_.search.touch_tolerance;
      for (const auto& seg : s_.hand.base_segments) {
        const Eigen::Vector3d a = palm * seg.first, b = palm * seg.second;
        if (mesh_ ? mesh_->segment_within(obj.inverse * a, obj.inverse * b, touch)
                  : geometry::segment_solid_distance(obj.solid, a, b) <= touch)
          return false;
      }
      if (s_.hand.urdf) {  // the URDF palm's own collision geometry, through FCL
        const Clearance c = s_.hand.urdf->palm_object(object_shapes_, obj.pose, palm);
        if (c.colliding || c.distance <= s_.search.touch_tolerance) return false;
      }
      return true;
    };
    if (!clear_at(reference_)) return Rejection::BaseObject;
    for (const auto& obj : poses_)
      if (!clear_at(obj)) return Rejection::BaseObject;
    if (obstacles_ && !obstacles_->palm_clear(s_.hand.base_segments, s_.hand.urdf ? &s_.hand.urdf->geometry().palm : nullptr, palm))
      return Rejection::Obstacle;
    return Rejection::None;
  }

  void track_finger(int finger, const Pose& palm, int point, FingerWorkspace& ws, FingerTrack& t) const override {
    t.finger = finger;
    t.point = point;
    t.base = palm.translation();
    t.rotation = palm.linear();
    t.failed_pose = -1;
    // At B_r: where the finger touches, then fixed in its tip link (paper, assumption 3).
    Eigen::Vector3d tip_point = Eigen::Vector3d::Zero();
    t.rejection = reference_ik(finger, palm, point, t.reference, tip_point);
    if (t.feasible()) t.rejection = finger_at_pose(reference_, -1, finger, palm, point, ws, t.reference);
    if (!t.feasible()) return;
    detail::track_poses(poses_.size(), t, [&](size_t i, FingerPose& fp) {
      const Rejection r = pose_ik(poses_[i], finger, palm, point, tip_point, t.reference.q, fp);
      return r == Rejection::None ? finger_at_pose(poses_[i], static_cast<int>(i), finger, palm, point, ws, fp) : r;
    });
  }

  bool fingers_clear(const std::vector<const FingerTrack*>& fingers) const override {
    return detail::tracks_clear(s_, fingers) && (!s_.hand.urdf || urdf_fingers_clear(fingers));
  }

  void add_mechanics(FingerWorkspace& ws, FingerTrack& track) const override {
    detail::add_mechanics(s_, track, state_at(ws, track));
  }

  void add_lp_blocks_at(FingerWorkspace& ws, FingerTrack& track, int pose) const override {
    detail::add_lp_blocks_at(s_, track, pose, state_at(ws, track));
  }

  detail::FingerStateAt state_at(FingerWorkspace& ws, const FingerTrack& track) const {
    return [this, &ws, &track](int pose, const FingerPose& fp) {
      return mechanics_of(pose < 0 ? reference_ : poses_[pose], ws, track, fp);
    };
  }

 private:
  // A sphere holding a set of shapes (in their carrier's frame); radius −inf: no shapes.
  struct Bound {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = -std::numeric_limits<double>::infinity();
  };
  static Bound bound_of(const std::vector<Shape>& shapes) {
    Bound b;
    if (shapes.empty()) return b;
    for (const Shape& sh : shapes) b.centre += sh.bound_centre();
    b.centre /= static_cast<double>(shapes.size());
    b.radius = 0.0;
    for (const Shape& sh : shapes) b.radius = std::max(b.radius, (sh.bound_centre() - b.centre).norm() + sh.bound_radius());
    return b;
  }

  // A URDF finger's collision shapes against the palm's and against its own
  // links two or more joints apart (adjacent links share a joint, the first
  // link sits on the palm); an SRDF's disabled pairs left out.
  bool urdf_finger_self_clear(int finger_index, const std::vector<Pose>& frames, const Pose& palm) const {
    const HandGeometry& g = s_.hand.urdf->geometry();
    const auto& links = g.links[finger_index];
    const double touch = s_.search.touch_tolerance;
    const int n = static_cast<int>(links.size());
    for (int k = 1; k < n; ++k)
      if (!shapes_apart(g.palm, palm, links[k], frames[k], touch, &g.disabled)) return false;
    for (int k = 0; k < n; ++k)
      for (int m = k + 2; m < n; ++m)
        if (!shapes_apart(links[k], frames[k], links[m], frames[m], touch, &g.disabled)) return false;
    return true;
  }

  // Every pair of different URDF fingers, link by link, at B_r and every pose
  // (after the segment test, so only for candidates that pass all else). A
  // pair's verdict depends on its two tracks only, and the candidates that
  // share a pair are many (a third finger's every point): it is kept.
  bool urdf_fingers_clear(const std::vector<const FingerTrack*>& fingers) const {
    for (size_t i = 0; i < fingers.size(); ++i)
      for (size_t j = i + 1; j < fingers.size(); ++j)
        if (!urdf_pair_clear(*fingers[i], *fingers[j])) return false;
    return true;
  }

  // A pair of tracks as what makes them: each finger and point, and the palm (tracks are per thread).
  struct PairKey {
    std::array<int, 4> fingers_points;
    std::array<double, 12> palm;
    bool operator<(const PairKey& o) const {
      return fingers_points != o.fingers_points ? fingers_points < o.fingers_points : palm < o.palm;
    }
  };
  static constexpr size_t kMaxKeptPairs = size_t{1} << 20;  // beyond: computed every time (memory stays bounded)

  bool urdf_pair_clear(const FingerTrack& a, const FingerTrack& b) const {
    PairKey key{{a.finger, a.point, b.finger, b.point}, {}};
    for (int k = 0; k < 3; ++k) key.palm[static_cast<size_t>(k)] = a.base(k);
    for (int k = 0; k < 9; ++k) key.palm[static_cast<size_t>(3 + k)] = a.rotation(k % 3, k / 3);
    const bool same_palm = a.base == b.base && a.rotation == b.rotation;
    if (same_palm) {
      std::lock_guard<std::mutex> lock(pairs_mutex_);
      const auto found = pairs_clear_.find(key);
      if (found != pairs_clear_.end()) return found->second;
    }
    const bool clear = urdf_pair_clear_now(a, b);
    if (same_palm) {
      std::lock_guard<std::mutex> lock(pairs_mutex_);
      if (pairs_clear_.size() < kMaxKeptPairs) pairs_clear_.emplace(key, clear);
    }
    return clear;
  }

  bool urdf_pair_clear_now(const FingerTrack& a, const FingerTrack& b) const {
    const HandGeometry& g = s_.hand.urdf->geometry();
    const double touch = s_.search.touch_tolerance;
    const auto &la = g.links[a.finger], &lb = g.links[b.finger];
    for (int pose = -1; pose < static_cast<int>(poses_.size()); ++pose) {
      const FingerPose& pa = pose < 0 ? a.reference : a.poses[static_cast<size_t>(pose)];
      const FingerPose& pb = pose < 0 ? b.reference : b.poses[static_cast<size_t>(pose)];
      const std::vector<Pose> fa = link_frames(s_.hand.fingers[a.finger], a.palm(), Eigen::VectorXd(pa.q));
      const std::vector<Pose> fb = link_frames(s_.hand.fingers[b.finger], b.palm(), Eigen::VectorXd(pb.q));
      for (size_t k = 0; k < la.size(); ++k)
        for (size_t m = 0; m < lb.size(); ++m) {
          const Bound &bi = link_bounds_[a.finger][k], &bj = link_bounds_[b.finger][m];
          if ((fa[k] * bi.centre - fb[m] * bj.centre).norm() - bi.radius - bj.radius > touch) continue;
          if (!shapes_apart(la[k], fa[k], lb[m], fb[m], touch, &g.disabled)) return false;
        }
    }
    return true;
  }

  // The planar closed form, for a target in the finger's plane.
  Rejection planar_ik(int finger, const Pose& palm, const Eigen::Vector3d& target, FingerPose& out) const {
    const PlanarFingerIk& ik = *planar_[finger];
    const Eigen::Vector3d local = ik.finger_frame(palm) * target;
    if (std::abs(local.z()) > s_.search.touch_tolerance) return Rejection::Unreachable;  // off its plane
    PlanarFingerIk::StepQ q;
    const Rejection r = rejection_of(ik.solve_local(local, q));
    if (r == Rejection::None) out.q = q;
    return r;
  }

  Rejection general_ik(int finger, const Pose& palm, const Eigen::Vector3d& tip_point, const Eigen::Vector3d& target,
                       FingerPose& out, const std::optional<Eigen::VectorXd>& rest) const {
    const GeneralIkResult r = general_[finger].solve(palm, tip_point, target, rest);
    if (r.status == IkStatus::Ok) out.q = r.q;
    return rejection_of(r.status);
  }

  // At B_r: joint angles, and the contact point in the tip link's frame.
  Rejection reference_ik(int finger, const Pose& palm, int point, FingerPose& out, Eigen::Vector3d& tip_point) const {
    const CandidatePoint& cp = s_.object.candidates[point];
    const Eigen::Vector3d target = reference_.pose * cp.point;
    if (planar_[finger]) return planar_ik(finger, palm, target, out);  // the fingertip: the tip frame's origin
    if (s_.hand.urdf) {
      // A contact sphere touches with centre + r n: that point is then the link's.
      const GeneralIkResult r =
          s_.hand.urdf->inverse_kinematics(finger, target, (reference_.pose.linear() * cp.normal).normalized(), palm);
      if (r.status != IkStatus::Ok) return rejection_of(r.status);
      out.q = r.q;
      tip_point = s_.hand.urdf->tip_frame(finger, r.q, palm).inverse() * target;
      return Rejection::None;
    }
    return general_ik(finger, palm, tip_point, target, out, rest_[finger]);
  }

  // At a pose of S_B: the link-fixed point carried to the moved candidate point,
  // the finger's configuration nearest its configuration at B_r (it follows the
  // object from there; at a pose equal to B_r it is B_r's own: docs/decisions.md,
  // "One configuration at B_r and at the poses").
  Rejection pose_ik(const PlacedSolid& obj, int finger, const Pose& palm, int point, const Eigen::Vector3d& tip_point,
                    const Eigen::VectorXd& reference_q, FingerPose& out) const {
    const Eigen::Vector3d target = obj.pose * s_.object.candidates[point].point;
    if (planar_[finger]) return planar_ik(finger, palm, target, out);
    return general_ik(finger, palm, tip_point, target, out, reference_q);
  }

  // A finger's links (segments, and a URDF finger's shapes at `frames`)
  // clear of every obstacle at pose `pose` (−1: B_r).
  bool links_clear_of_obstacles(int pose, int finger_index, const FingerPose& fp, const std::vector<Pose>& frames) const {
    for (Eigen::Index k = 0; k + 1 < fp.points.cols(); ++k)
      if (!obstacles_->segment_clear(pose, fp.points.col(k), fp.points.col(k + 1))) return false;
    if (s_.hand.urdf) {
      const auto& links = s_.hand.urdf->geometry().links[finger_index];
      for (size_t k = 0; k < links.size(); ++k)
        if (!obstacles_->shapes_clear(pose, links[k], frames[k])) return false;
    }
    return true;
  }

  // One finger at one pose (`pose`: its index in S_B, −1 at B_r) with its
  // angles in out.q; Rejection::None and `out` filled when allowed (the
  // planar rules, docs/decisions.md).
  Rejection finger_at_pose(const PlacedSolid& obj, int pose, int finger_index, const Pose& palm, int point,
                           FingerWorkspace& ws, FingerPose& out) const {
    const Finger& finger = s_.hand.fingers[finger_index];
    const Eigen::Vector3d target = obj.pose * s_.object.candidates[point].point;
    const int links = finger.segments();
    out.points.resize(3, links + 1);
    link_points(finger, ws, palm, out.q, out.points);
    if (s_.hand.urdf) out.points.col(links) = target;  // the last link reaches its contact, not its frame's origin
    const double touch = s_.search.touch_tolerance;
    out.enveloping.setConstant(links, -1);
    const Rejection r = mesh_ ? mesh_links(obj, target, out) : convex_links(obj.solid, target, out);
    if (r != Rejection::None) return r;

    // A URDF finger's links are solids too (FCL): every shape of every link,
    // the tip link's included, must stay clear of the object but the
    // contact's own shape (HandModel::contact_shape) and an enveloping link's
    // (docs/decisions.md, "The contact's shape, and the whole finger checked");
    // then clear of the palm and of its own links.
    std::vector<Pose> frames;  // a URDF finger's link frames
    if (s_.hand.urdf) {
      const Eigen::VectorXd q(out.q);
      const std::vector<Clearance> c =
          s_.hand.urdf->finger_object_except_contact(finger_index, q, object_shapes_, obj.pose, palm);
      for (int k = 0; k < links; ++k)
        if (out.enveloping[k] < 0 && (c[k].colliding || c[k].distance <= touch)) return Rejection::LinkObject;
      frames = link_frames(finger, palm, q);
      if (!urdf_finger_self_clear(finger_index, frames, palm)) return Rejection::FingerPalm;
    }
    if (obstacles_ && !links_clear_of_obstacles(pose, finger_index, out, frames)) return Rejection::Obstacle;
    return Rejection::None;
  }

  // The link the last link's rule applies to: the last one, or the last that does not start at the
  // contact when the ones after it do (a prismatic joint slides its link's start there: the pinch's jaw
  // whose frame is on its pad); a link that starts at the contact is only the contact.
  int last_link(const FingerPose& out, const Eigen::Vector3d& target) const {
    int last = static_cast<int>(out.enveloping.size()) - 1;
    while (last > 0 && (out.points.col(last) - target).norm() <= s_.search.touch_tolerance) --last;
    return last;
  }

  // The link rules on a convex solid (hand frame), out.enveloping filled.
  Rejection convex_links(const geometry::ConvexSolid& solid, const Eigen::Vector3d& target, FingerPose& out) const {
    const double delta = s_.search.enveloping_tolerance, touch = s_.search.touch_tolerance;
    const int last = last_link(out, target);
    // Links before the last: clear of the object, or enveloping one sharp
    // edge within δ and reaching no deeper than δ into the object.
    for (int k = 0; k < last; ++k) {
      const Eigen::Vector3d a = out.points.col(k), b = out.points.col(k + 1);
      int near = -1, count = 0;
      for (size_t e = 0; e < solid.edges.size(); ++e) {
        const auto p = geometry::nearest_points(a, b, solid.edges[e].first, solid.edges[e].second);
        if ((p.first - p.second).norm() <= delta) {
          near = static_cast<int>(e);
          ++count;
        }
      }
      if (count > 1) return Rejection::LinkObject;
      if (count == 1) {
        if (geometry::segment_solid_depth(solid, a, b) > delta) return Rejection::LinkObject;
        out.enveloping[k] = near;
      } else if (geometry::segment_solid_distance(solid, a, b) <= touch) {
        return Rejection::LinkObject;
      }
    }

    // The last link meets the object only at its contact: its joint lies
    // strictly outside the plane of the face the contact is on (the object
    // is convex, so the whole link but the contact is then outside it).
    const Eigen::Vector3d joint = out.points.col(last);
    if ((joint - target).norm() <= touch) return Rejection::None;  // a link that starts at its contact is that point
    double outside = -std::numeric_limits<double>::infinity();
    bool on_face = false;
    for (size_t f = 0; f < solid.normals.size(); ++f) {
      if (std::abs(solid.plane_distance(f, target)) <= touch) {
        on_face = true;
        outside = std::max(outside, solid.plane_distance(f, joint));
      }
    }
    if (!on_face || !(outside > touch)) return Rejection::LinkObject;
    return Rejection::None;
  }

  // The same rules on any closed mesh (docs/decisions.md, "Non-convex
  // objects in spatial step 1"), in the object's frame: the ridges (convex
  // sharp edges) are what a link may envelop, the depth is measured to the
  // surface, and the last link is tested against every triangle.
  Rejection mesh_links(const PlacedSolid& obj, const Eigen::Vector3d& target, FingerPose& out) const {
    const double delta = s_.search.enveloping_tolerance, touch = s_.search.touch_tolerance;
    const int last = last_link(out, target);
    const geometry::MeshSolid& m = *mesh_;
    for (int k = 0; k < last; ++k) {
      const Eigen::Vector3d a = obj.inverse * out.points.col(k), b = obj.inverse * out.points.col(k + 1);
      const std::vector<int> near = m.ridges_within(a, b, delta);
      if (near.size() > 1) return Rejection::LinkObject;
      if (near.size() == 1) {
        if (m.reaches_deeper(a, b, delta)) return Rejection::LinkObject;
        // The centre must lie into the solid from the ridge (always so on a
        // convex solid): else the normal would pull (a handle's inner edge).
        const auto& ridge = m.ridges()[near[0]];
        const Eigen::Vector3d p = geometry::nearest_points(a, b, ridge.first, ridge.second).second;
        if (!m.enters_at_ridge(near[0], -p)) return Rejection::LinkObject;
        out.enveloping[k] = near[0];
      } else if (m.segment_within(a, b, touch)) {
        return Rejection::LinkObject;
      }
    }
    const Eigen::Vector3d joint = out.points.col(last);
    if ((joint - target).norm() > touch && !m.meets_only_at(obj.inverse * joint, obj.inverse * target, touch))
      return Rejection::LinkObject;  // (a link that starts at its contact is that point: nothing to test)
    return Rejection::None;
  }

  // The contacts of an allowed finger pose: the fingertip first, then one per enveloping link.
  std::vector<Contact> contacts_of(const PlacedSolid& obj, int finger_index, int point, const FingerPose& fp) const {
    const int links = static_cast<int>(fp.enveloping.size());
    const CandidatePoint& cp = s_.object.candidates[point];
    std::vector<Contact> contacts;
    contacts.push_back(Contact{finger_index, links - 1, obj.pose * cp.point, obj.pose.linear() * cp.normal,
                               s_.object.friction, ContactKind::Fingertip});
    for (int k = 0; k + 1 < links; ++k) {
      if (fp.enveloping[k] < 0) continue;
      const Eigen::Vector3d a = fp.points.col(k), b = fp.points.col(k + 1);
      Eigen::Vector3d p;  // the edge's point nearest the link: on the object
      if (mesh_) {
        const auto& edge = mesh_->ridges()[fp.enveloping[k]];
        p = obj.pose * geometry::nearest_points(obj.inverse * a, obj.inverse * b, edge.first, edge.second).second;
      } else {
        const auto& edge = obj.solid.edges[fp.enveloping[k]];
        p = geometry::nearest_points(a, b, edge.first, edge.second).second;
      }
      contacts.push_back(Contact{finger_index, k, p, normal_toward(b - a, obj.pose.translation(), p),
                                 s_.object.friction, ContactKind::Enveloping});
    }
    return contacts;
  }

  FingerState mechanics_of(const PlacedSolid& obj, FingerWorkspace& ws, const FingerTrack& t,
                           const FingerPose& fp) const {
    return finger_state(s_.space, s_.hand.fingers[t.finger], ws, t.palm(), fp.q,
                        contacts_of(obj, t.finger, t.point, fp));
  }

  const Scenario& s_;
  PlacedSolid reference_;
  std::vector<PlacedSolid> poses_;
  std::shared_ptr<const geometry::MeshSolid> mesh_;  // the mesh path (object frame); null: convex
  std::vector<Shape> object_shapes_;  // the surface, for FCL queries of a URDF palm
  std::vector<GeneralIk> general_;     // per finger
  std::vector<std::optional<PlanarFingerIk>> planar_;
  std::vector<std::optional<Eigen::VectorXd>> rest_;
  std::vector<std::vector<Bound>> link_bounds_;  // URDF hands: [finger][link], in the link's frame
  mutable std::mutex pairs_mutex_;                // guards pairs_clear_ (step 1 is shared by the threads)
  mutable std::map<PairKey, bool> pairs_clear_;   // urdf_pair_clear's verdicts
  std::unique_ptr<const detail::PlacedObstacles> obstacles_;  // null: the scene has none (no work per track)
};

}  // namespace

namespace detail {
std::unique_ptr<const Step1> make_spatial_step1(const Scenario& scenario, SpatialObjectPath path) {
  return std::make_unique<SpatialStep1>(scenario, path);
}
}  // namespace detail

}  // namespace graspopt
