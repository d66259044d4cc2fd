cmake_minimum_required(VERSION 3.25)
project(surfvol VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The Python module must match the interpreter of the Blender that loads it.
# Debian's blender runs the system interpreter /usr/bin/python3 (3.11 on
# Debian 12, 3.13 on Debian 13) -- not whatever python3 is first on PATH.
set(SURFVOL_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter the module is built for")
option(SURFVOL_BUILD_PYTHON "Build the Python module _surfvol" ON)
option(SURFVOL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SURFVOL_BUILD_BENCH "Build the benchmarks" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)  # gzip-encoded NRRD volumes
# OpenVDB volumes (.vdb). Its own FindOpenVDB module wants Boost.Iostreams'
# development files for features surfvol does not use, so the library is
# found directly; its headers use Imath's half type.
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h REQUIRED)
find_library(OPENVDB_LIBRARY openvdb REQUIRED)
find_package(Imath CONFIG REQUIRED)
add_library(surfvol_openvdb INTERFACE)
target_include_directories(surfvol_openvdb SYSTEM INTERFACE ${OPENVDB_INCLUDE_DIR})
target_link_libraries(surfvol_openvdb INTERFACE ${OPENVDB_LIBRARY} Imath::Imath TBB::tbb)
# CGAL, header-only: jet fitting and 2D Delaunay (curvature evaluation). Its
# exact predicates use Boost.Multiprecision instead of GMP, so the module
# gains no run-time library.
set(CGAL_DISABLE_GMP ON)
find_package(CGAL REQUIRED)
include(CGAL_Eigen3_support)

add_subdirectory(native)

if(SURFVOL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
if(SURFVOL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
