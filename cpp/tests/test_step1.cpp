// Step 1 of the search (paper §4.1: which candidate grasps are feasible)
// through the public API only (graspopt/search.hpp): the size and order of
// the search space counted by hand, solve()'s step-1 tally against evaluate()
// of every candidate one by one, the reach of the small Case I's straight
// two-link fingers (r ≤ l1 + l2) and their fingertips by forward kinematics
// written here, and the candidates refused outright.
#include "gtest_support.hpp"
#include "small_case1.hpp"

#include <graspopt/search.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <sstream>
#include <map>
#include <string>
#include <vector>

namespace {

using graspopt::Candidate;
using graspopt::Evaluation;
using graspopt::Rejection;
using graspopt::Scenario;
using Eigen::Vector3d;

// Finger 1's first joint (the hand frame) when the base is at `base`.
Vector3d first_joint(const Scenario& s, int finger, const Vector3d& base) {
  return base + s.hand.fingers[finger].mount().translation();
}

// Reach of a straight finger: the sum of its links' lengths.
double reach(const Scenario& s, int finger) {
  double r = 0.0;
  for (const graspopt::Link& l : s.hand.fingers[finger].links()) r += l.tip.norm();
  return r;
}

// Where candidate point `point` is with the object at `pose`.
Vector3d placed_point(const Scenario& s, const graspopt::Pose& pose, int point) {
  return pose * s.object.candidates[point].point;
}

// The search space's size counted by hand: every base with every ordered
// pair of distinct points; and solve()'s step 1 accounts for each candidate
// once, as feasible or under one reason.
TEST(Step1, CountsEveryCandidateOnce) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  ASSERT_EQ(s.hand.fingers.size(), 2u);
  const int P = static_cast<int>(s.object.candidates.size());
  long pairs = 0;
  for (int a = 0; a < P; ++a)
    for (int b = 0; b < P; ++b) pairs += a != b;
  EXPECT_EQ(pairs, static_cast<long>(P) * (P - 1));
  const graspopt::SearchResult r = graspopt::solve(s);
  EXPECT_EQ(r.stats.candidates, static_cast<long>(s.search.bases.size()) * pairs) << "bases × P(P−1)";
  long rejected = 0;
  for (const auto& [reason, count] : r.stats.rejected) {
    EXPECT_GT(count, 0) << "reason " << reason << " listed with no candidate";
    rejected += count;
  }
  EXPECT_EQ(r.stats.feasible + rejected, r.stats.candidates) << "feasible + Σ rejected vs candidates";
  EXPECT_GT(r.stats.feasible, 0);
  EXPECT_LE(r.stats.enveloping, r.stats.feasible);
}

// The fixed candidate order: bases in order, then finger 1's point, then
// finger 2's among the points finger 1 left (lexicographic, distinct).
TEST(Step1, CandidateOrderByHand) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  const long P = static_cast<long>(s.object.candidates.size()), per_base = P * (P - 1);
  for (long index = 0; index < static_cast<long>(s.search.bases.size()) * per_base; ++index) {
    const long base = index / per_base, k = index % per_base;
    const int p1 = static_cast<int>(k / (P - 1)), d2 = static_cast<int>(k % (P - 1));
    const int p2 = d2 < p1 ? d2 : d2 + 1;  // the d2-th point other than p1
    const Candidate c = graspopt::candidate_at(s, index);
    ASSERT_EQ(c.points, (std::vector<int>{p1, p2})) << "candidate " << index;
    ASSERT_EQ(c.base, s.search.bases[static_cast<size_t>(base)]) << "candidate " << index;
  }
}

