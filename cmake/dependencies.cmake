# The four Debian libraries of the design card. Each ships a CMake config.
# The same calls are repeated by graspoptConfig.cmake for downstream users.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(orocos_kdl REQUIRED)   # no imported target: orocos_kdl_LIBRARIES names the library
find_package(fcl REQUIRED)
find_package(NLopt REQUIRED)        # link ${NLOPT_LIBRARIES}: the target's name differs between configs
# toml++ (scenario files), used header-only: only its include directory is taken,
# not the target, whose Debian config links the shared library.
find_package(tomlplusplus REQUIRED)
get_target_property(TOMLPLUSPLUS_INCLUDE_DIRS tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
# URDF hands (urdf_hand.cpp): Debian's liburdfdom-dev; graspopt converts the
# model to KDL itself (no kdl_parser).
find_package(urdfdom REQUIRED)      # target urdfdom::urdfdom_model
# Mesh files (mesh.cpp): Debian's libassimp-dev, kept out of the public headers.
find_package(assimp REQUIRED)       # target assimp::assimp
# Convex hulls (solid.cpp): Debian's libqhull-dev, the reentrant C library qhull_r, kept out of the
# public headers. Its CMake config (QhullConfig.cmake) names the target.
find_package(Qhull REQUIRED)        # target Qhull::qhull_r
