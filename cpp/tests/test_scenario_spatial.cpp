// Spatial scenario files (docs/scenario-format.md, "Spatial scenarios"): the
// small Case I embedded in 3-D written as a file reads as the scenario the
// tests build in code and solves to the planar answer; every bad field is
// refused naming it.
#include "gtest_support.hpp"
#include "spatial_case1.hpp"

#include "graspopt/errors.hpp"
#include "graspopt/scenario_file.hpp"
#include "graspopt/search.hpp"

#include <sstream>
#include <string>

using namespace graspopt;

namespace {

std::string vec(const Eigen::VectorXd& v) {
  std::ostringstream o;
  o.precision(17);
  o << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v(i);
  o << "]";
  return o.str();
}

// small_case1 (small_case1.hpp) as a spatial file: its candidates and REFS
// vertices written out, the rest by the file's generators.
std::string case1_file() {
  const Scenario s = graspopt_test_scenarios::small_case1();
  std::ostringstream f;
  f.precision(17);
  f << R"(format = "graspopt-scenario/1"
name = "case1-3d"
space = "spatial"
[hand.base]
spacing = 0.03
[[hand.fingers]]
[[hand.fingers.links]]
length = 0.05
mass = 0.025
lower = "pi/2"
upper = "pi"
[[hand.fingers.links]]
length = 0.05
mass = 0.025
lower = "-pi"
upper = 0.0
[[hand.fingers]]
[[hand.fingers.links]]
length = 0.05
mass = 0.025
lower = 0.0
upper = "pi/2"
[[hand.fingers.links]]
length = 0.05
mass = 0.025
axis = [0, 0, 1]
lower = 0.0
upper = "pi"
[object]
shape = "box"
size = [0.05, 0.10, 0.03]
)";
  f << "mass = " << s.object.mass << "\nfriction = 0.5\ncandidates = [\n";
  for (const CandidatePoint& c : s.object.candidates)
    f << "  { point = " << vec(c.point) << ", normal = " << vec(c.normal) << " },\n";
  f << R"(]
[workspace.rotation]
axis = [0, 0, 1]
about = [-0.005, -0.065, 0]
angles = [-0.2, -0.1, 0.0, 0.1, 0.2]
[required.accelerations.rotation]
axis = [0, 0, 1]
about = [-0.005, -0.065, 0]
angular_accelerations = [0.5, -0.5]
[required.wrenches]
vertices = [
)";
  for (const WrenchVertex& w : s.sets.wrenches[0])
    f << "  { wrench = " << vec(graspopt_test_scenarios::lifted(w.wrench)) << ", gravity = " << vec(w.gravity) << " },\n";
  f << "]\n[search]\nbases = [";
  for (const Eigen::Vector3d& b : s.search.bases) f << vec(b) << ", ";
  f << "]\n[solver]\ncone_sides = 4\n";
  return f.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test: no '" + from + "' in the file");
  return text.replace(at, from.size(), to);
}

std::string field_of(const std::string& text) {
  try {
    parse_scenario(text, "t.toml");
  } catch (const ScenarioError& e) {
    return e.field();
  }
  return "(accepted)";
}

TEST(ScenarioSpatial, Case1FileIsTheEmbeddedCase) {
  const LoadedScenario loaded = parse_scenario(case1_file(), "t.toml");
  const Scenario& s = loaded.scenario;
  const Scenario built = graspopt_test_scenarios::spatial_case1();
  ASSERT_EQ(s.space, Space::Spatial);
  EXPECT_EQ(loaded.solver.threads, 0);
  EXPECT_EQ(s.cones.sides, 4);
  EXPECT_NEAR(s.object.mass, built.object.mass, 1e-15);
  EXPECT_LT((s.object.inertia - built.object.inertia).norm(), 1e-15);
  ASSERT_EQ(s.poses.size(), built.poses.size());
  for (size_t p = 0; p < s.poses.size(); ++p) {
    EXPECT_LT((s.poses[p].matrix() - built.poses[p].matrix()).norm(), 1e-15);
    for (size_t j = 0; j < s.sets.accelerations[p].size(); ++j)
      EXPECT_LT((s.sets.accelerations[p][j] - built.sets.accelerations[p][j]).norm(), 1e-15);
  }
  const SearchResult plane = solve(graspopt_test_scenarios::small_case1()), r = solve(s, SearchOptions{});
  ASSERT_EQ(r.status, SearchStatus::Optimal);
  EXPECT_EQ(r.stats.feasible, plane.stats.feasible);
  EXPECT_EQ(r.optimum_index, plane.optimum_index);
  EXPECT_NEAR(r.rho, plane.rho, 1e-9 * plane.rho);
}

