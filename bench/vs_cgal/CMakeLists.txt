# Standalone on purpose: CGAL is not a dependency of Ridges and CI does not install it.
#   cmake -S bench/vs_cgal -B build-cgal -G Ninja && cmake --build build-cgal
cmake_minimum_required(VERSION 3.16)
project(ridges_vs_cgal CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(CGAL REQUIRED)
find_package(Eigen3 3.1 REQUIRED)  # Monge_via_jet_fitting solves its fits with Eigen
include(CGAL_Eigen3_support)
add_executable(ridges_cgal ridges_cgal.cpp)
target_compile_features(ridges_cgal PRIVATE cxx_std_17)
target_compile_options(ridges_cgal PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(ridges_cgal PRIVATE CGAL::CGAL CGAL::Eigen3_support)
