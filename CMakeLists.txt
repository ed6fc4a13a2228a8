cmake_minimum_required(VERSION 3.25...4.5)
# The version lives here only; pyproject.toml reads it with a regex.
project(envmap VERSION 0.1.0 LANGUAGES CXX)

option(ENVMAP_BUILD_TESTS "Build the GoogleTest suite (envmap_tests) and register it with ctest" OFF)
option(ENVMAP_BUILD_APPS "Build the standalone envmap-render executable" ON)
option(ENVMAP_BUILD_PYTHON "Build the pybind11 extension envmap._core" ON)
option(ENVMAP_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ENVMAP_WERROR "Treat warnings in envmap's own targets as errors (on in CI)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# One static core linked into the extension, the executable and the tests.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(third_party/dependencies.cmake)

add_library(envmap_warnings INTERFACE)
target_compile_options(envmap_warnings INTERFACE -Wall -Wextra $<$<BOOL:${ENVMAP_WERROR}>:-Werror>)

if(ENVMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- the core library: every .cpp under cpp/envmap/<module>/ ----
file(GLOB_RECURSE ENVMAP_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cpp/envmap/*.cpp)
add_library(envmap_core STATIC ${ENVMAP_CORE_SOURCES})
target_include_directories(envmap_core PUBLIC ${PROJECT_SOURCE_DIR}/cpp)
# Linked statically into each consumer, so nothing of it needs exporting. Hidden symbols also
# cannot be interposed, so calls within the core bind directly (no PLT) and may be inlined;
# with default visibility, -fPIC code must call every non-inline function through the PLT.
set_target_properties(envmap_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Vectorised SoA loops: GCC if-converts selects (?:) only with -fno-trapping-math and inlines
# sqrt only with -fno-math-errno. Neither changes a value (no FP trap is ever enabled, errno is
# never read), so results stay bit-identical to the scalar code elsewhere.
set_source_files_properties(${PROJECT_SOURCE_DIR}/cpp/envmap/accel/sphere_batch.cpp
                            ${PROJECT_SOURCE_DIR}/cpp/envmap/environment/convert.cpp
                            ${PROJECT_SOURCE_DIR}/cpp/envmap/environment/fast_latlong.cpp
                            ${PROJECT_SOURCE_DIR}/cpp/envmap/environment/latlong_batch.cpp
                            ${PROJECT_SOURCE_DIR}/cpp/envmap/environment/sampling.cpp
                            ${PROJECT_SOURCE_DIR}/cpp/envmap/scene/camera.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno")
target_compile_definitions(envmap_core PUBLIC ENVMAP_VERSION="${PROJECT_VERSION}")
# GLM is the one vector type in public headers; every other dependency stays private to its module.
target_link_libraries(envmap_core
  PUBLIC glm::glm
  PRIVATE envmap_warnings envmap::embree OpenImageIO::OpenImageIO TBB::tbb nlohmann_json::nlohmann_json envmap::assimp)

# ---- the Python extension ----
if(ENVMAP_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  envmap_find_pybind11()
  file(GLOB ENVMAP_BINDING_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cpp/bindings/*.cpp)
  pybind11_add_module(_core MODULE ${ENVMAP_BINDING_SOURCES})
  target_link_libraries(_core PRIVATE envmap_core envmap_warnings)
  # Left at the top of the build tree so ENVMAP_DEV_BUILD=<build dir> can import it without installing.
  set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  install(TARGETS _core LIBRARY DESTINATION envmap)
endif()

# ---- the standalone executable ----
if(ENVMAP_BUILD_APPS)
  add_executable(envmap-render ${PROJECT_SOURCE_DIR}/cpp/apps/envmap_render.cpp)
  target_link_libraries(envmap-render PRIVATE envmap_core envmap_warnings CLI11::CLI11)
  if(DEFINED SKBUILD_SCRIPTS_DIR)
    install(TARGETS envmap-render RUNTIME DESTINATION ${SKBUILD_SCRIPTS_DIR})
  else()
    install(TARGETS envmap-render RUNTIME DESTINATION bin)
  endif()
endif()

# ---- tests: one GoogleTest binary, one ctest per TEST ----
if(ENVMAP_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
  file(GLOB_RECURSE ENVMAP_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/cpp/*.cpp)
  add_executable(envmap_tests ${ENVMAP_TEST_SOURCES})
  # Tests may look inside modules (e.g. compare against Embree directly), so they see private deps too.
  target_link_libraries(envmap_tests PRIVATE envmap_core envmap_warnings GTest::gtest_main
    envmap::embree OpenImageIO::OpenImageIO TBB::tbb nlohmann_json::nlohmann_json)
  target_compile_definitions(envmap_tests PRIVATE ENVMAP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  # Test-only references (closed forms written once): #include "reference/<name>.h".
  target_include_directories(envmap_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp)
  gtest_discover_tests(envmap_tests DISCOVERY_TIMEOUT 60)
endif()
