// graspopt: the search space's candidates in their fixed order (it fixes
// candidate indices and so the ties between equal values: docs/decisions.md,
// "Orders").
#pragma once

#include "graspopt/scenario.hpp"

#include <vector>

namespace graspopt {

/// \brief Every candidate in the search space, in its fixed order: bases in
/// order, then finger 1's point, finger 2's point, … (all distinct).
/// Counts P!/(P−N)! per base for P candidate points and N fingers.
/// \throws FieldError ("search") when the count does not fit in 63 bits.
long count_candidates(const Scenario& scenario);
/// The points of the `k`-th point tuple (0 ≤ k < P!/(P−N)!) in that order.
std::vector<int> point_tuple(int points, int fingers, long k);
/// The same, written to out[0 … fingers − 1] without allocating.
void point_tuple(int points, int fingers, long k, int* out);

}  // namespace graspopt
