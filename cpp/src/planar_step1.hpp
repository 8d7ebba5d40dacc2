// graspopt internals: the planar kind of step 1 (planar_step1.cpp).
#pragma once

#include "graspopt/step1.hpp"

#include <memory>

namespace graspopt {
namespace detail {

/// \brief Step 1 of a planar scenario: exact 2-D geometry, closed-form
/// inverse kinematics of two-link fingers. A convex object takes the convex
/// rules; `general_rules` makes a convex one take those of any simple
/// polygon (which must agree: the tests compare them). Throws
/// std::invalid_argument for a finger it cannot take.
std::unique_ptr<const Step1> make_planar_step1(const Scenario& scenario, bool general_rules = false);

}  // namespace detail
}  // namespace graspopt
