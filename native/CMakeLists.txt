# Native core: no Python, no Blender.
# One folder per capability under src/, one file per algorithm; new files
# are picked up without editing this list.
file(GLOB_RECURSE SURFVOL_CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
# Translation units that include CGAL live in src/<capability>/cgal/: only
# they get CGAL's flags (-frounding-math for its exact predicates).
file(GLOB_RECURSE SURFVOL_CGAL_SOURCES CONFIGURE_DEPENDS src/*/cgal/*.cpp)
list(REMOVE_ITEM SURFVOL_CORE_SOURCES ${SURFVOL_CGAL_SOURCES})
add_library(surfvol_cgal OBJECT ${SURFVOL_CGAL_SOURCES})
target_include_directories(surfvol_cgal PRIVATE include src)
target_link_libraries(surfvol_cgal PRIVATE Eigen3::Eigen CGAL::CGAL CGAL::Eigen3_support)
target_compile_options(surfvol_cgal PRIVATE -Wall -Wextra -O3)

add_library(surfvol_core STATIC ${SURFVOL_CORE_SOURCES} $<TARGET_OBJECTS:surfvol_cgal>)
target_include_directories(surfvol_core PUBLIC include PRIVATE src)
target_link_libraries(surfvol_core PUBLIC Eigen3::Eigen PRIVATE OpenMeshCore TBB::tbb ZLIB::ZLIB surfvol_openvdb)
target_compile_options(surfvol_core PRIVATE -Wall -Wextra -O3)
target_compile_definitions(surfvol_core PRIVATE _USE_MATH_DEFINES)

file(GLOB SURFVOL_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(surfvol_cli ${SURFVOL_CLI_SOURCES})
set_target_properties(surfvol_cli PROPERTIES OUTPUT_NAME surfvol)
target_link_libraries(surfvol_cli PRIVATE surfvol_core nlohmann_json::nlohmann_json)
target_compile_definitions(surfvol_cli PRIVATE SURFVOL_VERSION="${PROJECT_VERSION}")

if(SURFVOL_BUILD_PYTHON)
  set(PYTHON_EXECUTABLE ${SURFVOL_PYTHON})
  set(Python_EXECUTABLE ${SURFVOL_PYTHON})
  find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  file(GLOB SURFVOL_BINDING_SOURCES CONFIGURE_DEPENDS python/*.cpp)
  pybind11_add_module(_surfvol ${SURFVOL_BINDING_SOURCES})
  target_link_libraries(_surfvol PRIVATE surfvol_core)
  target_compile_definitions(_surfvol PRIVATE SURFVOL_VERSION="${PROJECT_VERSION}")
  # The add-on bundles libOpenMeshCore next to the module (tools/package_addon.py):
  # RUNPATH $ORIGIN finds it there (the system copy is used where it exists).
  set_target_properties(_surfvol PROPERTIES BUILD_RPATH "$ORIGIN" INSTALL_RPATH "$ORIGIN")
  # Assemble an importable package in the build tree: <build>/python/surfvol/
  set(SURFVOL_PKG_DIR ${CMAKE_BINARY_DIR}/python/surfvol)
  set_target_properties(_surfvol PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SURFVOL_PKG_DIR})
  file(GLOB SURFVOL_PY_FILES CONFIGURE_DEPENDS python/surfvol/*.py)
  # A target of its own, run on every build: an edited .py file reaches the
  # package even when the extension module does not need relinking.
  add_custom_target(surfvol_python_files ALL
    COMMAND ${CMAKE_COMMAND} -E make_directory ${SURFVOL_PKG_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SURFVOL_PY_FILES} ${SURFVOL_PKG_DIR}/
    COMMENT "Assembling the surfvol Python package")
  add_dependencies(_surfvol surfvol_python_files)
endif()