// solve()'s step 1 (per-finger tracks shared by every pair) against
// evaluate() of each candidate on its own: the same verdict on every one.
TEST(Step1, SolveTallyMatchesEvaluateOfEachCandidate) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  const graspopt::SearchResult r = graspopt::solve(s);
  std::map<std::string, long> rejected;
  long feasible = 0, enveloping = 0;
  graspopt::Workers workers(1);
  for (long index = 0; index < r.stats.candidates; ++index) {
    const Evaluation e = graspopt::evaluate(s, graspopt::candidate_at(s, index), workers);
    if (e.rejection == Rejection::None) {
      ++feasible;
      enveloping += e.enveloping();
    } else {
      ++rejected[graspopt::to_string(e.rejection)];
    }
  }
  EXPECT_EQ(r.stats.feasible, feasible);
  EXPECT_EQ(r.stats.enveloping, enveloping);
  EXPECT_EQ(r.stats.rejected, rejected);
}

// A base far below the object: the base is clear of it, and by hand every
// candidate point at every pose is farther than l1 + l2 from either first
// joint, so step 1 rejects the grasp as unreachable.
TEST(Step1, FarBaseIsUnreachable) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  const Vector3d base(0.0, -1.0, 0.0);
  for (int finger = 0; finger < 2; ++finger)
    for (const graspopt::Pose& pose : s.poses)
      for (int p = 0; p < static_cast<int>(s.object.candidates.size()); ++p)
        ASSERT_GT((placed_point(s, pose, p) - first_joint(s, finger, base)).norm(), reach(s, finger));
  const Evaluation e = graspopt::evaluate(s, Candidate{base, {0, 25}});
  EXPECT_FALSE(e.feasible);
  EXPECT_EQ(e.rejection, Rejection::Unreachable);
  // The first finger (in check_candidate's order) fails already at B_r.
  // ... and says how far out of reach, by the test's own geometry (placed_point, first_joint, reach).
  const double distance = (placed_point(s, s.reference_pose, 0) - first_joint(s, 0, base)).norm();
  std::ostringstream detail;
  detail.precision(4);
  detail << ": the point is " << distance << " m from the finger's first joint, " << distance - reach(s, 0)
         << " m beyond its links' reach of " << reach(s, 0) << " m";
  EXPECT_EQ(e.reason, "step 1: unreachable (finger 1 on point 0, at the reference pose B_r)" + detail.str());
  EXPECT_TRUE(std::isinf(e.result.rho)) << "a grasp step 1 rejects has no ρ";
  EXPECT_TRUE(std::isinf(e.rho()));
}

