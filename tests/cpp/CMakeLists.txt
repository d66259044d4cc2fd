find_package(GTest REQUIRED)
add_executable(surfvol_tests
  test_curvature.cpp
  test_mesh.cpp
)
target_include_directories(surfvol_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(surfvol_tests PRIVATE surfvol_core GTest::gtest_main)
target_compile_definitions(surfvol_tests PRIVATE SURFVOL_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
include(GoogleTest)
gtest_discover_tests(surfvol_tests)
