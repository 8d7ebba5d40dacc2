// Step 1's shared parts (step1_common.hpp), moved out of planar_step1.cpp unchanged.
#include "step1_common.hpp"

#include "graspopt/geometry.hpp"

namespace graspopt {
namespace detail {
namespace {

bool boxes_apart(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                 const Eigen::Vector3d& b1, double margin) {
  const Eigen::Array3d amin = a0.cwiseMin(a1).array(), amax = a0.cwiseMax(a1).array();
  const Eigen::Array3d bmin = b0.cwiseMin(b1).array(), bmax = b0.cwiseMax(b1).array();
  return ((amin - margin) > bmax).any() || ((bmin - margin) > amax).any();
}

// A link's capsule radius; a finger built from a KDL chain (a URDF hand) has
// no Link records, and its links are segments between its link points.
double link_radius(const Finger& finger, Eigen::Index k) {
  return finger.links().empty() ? 0.0 : finger.links()[k].radius;
}

}  // namespace

bool finger_poses_clear(const Scenario& s, const std::vector<const FingerPose*>& fp) {
  const double touch = s.search.touch_tolerance;
  for (size_t i = 0; i < fp.size(); ++i) {
    for (size_t j = i + 1; j < fp.size(); ++j) {
      const Finger& fi = s.hand.fingers[i];
      const Finger& fj = s.hand.fingers[j];
      for (Eigen::Index a = 0; a + 1 < fp[i]->points.cols(); ++a) {
        for (Eigen::Index b = 0; b + 1 < fp[j]->points.cols(); ++b) {
          const double ra = link_radius(fi, a), rb = link_radius(fj, b);
          const double margin = touch + ra + rb;
          const Eigen::Vector3d a0 = fp[i]->points.col(a), a1 = fp[i]->points.col(a + 1);
          const Eigen::Vector3d b0 = fp[j]->points.col(b), b1 = fp[j]->points.col(b + 1);
          if (boxes_apart(a0, a1, b0, b1, margin)) continue;  // cheap filter before FCL
          if (geometry::capsule_distance(a0, a1, ra, b0, b1, rb) <= touch) return false;
        }
      }
    }
  }
  return true;
}

bool tracks_clear(const Scenario& s, const std::vector<const FingerTrack*>& fingers) {
  std::vector<const FingerPose*> fp(fingers.size());
  for (size_t i = 0; i < fingers.size(); ++i) fp[i] = &fingers[i]->reference;
  if (!finger_poses_clear(s, fp)) return false;
  for (size_t p = 0; p < s.poses.size(); ++p) {
    for (size_t i = 0; i < fingers.size(); ++i) fp[i] = &fingers[i]->poses[p];
    if (!finger_poses_clear(s, fp)) return false;
  }
  return true;
}

void add_mechanics(const Scenario& s, FingerTrack& track, const FingerStateAt& state_at) {
  if (!track.feasible()) return;
  track.reference.state = std::make_shared<const FingerState>(state_at(-1, track.reference));
  for (size_t i = 0; i < track.poses.size(); ++i) {
    FingerPose& fp = track.poses[i];
    if (fp.has_mechanics()) continue;
    auto state = std::make_shared<const FingerState>(state_at(static_cast<int>(i), fp));
    fp.lp = std::make_shared<const FingerLpBlocks>(finger_lp_blocks(s.space, *state, s.poses[i].translation(), s.cones));
    fp.state = std::move(state);
  }
}

void add_lp_blocks_at(const Scenario& s, FingerTrack& track, int pose, const FingerStateAt& state_at) {
  if (!track.feasible() || track.poses[pose].has_lp_blocks()) return;
  FingerPose& fp = track.poses[pose];
  fp.lp = std::make_shared<const FingerLpBlocks>(
      finger_lp_blocks(s.space, state_at(pose, fp), s.poses[pose].translation(), s.cones));
}

}  // namespace detail
}  // namespace graspopt
