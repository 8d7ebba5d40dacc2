// graspopt internals: the spatial kind of step 1 (spatial_step1.cpp).
#pragma once

#include "graspopt/step1.hpp"

#include <memory>

namespace graspopt {
namespace detail {

/// How the spatial step 1 sees its object: Automatic takes a convex surface
/// as half-spaces (convex_solid.hpp) and any other as a MeshSolid; Mesh
/// takes every surface as a MeshSolid (the tests compare the two on convex objects).
enum class SpatialObjectPath { Automatic, Mesh };

/// Step 1 of a spatial scenario (docs/decisions.md, "Spatial step 1"):
/// segment links against the solid object (convex or not) in exact 3-D
/// geometry, general inverse kinematics of a contact point fixed in the tip
/// link (the closed form for planar two-link fingers). Throws FieldError
/// (std::invalid_argument) for an object or finger it cannot take.
std::unique_ptr<const Step1> make_spatial_step1(const Scenario& scenario,
                                                SpatialObjectPath path = SpatialObjectPath::Automatic);

}  // namespace detail
}  // namespace graspopt
