// graspopt internals: the exhaustive method: Subproblem 1 of every feasible
// candidate (the reference the branch and bound is checked against).
#pragma once

#include "search_context.hpp"

namespace graspopt {
namespace detail {

MethodResult solve_exhaustive(SearchContext& context);

}  // namespace detail
}  // namespace graspopt
