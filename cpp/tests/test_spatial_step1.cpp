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

}  // namespace
