// Scenario files read by the core: the paper's two files give the numbers
// worked out by hand here (exact decimals as exact integer ratios, which IEEE
// division rounds to the nearest double), and bad input gives a ScenarioError
// naming the file, the field and what was expected, never a hang or a crash.
#include <graspopt/generators.hpp>
#include <graspopt/scenario_file.hpp>

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace {

const std::string kExamples = GRASPOPT_EXAMPLES_DIR;
using graspopt::kPi;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

/// The message of the ScenarioError that parsing `text` raises ("" if none).
std::string error_of(const std::string& text) {
  try {
    graspopt::parse_scenario(text, "t.toml");
  } catch (const graspopt::ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::string load_error(const std::string& path) {
  try {
    graspopt::load_scenario(path);
  } catch (const graspopt::ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(PaperFiles, CaseOneHasTheHandDerivedNumbers) {
  const graspopt::LoadedScenario l = graspopt::load_scenario(kExamples + "/paper-case1.toml");
  const graspopt::Scenario& s = l.scenario;
  EXPECT_EQ(s.name, "paper-case1");
  ASSERT_EQ(s.hand.fingers.size(), 2u);
  EXPECT_EQ(s.hand.fingers[0].mount().translation().x(), -0.015);
  EXPECT_EQ(s.hand.fingers[1].mount().translation().x(), 0.015);
  EXPECT_EQ(s.hand.fingers[0].links()[0].lower, kPi / 2);
  EXPECT_EQ(s.hand.fingers[0].links()[1].lower, -kPi);
  EXPECT_EQ(s.hand.fingers[0].links()[0].inertia(2, 2), 0.025 * 0.05 * 0.05 / 12.0);
  EXPECT_EQ(s.object.mass, 4.0 / 9.8);
  EXPECT_DOUBLE_EQ(s.object.inertia(2, 2), 4.0 / 9.8 * (0.05 * 0.05 + 0.1 * 0.1) / 12);
  ASSERT_EQ(s.object.candidates.size(), 40u);
  for (int k = 0; k < 20; ++k) {
    const double y = (50.0 * k - 475.0) / 10000.0;  // -0.0475 + 0.005 k, the nearest double
    EXPECT_EQ(s.object.candidates[k].point, Eigen::Vector3d(-0.025, y, 0.0)) << k;
    EXPECT_EQ(s.object.candidates[20 + k].point, Eigen::Vector3d(0.025, y, 0.0)) << k;
    EXPECT_EQ(s.object.candidates[k].normal, Eigen::Vector3d(1.0, 0.0, 0.0));
    EXPECT_EQ(s.object.candidates[20 + k].normal, Eigen::Vector3d(-1.0, 0.0, 0.0));
  }
  ASSERT_EQ(s.poses.size(), 5u);
  EXPECT_TRUE(s.poses[2].isApprox(graspopt::Pose::Identity(), 0.0));
  const Eigen::Vector2d p(-0.005, -0.065);
  const double c = std::cos(0.2), sn = std::sin(0.2);
  EXPECT_NEAR(s.poses[4].translation().x(), p.x() - (c * p.x() - sn * p.y()), 1e-17);
  EXPECT_NEAR(s.poses[4].translation().y(), p.y() - (sn * p.x() + c * p.y()), 1e-17);
  ASSERT_EQ(s.sets.accelerations[2].size(), 2u);
  EXPECT_NEAR((s.sets.accelerations[2][0] - Eigen::Vector3d(-0.0325, 0.0025, 0.5)).norm(), 0.0, 1e-17);
  EXPECT_EQ(s.sets.accelerations[3][1], -s.sets.accelerations[3][0]);
  ASSERT_EQ(s.sets.wrenches[0].size(), 33u);
  EXPECT_EQ(s.sets.wrenches[4][0].wrench, Eigen::Vector3d(4.0, 0.0, 0.0));
  EXPECT_EQ(s.sets.wrenches[4][16].wrench.y(), 4.0);
  EXPECT_NEAR(s.sets.wrenches[4][0].gravity.x(), -9.8, 1e-14);
  ASSERT_EQ(s.search.bases.size(), 441u);
  EXPECT_EQ(s.search.grid_nx, 21);
  for (int ix = 0; ix < 21; ++ix)
    for (int iy = 0; iy < 21; ++iy)
      EXPECT_EQ(s.search.bases[ix * 21 + iy], Eigen::Vector3d((5.0 * ix - 50) / 1000, (5.0 * iy - 155) / 1000, 0.0));
  EXPECT_EQ(s.search.enveloping_tolerance, 0.001);
  ASSERT_TRUE(s.reference.has_value());
  EXPECT_EQ(s.reference->points, (std::vector<int>{10, 30}));
  EXPECT_EQ(l.solver.threads, 0);
  EXPECT_EQ(l.solver.epsilon, 1e-9);
  ASSERT_TRUE(l.pivot.has_value());
  EXPECT_EQ(*l.pivot, Eigen::Vector3d(-0.005, -0.065, 0.0));
  EXPECT_FALSE(l.translation_grid);
}

TEST(PaperFiles, CaseTwoIsATranslationGrid) {
  const graspopt::LoadedScenario l = graspopt::load_scenario(kExamples + "/paper-case2.toml");
  const graspopt::Scenario& s = l.scenario;
  EXPECT_EQ(s.name, "paper-case2");
  ASSERT_EQ(s.poses.size(), 25u);
  for (int ix = 0; ix < 5; ++ix)
    for (int iy = 0; iy < 5; ++iy) {
      const Eigen::Vector3d t = s.poses[ix * 5 + iy].translation();  // Δx outer, Δy inner
      EXPECT_EQ(t, Eigen::Vector3d((5.0 * ix - 10) / 1000, (5.0 * iy - 10) / 1000, 0.0));
    }
  ASSERT_EQ(s.sets.accelerations[7].size(), 4u);
  EXPECT_EQ(s.sets.accelerations[7][1], Eigen::Vector3d(-0.5, -0.5, 0.0));
  EXPECT_TRUE(l.translation_grid);
  EXPECT_FALSE(l.pivot.has_value());
}

TEST(Generators, RangesLandOnTheTypedDecimals) {
  const std::vector<double> y = graspopt::range_values(-0.155, -0.055, 0.005);
  ASSERT_EQ(y.size(), 21u);
  for (int i = 0; i < 21; ++i) EXPECT_EQ(y[i], (5.0 * i - 155) / 1000) << i;
  EXPECT_EQ(graspopt::round_decimals(-0.155 + 8 * 0.005), -0.115);
  EXPECT_NE(-0.155 + 8 * 0.005, -0.115);  // the reason for rounding
  try {
    graspopt::range_values(0.0, 0.01, 0.003);
    ADD_FAILURE() << "no error";
  } catch (const graspopt::FieldError& e) {
    EXPECT_EQ(e.field(), "step");
    EXPECT_EQ(e.detail(), "expected (max - min) to be a whole number of steps, got (0.01 - 0.0) / 0.003");
  }
}

TEST(Generators, RoundingAgreesWithPrintfOnRandomNumbers) {
  // glibc's printf is correctly rounded from the exact binary value, as
  // Python's round(); to_chars is the other implementation under test.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const double x = u(rng) * std::pow(10.0, static_cast<int>(rng() % 10) - 4);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.12f", x);
    EXPECT_EQ(graspopt::round_decimals(x), std::strtod(buf, nullptr)) << buf;
  }
}

TEST(Generators, NumbersAreWrittenAsPythonsRepr) {
  EXPECT_EQ(graspopt::shortest_repr(0.1), "0.1");
  EXPECT_EQ(graspopt::shortest_repr(-0.025), "-0.025");
  EXPECT_EQ(graspopt::shortest_repr(1e-9), "1e-09");
  EXPECT_EQ(graspopt::shortest_repr(1.5e-5), "1.5e-05");
  EXPECT_EQ(graspopt::shortest_repr(0.0001), "0.0001");
  EXPECT_EQ(graspopt::shortest_repr(123.0), "123.0");
  EXPECT_EQ(graspopt::shortest_repr(1e15), "1000000000000000.0");
  EXPECT_EQ(graspopt::shortest_repr(1e16), "1e+16");
  EXPECT_EQ(graspopt::shortest_repr(0.0), "0.0");
  EXPECT_EQ(graspopt::shortest_repr(-INFINITY), "-inf");
}

TEST(Expressions, PythonsArithmeticOverPi) {
  EXPECT_EQ(*graspopt::eval_expression("pi/2"), kPi / 2);
  EXPECT_EQ(*graspopt::eval_expression("-3*pi/4"), -3 * kPi / 4);
  EXPECT_EQ(*graspopt::eval_expression(" 0.5*pi "), 0.5 * kPi);
  EXPECT_EQ(*graspopt::eval_expression("2*-3"), -6.0);
  EXPECT_EQ(*graspopt::eval_expression("(1 + 2) * (3 - 4) / 2"), -1.5);
  EXPECT_EQ(*graspopt::eval_expression("1e-3 + .5"), 0.501);
  EXPECT_EQ(*graspopt::eval_expression("00"), 0.0);
  for (const char* bad : {"", "half pi", "2pi", "2**3", "6//2", "1/0", "05", "pi pi", "(1", "1)", "1e", "e", "pie", "1..2"})
    EXPECT_FALSE(graspopt::eval_expression(bad).has_value()) << bad;
  const std::string deep = std::string(100000, '(') + "1" + std::string(100000, ')');
  EXPECT_FALSE(graspopt::eval_expression(deep).has_value());
  EXPECT_FALSE(graspopt::eval_expression(std::string(100000, '-') + "1").has_value());
}

TEST(Errors, NameTheFileTheFieldAndWhatWasExpected) {
  const std::string good = read(kExamples + "/paper-case1.toml");
  EXPECT_EQ(error_of(replaced(good, "mass = 0.025", "mass = -0.025")),
            "t.toml: hand.fingers[0].links[0].mass: expected a positive number, got -0.025");
  // an unknown field comes first, before the missing field it stands for, with the near name
  EXPECT_EQ(error_of(replaced(good, "friction = 0.5", "frction = 0.5")),
            "t.toml: object.frction: unknown field; did you mean 'friction'?");
  EXPECT_EQ(error_of(replaced(good, "friction = 0.5", "friction = 0.5\ncolour = \"red\"")),
            "t.toml: object.colour: unknown field (expected one of: candidates, friction, g, height, inertia, mass, shape, "
            "vertices, weight, width)");
  EXPECT_EQ(error_of(replaced(good, "friction = 0.5", "")), "t.toml: object.friction: missing field (expected a number)");
  EXPECT_EQ(error_of(replaced(good, "lower = \"pi/2\"", "lower = \"half pi\"")),
            "t.toml: hand.fingers[0].links[0].lower: expected a number (or an expression over pi such as \"pi/2\"), got the "
            "string 'half pi'");
  EXPECT_EQ(error_of(replaced(good, "lower = \"pi/2\"", "lower = \"" + std::string(5000, '(') + "1" + std::string(5000, ')') + "\""))
                .rfind("t.toml: hand.fingers[0].links[0].lower: expected a number", 0),
            0u);
  EXPECT_EQ(error_of(replaced(good, "threads = 0", "threads = 2147483648")),
            "t.toml: solver.threads: expected an integer <= 2147483647, got 2147483648");
  EXPECT_EQ(error_of(replaced(good, "count = 33", "count = 3.5")),
            "t.toml: required.wrenches.half_circle.count: expected an integer, got the number 3.5");
  EXPECT_EQ(error_of(replaced(good, "friction = 0.5", "friction = true")),
            "t.toml: object.friction: expected a non-negative number, got the boolean true");
  EXPECT_EQ(error_of(replaced(good, "points = [10, 30]", "points = [10, 40]")),
            "t.toml: reference.points[1]: expected a candidate point index below 40, got 40");
  EXPECT_EQ(error_of(replaced(good, "base_x = { min = -0.05, max = 0.05, step = 0.005 }",
                              "base_x = { min = 0.0, max = 0.01, step = 0.003 }")),
            "t.toml: search.base_x.step: expected (max - min) to be a whole number of steps, got (0.01 - 0.0) / 0.003");
  // the core's own check (validate), as a field of the file
  EXPECT_EQ(error_of(replaced(replaced(good, "points = [10, 30]", "points = [0, 1]"), "candidates = { vertical_sides = 20 }",
                              "candidates = [{ point = [-0.02, 0.0], normal = [1.0, 0.0] }, { point = [0.025, 0.0], normal = [-1.0, 0.0] }]")),
            "t.toml: object.candidates[0].point: must lie on a side of the object's polygon");
  const std::string syntax = error_of(good + "\n[hand\n");
  EXPECT_EQ(syntax.rfind("t.toml: not valid TOML: ", 0), 0u) << syntax;
  EXPECT_NE(syntax.find("(at line "), std::string::npos) << syntax;
  try {
    graspopt::parse_scenario(replaced(good, "mass = 0.025", "mass = 0"), "t.toml");
    ADD_FAILURE() << "no error";
  } catch (const graspopt::ScenarioError& e) {
    EXPECT_EQ(e.source(), "t.toml");
    EXPECT_EQ(e.field(), "hand.fingers[0].links[0].mass");
    EXPECT_EQ(e.detail(), "expected a positive number, got 0.0");
  }
}

TEST(Errors, ValidateThrowsTheFieldAsData) {
  graspopt::Scenario s = graspopt::load_scenario(kExamples + "/paper-case1.toml").scenario;
  s.poses.clear();
  try {
    graspopt::validate(s);
    ADD_FAILURE() << "no error";
  } catch (const graspopt::FieldError& e) {
    EXPECT_EQ(e.field(), "poses");
    EXPECT_EQ(e.detail(), "the workspace needs at least one pose");
    EXPECT_STREQ(e.what(), "poses: the workspace needs at least one pose");  // the message as before
  }
}

TEST(Errors, FilesThatAreNotScenarioFiles) {
  char dir_template[] = "/tmp/graspopt-test-XXXXXX";
  const std::string dir = mkdtemp(dir_template);
  EXPECT_EQ(load_error(dir + "/nope.toml"), dir + "/nope.toml: no such file");
  EXPECT_EQ(load_error(dir), dir + ": is a directory, expected a TOML file");
  EXPECT_EQ(load_error("/dev/zero"), "/dev/zero: is not a regular file, expected a TOML file");
  const std::string fifo = dir + "/fifo.toml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(load_error(fifo), fifo + ": is not a regular file, expected a TOML file");  // no writer: must not wait
  const std::string latin1 = dir + "/latin1.toml";
  std::ofstream(latin1) << "name = \"caf\xe9\"\n";
  EXPECT_EQ(load_error(latin1), latin1 + ": not UTF-8 text (invalid continuation byte at byte 11)");
  const std::string named = dir + "/my-case.toml";
  std::ofstream(named) << replaced(read(kExamples + "/paper-case1.toml"), "name = \"paper-case1\"\n", "");
  EXPECT_EQ(graspopt::load_scenario(named).scenario.name, "my-case");
  for (const std::string& f : {fifo, latin1, named}) std::remove(f.c_str());
  rmdir(dir.c_str());
}

}  // namespace
