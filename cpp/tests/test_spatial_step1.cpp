// The spatial step 1 and search on the planar problem embedded in 3-D
// (spatial_case1.hpp): the planar search is the independent answer.
#include "gtest_support.hpp"
#include "spatial_case1.hpp"

#include "graspopt/hand_model.hpp"
#include "graspopt/candidates.hpp"
#include "graspopt/scenario_file.hpp"
#include "graspopt/search.hpp"
#include "graspopt/solid.hpp"

#include <cmath>
#include <cstdint>
#include <random>

using namespace graspopt;
using Eigen::Vector3d;

namespace {

// A hand-built spatial scene: a cube of half-side 0.02 at the origin; two
// two-link fingers (links 0.05) whose joints turn about y, so each moves in
// a vertical x-z plane, bending down (q2 ∈ [0, π]: rotation about y turns x
// towards −z); candidates on the top face z = 0.02 with normal −z.
Scenario cube_scene(const Vector3d& mount_b, double q1_lower = -kPi, double q1_upper = kPi) {
  Scenario s;
  s.space = Space::Spatial;
  const Box cube{Vector3d::Constant(0.02)};
  s.object.surface = surface_mesh(cube);
  const MassProperties m = with_mass(mass_properties(cube, 1.0), 0.1);
  s.object.mass = m.mass;
  s.object.inertia = m.inertia;
  s.object.friction = 0.5;
  s.object.candidates = {CandidatePoint{Vector3d(0.0, 0.0, 0.02), -Vector3d::UnitZ()},
                         CandidatePoint{Vector3d(0.01, 0.0, 0.02), -Vector3d::UnitZ()},
                         CandidatePoint{Vector3d(0.0, 0.01, 0.02), -Vector3d::UnitZ()}};
  auto link = [](double lower, double upper) {
    Link l = rod_link(0.05, 0.02, lower, upper);
    l.axis = Vector3d::UnitY();
    return l;
  };
  Pose b = Pose::Identity();
  b.translation() = mount_b;
  s.hand.fingers.emplace_back(std::vector<Link>{link(q1_lower, q1_upper), link(0.0, kPi)}, Pose::Identity(), "a");
  s.hand.fingers.emplace_back(std::vector<Link>{link(q1_lower, q1_upper), link(0.0, kPi)}, b, "b");
  s.hand.base_segments.push_back({Vector3d::Zero(), Vector3d(0.03, 0.0, 0.0)});
  Pose lifted_pose = Pose::Identity();
  lifted_pose.translation() = Vector3d(0.0, 0.0, 0.001);
  s.poses = {Pose::Identity(), lifted_pose};
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(6), weight = Eigen::VectorXd::Zero(6);
  weight(2) = s.object.mass * 9.8;
  s.sets.accelerations.assign(2, {zero});
  s.sets.wrenches.assign(2, {WrenchVertex{weight, Vector3d(0.0, 0.0, -9.8)}});
  s.search.bases = {Vector3d(-0.05, 0.0, 0.04)};
  s.cones = ConeModel{8, ConeApproximation::Inscribed};
  validate(s);
  return s;
}

Candidate at(const Vector3d& base, std::vector<int> points, const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
  Candidate c;
  c.base = base;
  c.points = std::move(points);
  c.rotation = r;
  return c;
}

// Each rule made to fail once, the geometry worked out by hand (comments).
TEST(SpatialStep1, EachRuleFailsOnAHandBuiltScene) {
  const Vector3d above(-0.05, 0.0, 0.04);
  const Scenario s = cube_scene(Vector3d(0.0, 0.01, 0.0));
  // From (−0.05, 0.04) in x-z, points (0, 0.02) and (0.01, 0.02) are 0.054
  // and 0.063 away (< 0.1); bending down puts the elbow above the line, so
  // higher than z = 0.02: each last link comes down onto the top face.
  // Finger b's plane is y = 0.01, through point 2.
  const Evaluation ok = evaluate(s, at(above, {0, 2}));
  EXPECT_EQ(ok.rejection, Rejection::None) << ok.reason;
  for (const FingerTrack& t : ok.fingers) {
    ASSERT_TRUE(t.feasible());
    for (size_t p = 0; p < t.poses.size(); ++p) {  // the fingertip on the moved point
      const Vector3d target = s.poses[p] * s.object.candidates[t.point].point;
      EXPECT_LT((t.poses[p].points.col(2) - target).norm(), 1e-9);
    }
    EXPECT_GT(t.reference.points(2, 1), 0.02) << "the elbow is above the top face";
  }
  // Far away: out of reach.
  EXPECT_EQ(evaluate(s, at(Vector3d(0.5, 0.0, 0.0), {0, 2})).rejection, Rejection::Unreachable);
  // From below, (0, −0.05) to (0, 0.02): 0.07 apart; the elbow bending down
  // (the one within q2 ∈ [0, π]) is at x = −0.036, z = −0.015, and link 2
  // from it to the point crosses x = −0.02 at z ≈ 0.0004, inside the cube.
  EXPECT_EQ(evaluate(s, at(Vector3d(0.0, 0.0, -0.05), {0, 2})).rejection, Rejection::LinkObject);
  // Link 1 kept pointing steeply down (q1 ∈ [1.0, 1.2]): no solution within limits.
  const Scenario limited = cube_scene(Vector3d(0.0, 0.01, 0.0), 1.0, 1.2);
  EXPECT_EQ(evaluate(limited, at(above, {0, 2})).rejection, Rejection::JointLimits);
  // Both fingers on one mount: their first links meet at the first joint.
  const Scenario crowded = cube_scene(Vector3d::Zero());
  EXPECT_EQ(evaluate(crowded, at(above, {0, 1})).rejection, Rejection::FingerFinger);
  // The base segment (0 → 0.03 along the palm's x) from (−0.01, 0, 0.05):
  // clear as it is; turned by π/2 about y (x → −z) it reaches down to
  // z = 0.02, the top face.
  const Vector3d over(-0.01, 0.0, 0.05);
  const Eigen::Matrix3d down = Eigen::AngleAxisd(kPi / 2, Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NE(evaluate(s, at(over, {0, 2})).rejection, Rejection::BaseObject);
  EXPECT_EQ(evaluate(s, at(over, {0, 2}, down)).rejection, Rejection::BaseObject);
}

// A ceiling over the hand-built scene (a plane with normal −z: solid above).
// Each finger reaches from (−0.05, 0.04) in its x-z plane to (0, 0.02 + lift)
// with two 0.05 links, its elbow above that line: half-way along it and
// √(0.05² − (d/2)²) across, d the distance; the perpendicular's z share is
// 0.05/d. Lifted by 0.001 (pose 1) the elbow is higher (d is shorter), so
// the ceiling first touches there; the palm (z = 0.04) stays under it.
TEST(SpatialStep1, ACeilingRejectsFromTheHighestElbow) {
  const Vector3d above(-0.05, 0.0, 0.04);
  auto elbow_z = [](double lift) {
    const double dz = 0.02 + lift - 0.04, d = std::hypot(0.05, dz);
    return 0.04 + dz / 2 + std::sqrt(0.05 * 0.05 - d * d / 4) * 0.05 / d;
  };
  const double highest = elbow_z(0.001);
  ASSERT_GT(highest, elbow_z(0.0));
  auto with_ceiling = [&](double z, Obstacle::Frame frame) {
    Scenario s = cube_scene(Vector3d(0.0, 0.01, 0.0));
    Obstacle o;
    o.kind = Obstacle::Kind::Plane;
    o.frame = frame;
    o.point = Vector3d(0.0, 0.0, z);
    o.normal = -Vector3d::UnitZ();
    s.obstacles.push_back(o);
    validate(s);
    return evaluate(s, at(above, {0, 2}));
  };
  EXPECT_EQ(with_ceiling(highest + 1e-7, Obstacle::Frame::World).rejection, Rejection::None);
  const Evaluation low = with_ceiling(highest - 1e-7, Obstacle::Frame::World);
  EXPECT_EQ(low.rejection, Rejection::Obstacle);
  EXPECT_EQ(low.fingers[0].failed_pose, 1) << low.reason;
  EXPECT_NEAR(low.fingers[0].reference.points(2, 1), elbow_z(0.0), 1e-12);  // the hand derivation is step 1's elbow
  // Carried with the object the ceiling rises by 0.001 at pose 1: then the elbow at B_r decides.
  const Evaluation carried = with_ceiling(elbow_z(0.0) - 1e-7, Obstacle::Frame::Object);
  EXPECT_EQ(carried.rejection, Rejection::Obstacle);
  EXPECT_EQ(carried.fingers[0].failed_pose, -1) << carried.reason;
  EXPECT_EQ(with_ceiling(elbow_z(0.0) + 1e-7, Obstacle::Frame::Object).rejection, Rejection::None);
  EXPECT_EQ(with_ceiling(elbow_z(0.0) + 1e-7, Obstacle::Frame::World).rejection, Rejection::Obstacle);
  // Down to the palm's height (0.04) the palm's segment touches first: the base's verdict.
  EXPECT_EQ(with_ceiling(0.04, Obstacle::Frame::World).rejection, Rejection::Obstacle);
  EXPECT_NE(with_ceiling(0.04, Obstacle::Frame::World).reason.find("the palm"), std::string::npos);
}

// A URDF finger (tests/data/three_finger_hand.urdf, finger a: three z
// joints from (0.02, 0, 0.01) on the palm, bending towards +y, a contact
// sphere of radius 0.008 on its tip) on the −x face of a 0.04 cube, the palm
// placed where the sphere at q = (−0.5, 0.8, 0.6) touches the face's centre: the sphere touches the point
// at B_r, and the point it touches with stays fixed in the tip link as the
// cube moves (paper, assumption 3). Off the finger's plane it is unreachable.
TEST(SpatialStep1, UrdfFingerKeepsItsContactPointInTheTipLink) {
  const double r = 0.008;
  const auto hand = std::make_shared<const HandModel>(load_hand(
      std::string(GRASPOPT_TEST_DATA_DIR) + "/three_finger_hand.urdf", "palm",
      {FingerSpec{"a_tip", TipContact{Vector3d::Zero(), r}, std::nullopt}}));
  Scenario s;
  s.space = Space::Spatial;
  const Box cube{Vector3d::Constant(0.02)};
  s.object.surface = surface_mesh(cube);
  const MassProperties m = with_mass(mass_properties(cube, 1.0), 0.1);
  s.object.mass = m.mass;
  s.object.inertia = m.inertia;
  s.object.friction = 0.5;
  s.object.candidates = {CandidatePoint{Vector3d(-0.02, 0.0, 0.0), Vector3d::UnitX()},
                         CandidatePoint{Vector3d(-0.02, 0.005, 0.005), Vector3d::UnitX()}};
  s.hand.fingers = hand->fingers();
  s.hand.urdf = hand;
  Pose moved = Pose::Identity();
  moved.translation() = Vector3d(0.003, 0.002, 0.0);
  moved.linear() = Eigen::AngleAxisd(0.05, Vector3d::UnitZ()).toRotationMatrix();
  s.poses = {Pose::Identity(), moved};
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  s.sets.accelerations.assign(2, {zero});
  s.sets.wrenches.assign(2, {WrenchVertex{zero, Vector3d::Zero()}});
  const Vector3d q0_touch = hand->contact_centre(0, Eigen::Vector3d(-0.5, 0.8, 0.6)) + r * Vector3d::UnitX();
  s.search.bases = {Vector3d(-0.02, 0.0, 0.0) - q0_touch};  // finger a's plane is then z = 0
  validate(s);
  const Pose palm = s.search.palm(0);
  const Evaluation e = evaluate(s, at(s.search.bases[0], {0}));
  ASSERT_EQ(e.rejection, Rejection::None) << e.reason;
  const FingerTrack& t = e.fingers[0];
  const Vector3d n = s.object.candidates[0].normal, c = s.object.candidates[0].point;
  EXPECT_LT((hand->contact_centre(0, t.reference.q, palm) - (c - r * n)).norm(), 1e-9) << "the sphere touches at B_r";
  const Vector3d fixed = hand->tip_frame(0, t.reference.q, palm).inverse() * c;
  for (size_t p = 0; p < s.poses.size(); ++p) {
    const Vector3d target = s.poses[p] * c;
    EXPECT_LT((hand->tip_frame(0, t.poses[p].q, palm) * fixed - target).norm(), 1e-9) << "pose " << p;
    EXPECT_LT((t.poses[p].points.col(3) - target).norm(), 1e-15) << "the last link ends on the point";
  }
  // Turned, the contact point is still on the sphere: r from its centre.
  EXPECT_NEAR((hand->contact_centre(0, t.poses[1].q, palm) - s.poses[1] * c).norm(), r, 1e-9);
  EXPECT_EQ(evaluate(s, at(s.search.bases[0], {1})).rejection, Rejection::Unreachable) << "z = 0.005: off its plane";
}

// The same finger at q0 = (0.5, π/2 − 0.5, 0.1745): link 2 along +y at
// x = c − 0.0028 (c: the face), link 3 tilted back 10° onto a point 0.005
// below the face's top edge. Link 2's segment stays 0.0028 from the cube
// (more than δ), but its collision box (0.014 thick) reaches 0.0042 into it.
TEST(SpatialStep1, UrdfLinkGeometryMustClearTheObject) {
  const double r = 0.008;
  const Eigen::Vector3d q0(0.5, 3.141592653589793 / 2 - 0.5, 0.17453292519943295);
  const auto hand = std::make_shared<const HandModel>(load_hand(
      std::string(GRASPOPT_TEST_DATA_DIR) + "/three_finger_hand.urdf", "palm",
      {FingerSpec{"a_tip", TipContact{Vector3d::Zero(), r}, Eigen::VectorXd(q0)}}));
  Scenario s;
  s.space = Space::Spatial;
  const Box cube{Vector3d::Constant(0.02)};
  s.object.surface = surface_mesh(cube);
  const MassProperties m = with_mass(mass_properties(cube, 1.0), 0.1);
  s.object.mass = m.mass;
  s.object.inertia = m.inertia;
  s.object.friction = 0.5;
  const Vector3d point(-0.02, 0.015, 0.0);
  s.object.candidates = {CandidatePoint{point, Vector3d::UnitX()}};
  s.hand.fingers = hand->fingers();
  s.hand.urdf = hand;
  s.poses = {Pose::Identity()};
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  s.sets.accelerations.assign(1, {zero});
  s.sets.wrenches.assign(1, {WrenchVertex{zero, Vector3d::Zero()}});
  s.search.bases = {point - (hand->contact_centre(0, q0) + r * Vector3d::UnitX())};
  validate(s);
  const Evaluation e = evaluate(s, at(s.search.bases[0], {0}));
  EXPECT_EQ(e.rejection, Rejection::LinkObject) << e.reason;
  // At the IK's own answer (the rest only steers it): link 2's segment lies
  // wholly at x < −0.02 − δ, so it is more than δ from the cube, while a
  // corner of its box (centred on the segment, 0.04 × 0.014 in the finger's
  // plane z = 0) lies inside the cube.
  const FingerTrack& t = e.fingers[0];
  ASSERT_EQ(t.failed_pose, -1);
  const Vector3d a2 = t.reference.points.col(1), a3 = t.reference.points.col(2);
  EXPECT_LT(std::max(a2.x(), a3.x()), -0.02 - s.search.enveloping_tolerance);
  const Vector3d u = (a3 - a2).normalized(), v = Vector3d::UnitZ().cross(u), centre = (a2 + a3) / 2;
  EXPECT_NEAR((a3 - a2).norm(), 0.04, 1e-12);
  bool corner_inside = false;
  for (double su : {-1.0, 1.0})
    for (double sv : {-1.0, 1.0}) {
      const Vector3d corner = centre + su * 0.02 * u + sv * 0.007 * v;
      corner_inside = corner_inside || (corner.cwiseAbs().array() < 0.02).all();
    }
  EXPECT_TRUE(corner_inside) << "a2 " << a2.transpose() << ", a3 " << a3.transpose();
}

TEST(SpatialStep1, EmbeddedCase1GivesThePlanarAnswer) {
  const Scenario plane = graspopt_test_scenarios::small_case1();
  const Scenario space = graspopt_test_scenarios::spatial_case1();
  const SearchResult p = solve(plane), r = solve(space);
  ASSERT_EQ(p.status, SearchStatus::Optimal);
  ASSERT_EQ(r.status, SearchStatus::Optimal);
  EXPECT_EQ(r.stats.candidates, p.stats.candidates);
  EXPECT_EQ(r.stats.feasible, p.stats.feasible);
  EXPECT_EQ(r.stats.enveloping, p.stats.enveloping);
  EXPECT_EQ(r.stats.rejected, p.stats.rejected);
  for (const char* rule : {"unreachable", "joint_limits", "link_object", "contact_change"})
    EXPECT_GT(p.stats.rejected.count(rule) ? p.stats.rejected.at(rule) : 0, 0) << rule << ": compared above (small Case I: 3024, 3507, 6813, 158)";
  EXPECT_EQ(r.optimum_index, p.optimum_index);
  EXPECT_NEAR(r.rho, p.rho, 1e-9 * p.rho);
  EXPECT_TRUE(r.optimum.enveloping());
  RecordProperty("feasible", static_cast<int>(r.stats.feasible));
  RecordProperty("rho", std::to_string(r.rho));
  std::cout << "feasible " << r.stats.feasible << " of " << r.stats.candidates << ", rho " << r.rho << " vs "
            << p.rho << " (diff " << r.rho - p.rho << ")\n";
}

// The paper's Cases I and II in full (examples/paper-case{1,2}.toml: 21 × 21
// bases × 40 × 39 point pairs) embedded in 3-D the same way.
void expect_paper_case_embedded(const std::string& file) {
  const Scenario plane = load_scenario(std::string(GRASPOPT_EXAMPLES_DIR) + "/" + file).scenario;
  const Scenario space = graspopt_test_scenarios::embedded_in_3d(plane, 0.03);
  const SearchResult p = solve(plane), r = solve(space);
  ASSERT_EQ(p.status, SearchStatus::Optimal);
  ASSERT_EQ(r.status, SearchStatus::Optimal);
  EXPECT_EQ(r.stats.candidates, p.stats.candidates);
  EXPECT_EQ(r.stats.feasible, p.stats.feasible);
  EXPECT_EQ(r.stats.enveloping, p.stats.enveloping);
  EXPECT_EQ(r.stats.rejected, p.stats.rejected);
  EXPECT_EQ(r.optimum_index, p.optimum_index);
  EXPECT_NEAR(r.rho, p.rho, 1e-9 * p.rho);
  EXPECT_EQ(r.optimum.enveloping(), p.optimum.enveloping());
  std::cout << file << ": " << r.stats.candidates << " candidates, feasible " << r.stats.feasible << " (enveloping "
            << r.stats.enveloping << "), rho " << r.rho << " vs " << p.rho << " (diff " << r.rho - p.rho << ")\n";
}

TEST(SpatialStep1, EmbeddedPaperCase1GivesThePlanarAnswer) { expect_paper_case_embedded("paper-case1.toml"); }
TEST(SpatialStep1, EmbeddedPaperCase2GivesThePlanarAnswer) { expect_paper_case_embedded("paper-case2.toml"); }

// The same with the whole scene turned (the palm then turned too): a half
// turn about an in-plane axis, so the joint axes point along −z, and a turn
// about z.
TEST(SpatialStep1, TurnedPalmsGiveThePlanarAnswer) {
  const Scenario plane = graspopt_test_scenarios::small_case1();
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7, Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(3.141592653589793, Vector3d(1.0, 2.0, 0.0).normalized()))
                                .toRotationMatrix();
  const Scenario space = graspopt_test_scenarios::turned(graspopt_test_scenarios::spatial_case1(), R);
  const SearchResult p = solve(plane), r = solve(space);
  ASSERT_EQ(r.status, SearchStatus::Optimal);
  EXPECT_EQ(r.stats.feasible, p.stats.feasible);
  EXPECT_EQ(r.stats.rejected, p.stats.rejected);
  EXPECT_EQ(r.optimum_index, p.optimum_index);
  EXPECT_NEAR(r.rho, p.rho, 1e-9 * p.rho);
  EXPECT_TRUE(r.optimum.candidate.rotation.isApprox(R, 1e-15));
  EXPECT_TRUE(r.optimum.fingers[0].rotation.isApprox(R, 1e-15));
}

// Branch and bound proves what exhaustive search finds, and neither depends
// on the thread count (the turned scene: every spatial path at work).
TEST(SpatialStep1, BranchAndBoundEqualsExhaustiveOnAnyThreads) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-0.4, Vector3d::UnitZ()).toRotationMatrix();
  const Scenario s = graspopt_test_scenarios::turned(graspopt_test_scenarios::spatial_case1(), R);
  SearchOptions exhaustive;
  exhaustive.exhaustive = true;
  exhaustive.threads = 1;
  const SearchResult ex = solve(s, exhaustive);
  ASSERT_EQ(ex.status, SearchStatus::Optimal);
  for (int threads : {1, 2, 3}) {
    SearchOptions o;
    o.threads = threads;
    const SearchResult bb = solve(s, o);
    ASSERT_EQ(bb.status, SearchStatus::Optimal);
    EXPECT_EQ(bb.optimum_index, ex.optimum_index) << threads << " threads";
    EXPECT_EQ(bb.rho, ex.rho) << threads << " threads";
    EXPECT_EQ(bb.stats.feasible, ex.stats.feasible);
    EXPECT_EQ(bb.stats.rejected, ex.stats.rejected);
    EXPECT_LT(bb.stats.lp_solves, ex.stats.lp_solves) << "the bound prunes";
  }
}

