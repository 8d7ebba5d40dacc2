# Each test_*.cpp is one executable and one ctest test.
function(graspopt_add_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE graspopt::graspopt)
  add_test(NAME ${name} COMMAND ${name})
endfunction()

graspopt_add_test(test_mechanics)
graspopt_add_test(test_lp)
graspopt_add_test(test_subproblem2)
graspopt_add_test(test_parallel)

# The installed package works for a downstream project: install into a
# scratch prefix, then configure, build and run cpp/tests/consumer against it.
if(NOT GRASPOPT_SANITIZE)
  add_test(NAME consumer_project
    COMMAND ${CMAKE_COMMAND}
      -DGRASPOPT_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
endif()

# URDF hands and the general IK (GoogleTest, Debian's libgtest-dev).
find_package(GTest REQUIRED)
add_executable(test_urdf test_urdf.cpp)
target_link_libraries(test_urdf PRIVATE graspopt::graspopt GTest::gtest_main)
target_compile_definitions(test_urdf PRIVATE GRASPOPT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_test(NAME test_urdf COMMAND test_urdf)
