find_package(GTest REQUIRED)
file(GLOB SURFVOL_TEST_SOURCES CONFIGURE_DEPENDS test_*.cpp)
add_executable(surfvol_tests ${SURFVOL_TEST_SOURCES})
# native/src: tests of internals shared by several algorithms (test_ray_traversal.cpp).
target_include_directories(surfvol_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/native/src)
target_link_libraries(surfvol_tests PRIVATE surfvol_core GTest::gtest_main)
target_compile_definitions(surfvol_tests PRIVATE SURFVOL_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
include(GoogleTest)
gtest_discover_tests(surfvol_tests)
