// graspopt internals: the planar kind of step 1 (planar_step1.cpp).
#pragma once

#include "graspopt/step1.hpp"

#include <memory>

namespace graspopt {
namespace detail {

// make_planar_step1 is declared in graspopt/step1.hpp, where the tests reach it.

}  // namespace detail
}  // namespace graspopt
