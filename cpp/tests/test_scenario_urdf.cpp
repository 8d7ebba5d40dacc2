// Scenario files with a URDF hand ([hand] urdf, palm, [[hand.fingers]] tip):
// the planar test hand loads (relative to the file's directory), and each
// wrong field is a ScenarioError naming that field.
#include <graspopt/hand_model.hpp>
#include <graspopt/scenario_file.hpp>
#include <graspopt/search.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
const std::string kExamples = GRASPOPT_EXAMPLES_DIR;
const std::string kData = GRASPOPT_TEST_DATA_DIR;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// paper-case1.toml with its hand replaced by `hand` (TOML text).
std::string with_hand(const std::string& hand) {
  std::string text = read(kExamples + "/paper-case1.toml");
  const size_t start = text.find("[hand.base]"), end = text.find("# A 0.05 x 0.10");
  return text.replace(start, end - start, hand);
}

std::string urdf_hand(const std::string& urdf, const std::string& extra = "", const std::string& tip2 = "r_tip") {
  return "[hand]\nurdf = \"" + urdf + "\"\npalm = \"palm\"\n" + extra + "\n[[hand.fingers]]\ntip = \"l_tip\"\n" +
         "[[hand.fingers]]\ntip = \"" + tip2 + "\"\n\n";
}

// The field of the ScenarioError that parsing `text` raises ("" if none).
std::string field_of(const std::string& text, std::string* message = nullptr) {
  try {
    graspopt::parse_scenario(text, "test.toml", "scenario", kData);
  } catch (const graspopt::ScenarioError& e) {
    if (message) *message = e.what();
    return e.field();
  }
  return "";
}

}  // namespace

TEST(ScenarioUrdf, PlanarUrdfHandLoadsRelativeToTheFile) {
  const fs::path dir = fs::temp_directory_path() / ("graspopt_scenario_urdf_" + std::to_string(::getpid()));
  fs::create_directories(dir / "hands");
  fs::copy_file(kData + "/planar_two_finger_hand.urdf", dir / "hands" / "two.urdf", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "case.toml") << with_hand(urdf_hand("hands/two.urdf"));
  const graspopt::LoadedScenario s = graspopt::load_scenario((dir / "case.toml").string());
  ASSERT_EQ(s.scenario.hand.fingers.size(), 2u);
  ASSERT_TRUE(s.scenario.hand.urdf);
  EXPECT_EQ(s.scenario.hand.fingers[0].name(), "l_tip");
  EXPECT_EQ(s.scenario.hand.fingers[1].joints(), 2);
  EXPECT_TRUE(s.scenario.hand.fingers[1].planar());
  // The mounts are the URDF's joint origins: (∓0.03, 0, 0) in the palm frame.
  EXPECT_NEAR(s.scenario.hand.fingers[0].mount().translation().x(), -0.03, 1e-15);
  EXPECT_NEAR(s.scenario.hand.fingers[1].lower_limits()[0], -0.1, 1e-15);
  EXPECT_EQ(s.scenario.hand.urdf->palm(), "palm");
  fs::remove_all(dir);
}

TEST(ScenarioUrdf, PlanarSearchRunsAUrdfHand) {
  const std::string text = with_hand(urdf_hand("planar_two_finger_hand.urdf"));
  const graspopt::LoadedScenario s = graspopt::parse_scenario(text, "urdf-case.toml", "urdf-case", kData);
  graspopt::SearchOptions options;
  options.threads = 1;
  const graspopt::SearchResult r = graspopt::solve(s.scenario, options);
  ASSERT_EQ(r.status, graspopt::SearchStatus::Optimal) << r.reason << [&] {
    std::string why = " (candidates " + std::to_string(r.stats.candidates) + ", feasible " + std::to_string(r.stats.feasible);
    for (const auto& [reason, n] : r.stats.rejected) why += ", " + reason + " " + std::to_string(n);
    return why + ", LP-infeasible " + std::to_string(r.stats.lp_infeasible) + ")";
  }();
  EXPECT_GT(r.rho, 0.0);
  // The same hand written as links (the URDF's lengths, masses, centres of
  // mass, inertias, limits and mounts): the same optimum and rho.
  auto finger = [](const std::string& name, double x, double lo1, double hi1) {
    return "[[hand.fingers]]\nname = \"" + name + "\"\nmount = [" + std::to_string(x) + ", 0.0, 0.0]\n" +
           "[[hand.fingers.links]]\nlength = 0.04\nmass = 0.02\ncom = [0.02, 0.0]\n"
           "inertia = [[1e-7, 0, 0], [0, 2.7e-6, 0], [0, 0, 2.7e-6]]\nlower = " + std::to_string(lo1) +
           "\nupper = " + std::to_string(hi1) + "\n" +
           "[[hand.fingers.links]]\nlength = 0.03\nmass = 0.015\ncom = [0.015, 0.0]\n"
           "inertia = [[1e-7, 0, 0], [0, 1.1e-6, 0], [0, 0, 1.1e-6]]\nlower = -2.0\nupper = 2.0\n";
  };
  const graspopt::LoadedScenario links =
      graspopt::parse_scenario(with_hand(finger("l", -0.03, -3.2, 3.2) + finger("r", 0.03, -0.1, 6.3) + "\n"));
  const graspopt::SearchResult same = graspopt::solve(links.scenario, options);
  ASSERT_EQ(same.status, graspopt::SearchStatus::Optimal);
  EXPECT_EQ(same.optimum_index, r.optimum_index);
  EXPECT_NEAR(same.rho, r.rho, 1e-9 * r.rho);
}

