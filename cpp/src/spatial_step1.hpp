// graspopt internals: the spatial kind of step 1 (spatial_step1.cpp).
#pragma once

#include "graspopt/step1.hpp"

#include <memory>

namespace graspopt {
namespace detail {

/// Step 1 of a spatial scenario (docs/decisions.md, "Spatial step 1"):
/// segment links against a convex solid object in exact 3-D geometry,
/// general inverse kinematics of a contact point fixed in the tip link (the
/// closed form for planar two-link fingers). Throws FieldError
/// (std::invalid_argument) for an object or finger it cannot take.
std::unique_ptr<const Step1> make_spatial_step1(const Scenario& scenario);

}  // namespace detail
}  // namespace graspopt
