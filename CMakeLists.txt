cmake_minimum_required(VERSION 3.20)
project(graspopt VERSION 0.1.0 DESCRIPTION "Optimal grasps under required acceleration and equilibrium-force sets" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRASPOPT_BUILD_TESTS "Build the C++ tests (ctest)" OFF)
option(GRASPOPT_BUILD_PYTHON "Build the pybind11 module (set by scikit-build-core)" OFF)
set(GRASPOPT_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
set(GRASPOPT_SANITIZE_SKIP "alignment,null" CACHE STRING "UBSan checks left out of an address,undefined build")

# ccache, when installed, keeps what earlier builds in this checkout compiled
# (the set-up does not install it); a machine without it builds as usual.
# (GRASPOPT_USE_CCACHE=OFF in the environment builds as a machine without ccache would: scripts/test.sh's
# figures are measured so.)
if(DEFINED ENV{GRASPOPT_USE_CCACHE})
  set(GRASPOPT_CCACHE_DEFAULT $ENV{GRASPOPT_USE_CCACHE})
else()
  set(GRASPOPT_CCACHE_DEFAULT ON)
endif()
option(GRASPOPT_USE_CCACHE "Compile through ccache when it is installed" ${GRASPOPT_CCACHE_DEFAULT})
if(GRASPOPT_USE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(GRASPOPT_CCACHE_PROGRAM ccache)
  if(GRASPOPT_CCACHE_PROGRAM AND EXISTS "${GRASPOPT_CCACHE_PROGRAM}")  # uninstalled since: build without
    set(CMAKE_CXX_COMPILER_LAUNCHER "${GRASPOPT_CCACHE_PROGRAM}")
  endif()
endif()

# A unity build (the library's and the module's sources compiled in batches of 8: Eigen's and pybind11's
# templates instantiated once a batch, not once a file) saves a fifth of a build from scratch, the set-up's
# on a fresh machine and CI's (docs/decisions.md, "The test run's two tiers"). With ccache, which keeps
# earlier builds' work file by file, a batch would recompile for any change in it: off by default then.
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(GRASPOPT_UNITY_DEFAULT OFF)
else()
  set(GRASPOPT_UNITY_DEFAULT ON)
endif()
option(GRASPOPT_UNITY_BUILD "Compile the library and the module as unity batches" ${GRASPOPT_UNITY_DEFAULT})

include(cmake/dependencies.cmake)

if(GRASPOPT_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(cpp)

if(GRASPOPT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