TEST(ScenarioUrdf, EachWrongFieldIsNamed) {
  std::string message;
  EXPECT_EQ(field_of(with_hand(urdf_hand("no_such.urdf")), &message), "hand.urdf");
  EXPECT_NE(message.find("no_such.urdf"), std::string::npos) << message;
  EXPECT_EQ(field_of(with_hand(urdf_hand("planar_two_finger_hand.urdf", "", "no_link")), &message), "hand.fingers[1].tip");
  EXPECT_NE(message.find("no_link"), std::string::npos) << message;
  std::string bad_palm = urdf_hand("planar_two_finger_hand.urdf");
  bad_palm.replace(bad_palm.find("palm = \"palm\""), 13, "palm = \"hand\"");
  EXPECT_EQ(field_of(with_hand(bad_palm)), "hand.palm");
  // Both hand kinds at once.
  EXPECT_EQ(field_of(with_hand(urdf_hand("planar_two_finger_hand.urdf") + "[[hand.fingers.links]]\nlength = 0.05\n"
                               "mass = 0.025\ninertia = \"rod\"\nlower = 0\nupper = 1\n")),
            "hand.fingers[1].links");
  EXPECT_EQ(field_of(with_hand(urdf_hand("planar_two_finger_hand.urdf", "[hand.base]\nspacing = 0.03\n"))), "hand.base");
  // URDF keys in a hand of links.
  std::string links_hand = read(kExamples + "/paper-case1.toml");
  links_hand.replace(links_hand.find("name = \"finger 2\""), 17, "tip = \"r_tip\"");
  EXPECT_EQ(field_of(links_hand), "hand.fingers[1].tip");
  // What the planar search cannot take: a contact off the tip link's origin, a rest posture, a spatial finger.
  std::string contact = urdf_hand("planar_two_finger_hand.urdf");
  contact += "contact = { centre = [0.0, 0.0, 0.0], radius = 0.005 }\n";
  EXPECT_EQ(field_of(with_hand(contact), &message), "hand.fingers[1].contact");
  std::string rest = urdf_hand("planar_two_finger_hand.urdf") + "rest = [0.1, 0.2]\n";
  EXPECT_EQ(field_of(with_hand(rest)), "hand.fingers[1].rest");
  std::string rest_size = urdf_hand("planar_two_finger_hand.urdf") + "rest = [0.1]\n";
  EXPECT_EQ(field_of(with_hand(rest_size), &message), "hand.fingers[1].rest");
  EXPECT_NE(message.find("expected 2 angles"), std::string::npos) << message;
  std::string spatial = "[hand]\nurdf = \"three_finger_hand.urdf\"\npalm = \"palm\"\n[[hand.fingers]]\ntip = \"a_tip\"\n"
                        "[[hand.fingers]]\ntip = \"b3_link\"\n\n";
  EXPECT_EQ(field_of(with_hand(spatial), &message), "hand.fingers[0].tip");
  EXPECT_NE(message.find("spatial"), std::string::npos) << message;
  EXPECT_EQ(field_of(with_hand(urdf_hand("planar_two_finger_hand.urdf"))), "");
}