TEST(ScenarioSpatial, GeneratorsAndPalms) {
  std::string text = replaced(case1_file(), "bases = [", "orientations = [[[1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, -1, 0], [1, 0, 0], [0, 0, 1]]]\nbases = [");
  const Scenario s = parse_scenario(text, "t.toml").scenario;
  ASSERT_EQ(s.search.bases.size(), 18u);  // 9 positions x 2 orientations, position outer
  EXPECT_EQ(s.search.bases[0], s.search.bases[1]);
  EXPECT_TRUE(s.search.rotations[1].isApprox(Eigen::AngleAxisd(3.141592653589793 / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix()));
  // A box's face lattice: 6 faces × 2 × 2; a cylinder's side and caps; gravity from a cap.
  const std::string cands = case1_file().substr(case1_file().find("candidates = ["));
  const std::string tail = cands.substr(0, cands.find("]\n[workspace") + 2);
  text = replaced(case1_file(), tail, "candidates = { per_side = 2 }\n");
  EXPECT_EQ(parse_scenario(text, "t.toml").scenario.object.candidates.size(), 24u);
  text = replaced(replaced(text, "shape = \"box\"\nsize = [0.05, 0.10, 0.03]", "shape = \"cylinder\"\nradius = 0.03\nheight = 0.1\nsides = 16"),
                  "candidates = { per_side = 2 }", "candidates = { around = 8, along = 3 }");
  const Scenario cyl = parse_scenario(text, "t.toml").scenario;
  EXPECT_EQ(cyl.object.candidates.size(), 24u);
  EXPECT_EQ(cyl.object.surface.triangles.size(), 64u);
  const std::string refs = text.substr(text.find("[required.wrenches]"));
  text = replaced(text, refs.substr(0, refs.find("[search]")),
                  "[required.wrenches.gravity_cap]\ncount = 5\ncap_angle = 0.3\n");
  const Scenario cap = parse_scenario(text, "t.toml").scenario;
  ASSERT_EQ(cap.sets.wrenches[0].size(), 5u);
  EXPECT_NEAR(cap.sets.wrenches[0][0].wrench(2), cyl.object.mass * 9.8, 1e-12);  // the centre: straight up
  EXPECT_NEAR(cap.sets.wrenches[0][0].gravity.z(), -9.8, 1e-12);
}

TEST(ScenarioSpatial, EveryBadFieldIsNamed) {
  const std::string good = case1_file();
  EXPECT_EQ(field_of(good), "(accepted)");
  EXPECT_EQ(field_of(replaced(good, "shape = \"box\"", "shape = \"sphere\"")), "object.shape");
  EXPECT_EQ(field_of(replaced(good, "size = [0.05, 0.10, 0.03]", "size = [0.05, -0.10, 0.03]")), "object.size");
  EXPECT_EQ(field_of(replaced(good, "size = [0.05, 0.10, 0.03]", "size = [0.05, 0.10]")), "object.size");
  EXPECT_EQ(field_of(replaced(good, "size = [0.05, 0.10, 0.03]", "size = [0.05, 0.10, 0.03]\nradius = 1")), "object.radius");
  EXPECT_EQ(field_of(replaced(good, "mass = 0.40", "density = 100\nmass = 0.40")), "object.density");
  EXPECT_EQ(field_of(replaced(good, "friction = 0.5", "friction = 0.5\nweight = 4")), "object.weight");
  EXPECT_EQ(field_of(replaced(good, "axis = [0, 0, 1]\nlower", "axis = [0, 0, 0]\nlower")), "hand.fingers[1].links[1].axis");
  EXPECT_EQ(field_of(replaced(good, "about = [-0.005, -0.065, 0]", "about = [-0.005, -0.065]")), "workspace.rotation.about");
  EXPECT_EQ(field_of(replaced(good, "angular_accelerations", "axis = [0, 0, 1]\nangular_accelerations")),
            "required.accelerations.rotation.axis");  // a duplicate key: not valid TOML, named by its line
  EXPECT_EQ(field_of(replaced(good, "bases = [", "base_x = [0.0]\nbase_y = [0.0]\nbazes = [")), "search.bazes");
  EXPECT_EQ(field_of(replaced(good, "bases = [", "palms = [[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 2]]]\nbases = [")),
            "search.palms");  // palms and bases: exactly one
  const size_t b = good.find("bases = ["), e = good.find('\n', b);
  const std::string palms = good.substr(0, b) + "palms = [[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]]" + good.substr(e);
  EXPECT_EQ(field_of(palms), "(accepted)");
  EXPECT_EQ(field_of(replaced(palms, "[0, 1, 0, 0]", "[0, 2, 0, 0]")), "search.palms[0]");
  EXPECT_EQ(field_of(replaced(palms, "[0, 0, 0, 1]]]", "[0, 0, 0, 1]]]\nbase_y = [0]")), "search.base_y");
  EXPECT_EQ(field_of(replaced(good, "bases = [", "orientations = [[[1, 0, 0], [0, 1, 0], [0, 0, 2]]]\nbases = [")),
            "search.orientations[0]");
  const std::string refs = good.substr(good.find("[required.wrenches]"));
  const std::string cap = replaced(good, refs.substr(0, refs.find("[search]")),
                                   "[required.wrenches.gravity_cap]\ncount = 5\ncap_angle = 4\n");
  EXPECT_EQ(field_of(cap), "required.wrenches.gravity_cap.cap_angle");
  EXPECT_EQ(field_of(replaced(cap, "count = 5", "count = 0")), "required.wrenches.gravity_cap.count");
  EXPECT_EQ(field_of(replaced(good, "{ point = [-0.025", "{ point = [-0.026")), "object.candidates[0].point");
  // Planar files refuse the spatial keys.
  EXPECT_EQ(field_of(replaced(good, "space = \"spatial\"", "space = \"planar\"")), "hand.fingers[1].links[1].axis");
}

}  // namespace
