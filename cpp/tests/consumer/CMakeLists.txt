# A downstream project: finds the installed graspopt and links it.
cmake_minimum_required(VERSION 3.20)
project(graspopt_consumer LANGUAGES CXX)
find_package(graspopt CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE graspopt::graspopt)