// Finger 1's first joint on the pivot of Case I's rotations: every pose
// keeps each point's distance r from it, so step 1's reach test is r ≤
// l1 + l2 at every pose, derived here for each point of the left side. Where
// finger 1 is allowed, its fingertip (forward kinematics written out here
// for two straight links) is on the point, at B_r and at every pose.
TEST(Step1, ReachOfAStraightTwoLinkFinger) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  const Vector3d pivot(-0.005, -0.065, 0.0);  // small_case1's centre of rotation
  for (const graspopt::Pose& pose : s.poses) ASSERT_LT((pose * pivot - pivot).norm(), 1e-15) << "poses turn about the pivot";
  const Vector3d base = pivot - s.hand.fingers[0].mount().translation();
  const double l1 = s.hand.fingers[0].links()[0].tip.x(), l2 = s.hand.fingers[0].links()[1].tip.x();
  for (const graspopt::Link& l : s.hand.fingers[0].links()) ASSERT_EQ(l.tip.tail<2>().norm(), 0.0) << "straight links";
  // Finger 1 on the left side (normals +x); finger 2 on any point of the right.
  const int P = static_cast<int>(s.object.candidates.size());
  int right_point = 0;
  while (right_point < P && s.object.candidates[right_point].normal.x() > 0) ++right_point;
  ASSERT_LT(right_point, P) << "no point on the right side";
  int reachable = 0, unreachable = 0, allowed = 0;
  for (int p = 0; p < P; ++p) {
    if (!(s.object.candidates[p].normal.x() > 0)) continue;
    const double r = (s.object.candidates[p].point - pivot).norm();
    ASSERT_GT(std::abs(r - (l1 + l2)), 1e-6) << "point " << p << " too near the boundary to tell";
    const graspopt::FingerTrack f1 = graspopt::evaluate(s, Candidate{base, {p, right_point}}).fingers.at(0);
    if (r > l1 + l2) {
      ++unreachable;
      EXPECT_EQ(f1.rejection, Rejection::Unreachable) << "point " << p << " at r = " << r << " > l1 + l2";
      continue;
    }
    ++reachable;
    EXPECT_NE(f1.rejection, Rejection::Unreachable) << "point " << p << " at r = " << r << " ≤ l1 + l2";
    if (!f1.feasible()) continue;
    ++allowed;
    ASSERT_EQ(f1.poses.size(), s.poses.size());
    for (size_t k = 0; k <= s.poses.size(); ++k) {
      const graspopt::FingerPose& fp = k == 0 ? f1.reference : f1.poses[k - 1];
      const graspopt::Pose& pose = k == 0 ? s.reference_pose : s.poses[k - 1];
      const double a1 = fp.q[0], a12 = fp.q[0] + fp.q[1];
      const Vector3d elbow = pivot + l1 * Vector3d(std::cos(a1), std::sin(a1), 0.0);
      const Vector3d tip = elbow + l2 * Vector3d(std::cos(a12), std::sin(a12), 0.0);
      EXPECT_LT((tip - placed_point(s, pose, p)).norm(), 1e-12) << "point " << p << ", pose " << k << " (0: B_r)";
      EXPECT_LT((fp.points.col(0) - pivot).norm(), 1e-15) << "first joint, point " << p << ", pose " << k;
      EXPECT_LT((fp.points.col(1) - elbow).norm(), 1e-12) << "elbow, point " << p << ", pose " << k;
      EXPECT_LT((fp.points.col(2) - tip).norm(), 1e-12) << "fingertip, point " << p << ", pose " << k;
    }
  }
  // Both sides of the boundary are tried, and some grasps are allowed.
  EXPECT_GT(reachable, 0);
  EXPECT_GT(unreachable, 0);
  EXPECT_GT(allowed, 0);
}

// The scenario's reference grasp, when it has one, is a grasp step 1 allows.
TEST(Step1, ReferenceGraspIsFeasible) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  if (!s.reference) GTEST_SKIP() << "small_case1 has no reference grasp";
  const Evaluation e = graspopt::evaluate(s, *s.reference);
  EXPECT_EQ(e.rejection, Rejection::None) << e.reason;
}

// Candidates that are not grasps of the search space are refused, naming
// what is wrong.
TEST(Step1, RefusesMalformedCandidates) {
  const Scenario s = graspopt_test_scenarios::small_case1();
  const Vector3d base = s.search.bases[4];
  const int P = static_cast<int>(s.object.candidates.size());
  EXPECT_INVALID(graspopt::evaluate(s, Candidate{base, {3, 3}}), "different points");
  EXPECT_INVALID(graspopt::evaluate(s, Candidate{base, {P, 0}}), "candidate.points[0]");
  EXPECT_INVALID(graspopt::evaluate(s, Candidate{base, {0, -1}}), "candidate.points[1]");
  EXPECT_INVALID(graspopt::evaluate(s, Candidate{base, {0}}), "one point per finger");
  EXPECT_INVALID(graspopt::evaluate(s, Candidate{Vector3d(std::nan(""), 0.0, 0.0), {0, 1}}), "candidate.base");
  const long total = static_cast<long>(s.search.bases.size()) * P * (P - 1);
  EXPECT_INVALID(graspopt::candidate_at(s, -1), "index");
  EXPECT_INVALID(graspopt::candidate_at(s, total), "index");
  EXPECT_EQ(graspopt::candidate_at(s, total - 1).points, (std::vector<int>{P - 1, P - 2})) << "the last candidate";
}

}  // namespace
