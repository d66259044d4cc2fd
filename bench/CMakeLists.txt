# Benchmarks: not tests. They print tables; the measured numbers go into docs/.
set(SURFVOL_BENCH_DEFINITIONS
  SURFVOL_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data"
  BENCH_BUILD="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_BUILD_TYPE}")

# Curvature (docs/curvature.md): surfvol against CGAL's Monge jet fitting.
find_package(CGAL REQUIRED)
# Monge_via_jet_fitting solves its least-squares systems with Eigen's SVD.
include(CGAL_Eigen3_support)
add_executable(bench_curvature bench_curvature.cpp)
# OpenMeshTools: the uniform sqrt(3) subdivider that refines the input mesh.
target_link_libraries(bench_curvature PRIVATE surfvol_core OpenMeshCore OpenMeshTools CGAL::CGAL CGAL::Eigen3_support)
target_compile_options(bench_curvature PRIVATE -Wall -Wextra -O3)
target_compile_definitions(bench_curvature PRIVATE ${SURFVOL_BENCH_DEFINITIONS})

# Volume (docs/volume.md, "Build the benchmark").
add_executable(bench_volume bench_volume.cpp)
target_link_libraries(bench_volume PRIVATE surfvol_core TBB::tbb)
target_compile_options(bench_volume PRIVATE -Wall -Wextra -O3)
target_compile_definitions(bench_volume PRIVATE ${SURFVOL_BENCH_DEFINITIONS})

# Features (docs/features.md): shares the evaluation helpers of tests/cpp.
add_executable(bench_features bench_features.cpp)
target_include_directories(bench_features PRIVATE ${CMAKE_SOURCE_DIR}/tests/cpp)
target_link_libraries(bench_features PRIVATE surfvol_core OpenMeshCore TBB::tbb)
target_compile_definitions(bench_features PRIVATE ${SURFVOL_BENCH_DEFINITIONS})

# Connectivity (docs/connectivity.md, "Running the benchmark"): against Draco
# and meshoptimizer (Debian: libdraco-dev, libmeshoptimizer-dev).
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
add_executable(bench_connectivity bench_connectivity.cpp)
target_link_libraries(bench_connectivity PRIVATE surfvol_core draco::draco meshoptimizer::meshoptimizer)
target_compile_definitions(bench_connectivity PRIVATE ${SURFVOL_BENCH_DEFINITIONS})

# Iso-surfaces beside VTK's flying edges (docs/volume.md): Debian's libvtk9-dev,
# installed by tools/setup.sh --bench (make bench), not needed by the tests.
# VTK 9.1's headers do not compile as C++20, so its side is a C++17 library.
find_package(VTK REQUIRED COMPONENTS FiltersCore CommonCore CommonDataModel CommonExecutionModel CommonMisc)
add_library(bench_vtk_flying_edges STATIC vtk_flying_edges.cpp)
set_target_properties(bench_vtk_flying_edges PROPERTIES CXX_STANDARD 17)
target_compile_options(bench_vtk_flying_edges PRIVATE -O3 -Wno-deprecated-declarations)
target_link_libraries(bench_vtk_flying_edges PRIVATE VTK::FiltersCore VTK::CommonCore VTK::CommonDataModel
                      VTK::CommonExecutionModel VTK::CommonMisc)
add_executable(bench_flying_edges bench_flying_edges.cpp)
target_link_libraries(bench_flying_edges PRIVATE surfvol_core bench_vtk_flying_edges)
target_compile_options(bench_flying_edges PRIVATE -Wall -Wextra -O3)
target_compile_definitions(bench_flying_edges PRIVATE ${SURFVOL_BENCH_DEFINITIONS})

# Ray casting (docs/volume.md): the super spline caster beside the trilinear one.
add_executable(bench_raycast bench_raycast.cpp)
target_link_libraries(bench_raycast PRIVATE surfvol_core)
target_compile_options(bench_raycast PRIVATE -Wall -Wextra -O3)
target_compile_definitions(bench_raycast PRIVATE ${SURFVOL_BENCH_DEFINITIONS})
