# The C++ tests are GoogleTest cases: each TEST(Suite, Case) is its own ctest
# test named Suite.Case, so `ctest -N` lists them and `ctest -R` picks some.
find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test_*.cpp. Discovery runs just before ctest does
# (PRE_TEST), not at build time: a sanitized executable is slow to start, and
# the default tier's ThreadSanitizer build makes only test_thread_team.
# The tests' own sources compile without optimisation whatever the build type:
# the code under test (the library) keeps its flags, and the test files, whose
# time goes to gtest's and Eigen's templates, build 2-3x faster (test_mechanics:
# 88 s at -O1 against 40 s at -O0 under ASan). GRASPOPT_TEST_CXX_FLAGS overrides.
set(GRASPOPT_TEST_CXX_FLAGS "-O0" CACHE STRING "Extra compile flags of the C++ test sources (not the library)")
separate_arguments(GRASPOPT_TEST_CXX_FLAGS_LIST UNIX_COMMAND "${GRASPOPT_TEST_CXX_FLAGS}")
# In the module's build (pip, SKBUILD) no test is part of `all`: scripts/test.sh builds the ones a tier
# runs there (target graspopt_tests: every one).
add_custom_target(graspopt_tests)
if(SKBUILD)
  set(GRASPOPT_TEST_EXCLUDE EXCLUDE_FROM_ALL)
else()
  set(GRASPOPT_TEST_EXCLUDE "")
endif()
find_package(Threads REQUIRED)
function(graspopt_add_test name)
  add_executable(${name} ${GRASPOPT_TEST_EXCLUDE} ${name}.cpp)
  add_dependencies(graspopt_tests ${name})
  target_compile_options(${name} PRIVATE ${GRASPOPT_TEST_CXX_FLAGS_LIST})
  target_link_libraries(${name} PRIVATE graspopt::graspopt GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST)
endfunction()

graspopt_add_test(test_mechanics)
graspopt_add_test(test_lp)
graspopt_add_test(test_subproblem2)
graspopt_add_test(test_parallel)
# The thread team alone: parallel.cpp and its test, none of the rest of the library, so that the default
# tier's ThreadSanitizer build is seconds, not minutes (scripts/test.sh); the library's flags (sanitizers
# included) come from the graspopt target's.
add_executable(test_thread_team ${GRASPOPT_TEST_EXCLUDE} test_thread_team.cpp ${PROJECT_SOURCE_DIR}/cpp/src/parallel.cpp)
add_dependencies(graspopt_tests test_thread_team)
target_compile_options(test_thread_team PRIVATE $<TARGET_PROPERTY:graspopt,INTERFACE_COMPILE_OPTIONS>
  $<TARGET_PROPERTY:graspopt,COMPILE_OPTIONS>)
target_link_options(test_thread_team PRIVATE $<TARGET_PROPERTY:graspopt,INTERFACE_LINK_OPTIONS>)
target_include_directories(test_thread_team PRIVATE ${PROJECT_SOURCE_DIR}/cpp/include)
target_link_libraries(test_thread_team PRIVATE GTest::gtest GTest::gtest_main Threads::Threads)
gtest_discover_tests(test_thread_team DISCOVERY_MODE PRE_TEST)
graspopt_add_test(test_step1)
# Non-convex planar objects: geometry, step 1's rules, searches.
graspopt_add_test(test_polygon)
target_include_directories(test_polygon PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)  # make_planar_step1 (internal)
graspopt_add_test(test_search)

# The installed package works for a downstream project: install into a
# scratch prefix, then configure, build and run cpp/tests/consumer against it.
if(NOT GRASPOPT_SANITIZE)
  add_test(NAME consumer_project
    COMMAND ${CMAKE_COMMAND}
      -DGRASPOPT_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
      -DEXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
endif()

# Scenario files: the paper's files and the reader's messages.
graspopt_add_test(test_scenario_file)
target_compile_definitions(test_scenario_file PRIVATE GRASPOPT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

# URDF hands and the general IK.
graspopt_add_test(test_urdf)
target_compile_definitions(test_urdf PRIVATE GRASPOPT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
# The URDF text checks of issue 24 against TinyXML itself (urdfdom's parser), internal (cpp/src).
graspopt_add_test(test_urdf_limits)
target_include_directories(test_urdf_limits PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)
target_link_libraries(test_urdf_limits PRIVATE urdfdom::urdfdom_model)
graspopt_add_test(test_solid)
graspopt_add_test(test_spatial_lp)
graspopt_add_test(test_spatial_step1)
target_compile_definitions(test_spatial_step1 PRIVATE GRASPOPT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  GRASPOPT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
graspopt_add_test(test_scenario_spatial)
# Non-convex objects in the spatial step 1: the tests reach the internal geometry (cpp/src).
graspopt_add_test(test_nonconvex)
target_include_directories(test_nonconvex PRIVATE ${PROJECT_SOURCE_DIR}/cpp/src)

# Meshes, FCL collision geometry, the hand model.
graspopt_add_test(test_collision)
target_compile_definitions(test_collision PRIVATE GRASPOPT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# Scenario files with a URDF hand.
graspopt_add_test(test_scenario_urdf)
target_compile_definitions(test_scenario_urdf PRIVATE GRASPOPT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  GRASPOPT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")

# Continuous refinement of the grid optimum (issue 16).
graspopt_add_test(test_refine)
target_compile_definitions(test_refine PRIVATE GRASPOPT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
