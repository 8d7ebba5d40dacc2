# The graspopt C++ library: one source per idea on the data path (README,
# "Where each step lives").
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GRASPOPT_SOURCES
  src/types.cpp
  src/finger.cpp
  src/inverse_kinematics.cpp
  src/object.cpp
  src/contact.cpp
  src/lp.cpp
  src/subproblem2.cpp
  src/geometry.cpp
  src/scenario.cpp
  src/candidates.cpp
  src/step1.cpp
  src/planar_step1.cpp
  src/spatial_step1.cpp
  src/step1_common.cpp
  src/convex_solid.cpp
  src/mesh_solid.cpp
  src/obstacles.cpp
  src/search/step1_table.cpp
  src/search/lp_block_cache.cpp
  src/search/refinement_helper.cpp
  src/search/exhaustive.cpp
  src/search/branch_and_bound.cpp
  src/parallel.cpp
  src/subproblem1.cpp
  src/search.cpp
  src/refine.cpp
  src/generators.cpp
  # The spatial problem's solids and generators (docs/decisions.md, "The
  # spatial problem's foundations").
  src/solid.cpp
  src/spatial_generators.cpp
  src/input_file.cpp
  src/scenario_file.cpp
  src/grasp_quality.cpp
  src/diagnose.cpp
  # Hands from URDF and the general inverse kinematics (docs/decisions.md,
  # "Hands from URDF, and inverse kinematics").
  src/urdf_hand.cpp
  src/urdf_checks.cpp
  src/general_ik.cpp
  # Meshes (assimp), collision geometry and queries (FCL), the hand as one
  # thing (docs/decisions.md, "Collision geometry").
  src/mesh.cpp
  src/collision.cpp
  src/hand_model.cpp
)

add_library(graspopt ${GRASPOPT_SOURCES})
set_target_properties(graspopt PROPERTIES UNITY_BUILD ${GRASPOPT_UNITY_BUILD})
add_library(graspopt::graspopt ALIAS graspopt)
# In a wheel (scikit-build-core) the library, its headers and its CMake package go under the Python package
# (graspopt/lib, graspopt/include), not into site-packages' root; `python -m graspopt --cmakedir` names the
# CMake folder, as pybind11's does. Elsewhere the usual GNU layout of the prefix.
if(SKBUILD)
  set(GRASPOPT_INSTALL_LIBDIR graspopt/lib)
  set(GRASPOPT_INSTALL_INCLUDEDIR graspopt/include)
else()
  set(GRASPOPT_INSTALL_LIBDIR ${CMAKE_INSTALL_LIBDIR})
  set(GRASPOPT_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR})
endif()
target_include_directories(graspopt PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${GRASPOPT_INSTALL_INCLUDEDIR}>
  ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(graspopt PUBLIC Eigen3::Eigen ${orocos_kdl_LIBRARIES} fcl ${NLOPT_LIBRARIES})
# toml++ header-only (its headers only; scenario_file.hpp includes them): the
# Debian target would link its shared library instead.
target_include_directories(graspopt PUBLIC $<BUILD_INTERFACE:${TOMLPLUSPLUS_INCLUDE_DIRS}>)
target_link_libraries(graspopt PRIVATE urdfdom::urdfdom_model)  # urdf_hand.cpp, urdf_checks.cpp (with its TinyXML); no urdfdom in the headers
target_link_libraries(graspopt PRIVATE assimp::assimp)  # mesh.cpp only; no assimp in the headers
target_link_libraries(graspopt PRIVATE Qhull::qhull_r)  # solid.cpp only (convex_hull); no Qhull in the headers
target_compile_features(graspopt PUBLIC cxx_std_17)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(graspopt PRIVATE -Wall -Wextra -Wpedantic)
endif()

if(GRASPOPT_SANITIZE)
  target_compile_options(graspopt PUBLIC -fsanitize=${GRASPOPT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  # UBSan's null and alignment checks instrument every load and store and cost 40 % of the ASan + UBSan
  # build (docs/decisions.md, "The test run's two tiers"); with ASan beside it a null dereference is still
  # reported (SEGV, with its stack). GRASPOPT_SANITIZE_SKIP="" keeps them.
  if(GRASPOPT_SANITIZE MATCHES "undefined" AND GRASPOPT_SANITIZE MATCHES "address" AND GRASPOPT_SANITIZE_SKIP)
    target_compile_options(graspopt PUBLIC -fno-sanitize=${GRASPOPT_SANITIZE_SKIP})
  endif()
  target_link_options(graspopt PUBLIC -fsanitize=${GRASPOPT_SANITIZE})
endif()

install(TARGETS graspopt EXPORT graspoptTargets
  ARCHIVE DESTINATION ${GRASPOPT_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${GRASPOPT_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${GRASPOPT_INSTALL_INCLUDEDIR})
install(DIRECTORY include/graspopt DESTINATION ${GRASPOPT_INSTALL_INCLUDEDIR})
install(EXPORT graspoptTargets NAMESPACE graspopt:: DESTINATION ${GRASPOPT_INSTALL_LIBDIR}/cmake/graspopt)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/graspoptConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/graspoptConfig.cmake
  INSTALL_DESTINATION ${GRASPOPT_INSTALL_LIBDIR}/cmake/graspopt)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/graspoptConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/graspoptConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/graspoptConfigVersion.cmake
  DESTINATION ${GRASPOPT_INSTALL_LIBDIR}/cmake/graspopt)

if(GRASPOPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
