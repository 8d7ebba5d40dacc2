// graspopt: the whole public C++ interface in one include.
//   #include <graspopt/graspopt.hpp>
// The data path, one header a step: finger.hpp (KDL chains: kinematics, point
// Jacobians, M_r, g_r), inverse_kinematics.hpp, object.hpp, contact.hpp (G, J,
// cones), lp.hpp (our dense simplex), subproblem2.hpp (the vertex LP),
// scenario.hpp (with scenario_file.hpp: the TOML reader; generators.hpp:
// builders of scenarios in code; errors.hpp), step1.hpp and candidates.hpp (step 1 and the candidate
// order), subproblem1.hpp, search.hpp (branch and bound, evaluate), and
// parallel.hpp (a team of threads a planner may keep for many evaluations).
#pragma once

#include "graspopt/candidates.hpp"
#include "graspopt/collision.hpp"
#include "graspopt/contact.hpp"
#include "graspopt/diagnose.hpp"
#include "graspopt/errors.hpp"
#include "graspopt/finger.hpp"
#include "graspopt/general_ik.hpp"
#include "graspopt/generators.hpp"
#include "graspopt/geometry.hpp"
#include "graspopt/grasp_quality.hpp"
#include "graspopt/hand_model.hpp"
#include "graspopt/inverse_kinematics.hpp"
#include "graspopt/lp.hpp"
#include "graspopt/mesh.hpp"
#include "graspopt/object.hpp"
#include "graspopt/parallel.hpp"
#include "graspopt/refine.hpp"
#include "graspopt/scenario.hpp"
#include "graspopt/scenario_file.hpp"
#include "graspopt/search.hpp"
#include "graspopt/solid.hpp"
#include "graspopt/spatial_generators.hpp"
#include "graspopt/step1.hpp"
#include "graspopt/subproblem1.hpp"
#include "graspopt/subproblem2.hpp"
#include "graspopt/types.hpp"
#include "graspopt/urdf_hand.hpp"