// The embedded Case I turned by a random rotation, on a random subsample:
// its exact circular cones give the planar ρ (a turn changes nothing for a
// round cone, and out-of-plane forces only constrain), so the bracket must
// hold around the planar search's ρ on the same candidates, and narrow as
// the pyramids get more sides.
TEST(SpatialStep1, BracketHoldsAndNarrows) {
  const Scenario plane = graspopt_test_scenarios::small_case1();
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int instance = 0; instance < 3; ++instance) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    Scenario s = graspopt_test_scenarios::turned(graspopt_test_scenarios::spatial_case1(), q.toRotationMatrix());
    SearchOptions o;
    o.subsample = 7000;  // half the candidates: a few dozen feasible ones
    o.seed = 100 + static_cast<std::uint64_t>(instance);
    const SearchResult exact = solve(plane, o);
    ASSERT_EQ(exact.status, SearchStatus::Optimal);
    std::vector<double> gaps;
    for (int sides : {4, 8, 16}) {
      s.cones.sides = sides;
      const BracketResult b = solve_bracket(s, o);
      ASSERT_EQ(b.inscribed.status, SearchStatus::Optimal) << sides;
      ASSERT_EQ(b.circumscribed.status, SearchStatus::Optimal) << sides;
      EXPECT_GE(b.upper(), exact.rho * (1 - 1e-9)) << "instance " << instance << ", " << sides << " sides";
      EXPECT_LE(b.lower(), exact.rho * (1 + 1e-9)) << "instance " << instance << ", " << sides << " sides";
      gaps.push_back(b.upper() - b.lower());
      std::cout << "instance " << instance << " m " << sides << ": " << b.lower() << " <= " << exact.rho << " <= "
                << b.upper() << "\n";
    }
    EXPECT_LT(gaps[2], gaps[0]) << "instance " << instance;
    EXPECT_LT(gaps[2], 0.1 * exact.rho) << "instance " << instance;
  }
  EXPECT_THROW(solve_bracket(plane), std::invalid_argument);
}

}  // namespace
