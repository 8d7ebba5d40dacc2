# The compiled half of the Python package: graspopt._core.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

python_add_library(_core MODULE
  bindings/module.cpp
  bindings/wrap_mechanics.cpp
  bindings/wrap_lp.cpp
  bindings/wrap_subproblem2.cpp
  bindings/wrap_search.cpp
  bindings/wrap_scenario_file.cpp
  bindings/wrap_quality.cpp
  bindings/wrap_urdf.cpp
  bindings/wrap_solid.cpp
  bindings/wrap_hand.cpp
  bindings/wrap_refine.cpp
  WITH_SOABI)
set_target_properties(_core PROPERTIES UNITY_BUILD ${GRASPOPT_UNITY_BUILD})  # CMakeLists.txt: GRASPOPT_UNITY_BUILD
target_link_libraries(_core PRIVATE graspopt::graspopt pybind11::headers)
target_compile_definitions(_core PRIVATE GRASPOPT_VERSION="${PROJECT_VERSION}")
install(TARGETS _core DESTINATION graspopt)
