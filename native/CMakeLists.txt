# Native core: no Python, no Blender.
# One folder per capability under src/, one file per algorithm; new files
# are picked up without editing this list.
file(GLOB_RECURSE SURFVOL_CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(surfvol_core STATIC ${SURFVOL_CORE_SOURCES})
target_include_directories(surfvol_core PUBLIC include PRIVATE src)
target_link_libraries(surfvol_core PUBLIC Eigen3::Eigen PRIVATE OpenMeshCore TBB::tbb)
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
  # The add-on bundles libOpenMeshCore next to the module (tools/package_addon.py).
  set_target_properties(_surfvol PROPERTIES INSTALL_RPATH "$ORIGIN" BUILD_WITH_INSTALL_RPATH OFF)
  # Assemble an importable package in the build tree: <build>/python/surfvol/
  set(SURFVOL_PKG_DIR ${CMAKE_BINARY_DIR}/python/surfvol)
  set_target_properties(_surfvol PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SURFVOL_PKG_DIR})
  file(GLOB SURFVOL_PY_FILES CONFIGURE_DEPENDS python/surfvol/*.py)
  add_custom_command(TARGET _surfvol POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SURFVOL_PY_FILES} ${SURFVOL_PKG_DIR}/
    COMMENT "Assembling the surfvol Python package")
endif()
