// graspopt: the small builders of scenarios in code, one source each: the
// scenario file reader (scenario_file.hpp), the Python package (graspopt.paper)
// and the C++ tests all build with these, so a generated number is the same
// double whichever way a scenario is made. docs/scenario-format.md says what
// each generates and in which order.
#pragma once

#include "graspopt/object.hpp"
#include "graspopt/scenario.hpp"
#include "graspopt/types.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace graspopt {

/// Generated coordinates (ranges, candidate points) are rounded to this many decimals.
inline constexpr int kRoundDecimals = 12;
/// A range may generate at most this many values.
inline constexpr long kMaxRangeValues = 10'000'000;

/// \brief Python's `round(x, decimals)`: x's exact binary value correctly
/// rounded (half to even) to `decimals` places, read back as the nearest
/// double; so 0.005 steps land on the doubles of the decimals a user types.
double round_decimals(double x, int decimals = kRoundDecimals);

/// \brief The shortest decimal that reads back to x, written as Python's
/// `repr(float)` does ("0.05", "1e-09", "-inf"): how messages show numbers.
std::string shortest_repr(double x);

/// \brief min, min + step, …, max (max included), each rounded to 12 decimals.
/// \throws FieldError with field "step" (step not positive, or (max − min)
/// not a whole number of steps to 1e-9), "max" (max < min) or "" (more than
/// kMaxRangeValues values).
std::vector<double> range_values(double min, double max, double step);

/// \brief Candidate points on a `width` × `height` rectangle centred on Σ_O:
/// `vertical` points per vertical side (left bottom to top, then right), then
/// `horizontal` per horizontal side (bottom left to right, then top), each at
/// the midpoint of equal parts, inward normals, coordinates rounded to 12 decimals.
std::vector<CandidatePoint> side_candidates(double width, double height, int vertical, int horizontal);

/// \brief `per_edge` points on every edge i (vertex i to i + 1) of a polygon at
/// the midpoints of equal parts, edges in vertex order, inward (left) normals.
std::vector<CandidatePoint> per_edge_candidates(const std::vector<Eigen::Vector3d>& vertices, int per_edge);

/// \brief The inertia tensor of a uniform lamina of `mass` about Σ_O's origin
/// (counter-clockwise polygon).
Eigen::Matrix3d polygon_inertia(const std::vector<Eigen::Vector3d>& vertices, double mass);

/// \brief The object rotated about the fixed point `about` by each angle.
std::vector<Pose> rotation_workspace(const Eigen::Vector3d& about, const std::vector<double>& angles);

/// \brief The object translated by (Δx, Δy) at orientation `theta` for every
/// pair, Δx outer, Δy inner (pose index ix · ys.size() + iy).
std::vector<Pose> translation_workspace(const std::vector<double>& xs, const std::vector<double>& ys, double theta = 0.0);

/// \brief RAS vertices of rotations about the fixed point `about`: at a pose
/// with origin o, (−α (o_y − p_y), α (o_x − p_x), α) for each α, in order.
std::vector<std::vector<Eigen::VectorXd>> rotation_accelerations(const std::vector<Pose>& poses,
                                                                 const Eigen::Vector3d& about,
                                                                 const std::vector<double>& alphas);

/// \brief The gravity a REFS vertex counteracts by default: −w / m (planar part).
Eigen::Vector3d counteracted_gravity(const Eigen::VectorXd& wrench, double mass);

/// \brief `count` ≥ 2 REFS vertices on the upward half circle of `radius`:
/// w_i = (r cos(iπ/(n−1)), r sin(iπ/(n−1)), 0), each with `gravity` or, by
/// default, counteracted_gravity(w_i, mass).
std::vector<WrenchVertex> half_circle_wrenches(double radius, int count, double mass,
                                               const std::optional<Eigen::Vector3d>& gravity = std::nullopt);

/// \brief The REFS a hand accelerated by its arm must hold: every vertex ξ (per pose) with every palm
/// acceleration a_h (hand frame, m/s²; zero angular velocity and acceleration). In the palm's frame the
/// arm's acceleration is a fictitious gravity −a_h on the object and on every finger link alike, so the
/// vertex (w, g̃) becomes (w + m (a_h, 0), g̃ − a_h): a palm accelerating upwards at a is gravity g + a.
/// Order: ξ outer, h inner (vertex ξ |H| + h). An empty `accelerations` leaves the REFS as it is.
/// \param[in] wrench_dim the wrenches' size (3 planar, 6 spatial): the force's part is the first 2 or 3.
std::vector<std::vector<WrenchVertex>> with_palm_accelerations(const std::vector<std::vector<WrenchVertex>>& wrenches,
                                                               const std::vector<Eigen::Vector3d>& accelerations,
                                                               double mass, int wrench_dim);

/// \brief A base carrying `fingers` ≥ 2 first joints `spacing` apart: mount i at
/// x = (i − (N−1)/2) · spacing, y = 0, and the base segment between the outermost.
struct SpacedBase {
  std::vector<Pose> mounts;
  std::pair<Eigen::Vector3d, Eigen::Vector3d> segment;
};
SpacedBase spaced_base(int fingers, double spacing);

}  // namespace graspopt
