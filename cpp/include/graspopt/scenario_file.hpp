// graspopt: scenario files (`graspopt-scenario/1`, TOML): the one reader of
// the format, for C++ and (through the bindings) Python. docs/scenario-format.md
// describes every field; every problem is a ScenarioError naming the file, the
// field as a dotted path and what was expected. Including this header needs
// toml++ 3's headers (Debian: libtomlplusplus-dev), used header-only.
#pragma once

#include "graspopt/errors.hpp"
#include "graspopt/scenario.hpp"

#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace graspopt {

inline constexpr const char* kScenarioFormat = "graspopt-scenario/1";
/// Files larger than this are refused before parsing (docs/decisions.md, "Scenario reader in the core").
inline constexpr std::size_t kMaxScenarioFileBytes = std::size_t{64} << 20;
/// Deepest nesting of parentheses and signs in a number written as an expression.
inline constexpr int kMaxExpressionDepth = 200;
/// Deepest nesting of tables and lists in a description dict (graspopt.build): the bindings
/// convert it level by level, so deeper ones (and a dict that holds itself) are refused first.
/// A scenario nests about five (the point hand.base_segments[0][1] is in the fifth); the bound is kMaxExpressionDepth's.
inline constexpr int kMaxDescriptionDepth = kMaxExpressionDepth;

/// \brief The file's `[solver]` table (defaults when absent). The cone options
/// go into Scenario::cones.
struct SolverOptions {
  int threads = 0;
  double epsilon = 1e-9;
  bool exhaustive = false;
  long subsample = 0;
  std::uint64_t seed = 0;
};

/// \brief A scenario with what the file says beyond it.
struct LoadedScenario {
  Scenario scenario;
  SolverOptions solver;
  std::optional<Eigen::Vector3d> pivot;  ///< the workspace's centre of rotation, when generated so (drawing hint)
  bool translation_grid = false;         ///< the workspace is a translation grid (drawing hint)
  /// Where the object frame Σ_O (every output's frame) has its origin in the
  /// frame the file gives the object in: a solid is moved to its centre of
  /// mass (zero for a polygon, a box and a cylinder).
  Eigen::Vector3d object_offset = Eigen::Vector3d::Zero();
  std::string source;                    ///< the file name (or the name given) used in messages
  toml::table description;               ///< the file's TOML table, as read
};

/// \brief Read, check and build a scenario file. `default_name` of the scenario
/// is the file name without its extension.
/// \throws ScenarioError for a missing, unreadable, non-regular, over-large or
/// non-UTF-8 file, invalid TOML, or any field that breaks the format.
LoadedScenario load_scenario(const std::string& path);

/// \brief The same for TOML text; `source` names it in messages. Relative file
/// names in it (`hand.urdf`) start at `base_dir` (empty: the current directory);
/// load_scenario passes the file's directory.
LoadedScenario parse_scenario(std::string_view text, const std::string& source = "<string>",
                              const std::string& default_name = "scenario", const std::string& base_dir = "");

/// \brief The same for an already parsed TOML table (what the Python bindings
/// build from a description dict). Keys are taken in their source order.
LoadedScenario build_scenario(const toml::table& description, const std::string& source = "<description>",
                              const std::string& default_name = "scenario", const std::string& base_dir = "");

/// \brief A number written as arithmetic over pi ("pi/2", "-3*pi/4", "0.5"):
/// numbers, `pi`, + - * / and parentheses, Python's precedence and float
/// arithmetic. std::nullopt for anything else (division by zero, nesting
/// deeper than kMaxExpressionDepth).
std::optional<double> eval_expression(std::string_view text);

}  // namespace graspopt
