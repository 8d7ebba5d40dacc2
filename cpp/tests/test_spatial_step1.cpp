// The spatial step 1 and search on the planar problem embedded in 3-D
// (spatial_case1.hpp): the planar search is the independent answer.
#include "gtest_support.hpp"
#include "spatial_case1.hpp"

#include "graspopt/search.hpp"

#include <cmath>

using namespace graspopt;
using Eigen::Vector3d;

namespace {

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
  EXPECT_EQ(r.optimum_index, p.optimum_index);
  EXPECT_NEAR(r.rho, p.rho, 1e-9 * p.rho);
  EXPECT_TRUE(r.optimum.enveloping());
  RecordProperty("feasible", static_cast<int>(r.stats.feasible));
  RecordProperty("rho", std::to_string(r.rho));
  std::cout << "feasible " << r.stats.feasible << " of " << r.stats.candidates << ", rho " << r.rho << " vs "
            << p.rho << " (diff " << r.rho - p.rho << ")\n";
}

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

}  // namespace
