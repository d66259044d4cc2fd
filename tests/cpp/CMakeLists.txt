find_package(GTest REQUIRED)
file(GLOB SURFVOL_TEST_SOURCES CONFIGURE_DEPENDS test_*.cpp)
add_executable(surfvol_tests ${SURFVOL_TEST_SOURCES})
# native/src: tests of internals shared by several algorithms (test_ray_traversal.cpp).
target_include_directories(surfvol_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/native/src)
target_link_libraries(surfvol_tests PRIVATE surfvol_core GTest::gtest_main ZLIB::ZLIB surfvol_openvdb)  # gzip NRRD and VDB test files
target_compile_definitions(surfvol_tests PRIVATE SURFVOL_SHARED_DATA="${CMAKE_SOURCE_DIR}/../shared/data")
include(GoogleTest)
gtest_discover_tests(surfvol_tests)

# The ray casters' cast_in is compiled in three clones (SURFVOL_RAY_CLONES in
# native/src/volume/ray_traversal.h) and this machine runs the AVX-512 one.
# Valgrind's virtual CPU has AVX2 but no AVX-512, so the ray casting tests run
# a second time under it, on the x86-64-v3 clone; cpu_level says which clone
# the CPU gets, and the test fails if that is not the one meant.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  find_program(VALGRIND valgrind REQUIRED)
  add_executable(cpu_level cpu_level.cpp)
  add_test(NAME RayCasters.X86_64_v3_clone_under_valgrind
           COMMAND sh -c "level=$(${VALGRIND} -q --tool=none $<TARGET_FILE:cpu_level>) && \
echo \"valgrind's CPU: $level\" && test \"$level\" = x86-64-v3 && \
${VALGRIND} -q --tool=none --error-exitcode=1 $<TARGET_FILE:surfvol_tests> --gtest_brief=1 \
--gtest_filter='Raycast*:TrilinearRaycast*:LinearType6Raycast*:RayTraversal*'")
endif()
