# phongcl: OpenCL Phong renderer. Top-level build: options, dependencies, the core library, the CLI and the tests.
cmake_minimum_required(VERSION 3.20)
project(phongcl VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PHONGCL_BUILD_TESTS "Build the GoogleTest suite" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer for everything built here (.ci/sanitize: build-asan, host tests).
option(PHONGCL_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(PHONGCL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets for the scene and mesh readers (fuzz/): clang++ only, in a build folder of their own.
option(PHONGCL_FUZZ "Build the libFuzzer targets in fuzz/ (needs CMAKE_CXX_COMPILER=clang++)" OFF)

find_package(OpenCL REQUIRED)
find_package(glm REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Embree 3 (Debian's libembree-dev) is optional: the CPU peers of `phongcl bench` (bench/embree_peer.h).
find_package(embree 3 QUIET)

# Debian 12's OpenImageIO target lists /usr/include/opencv4, which does not exist: drop it (DESIGN.md).
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_oiio_inc)
  list(FILTER _oiio_inc EXCLUDE REGEX "opencv4")
  set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")
endif()

# The git commit goes into --stats "version".
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE PHONGCL_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT PHONGCL_GIT_COMMIT)
  set(PHONGCL_GIT_COMMIT "unknown")
endif()

configure_file(${CMAKE_SOURCE_DIR}/cmake/version.cpp.in ${CMAKE_BINARY_DIR}/generated/version.cpp @ONLY)

# Kernel sources are embedded into the binary as strings keyed by their path below kernels/ (DESIGN.md).
file(GLOB_RECURSE PHONGCL_KERNEL_FILES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/kernels/*.cl ${CMAKE_SOURCE_DIR}/kernels/*.h)
set(PHONGCL_EMBED_CPP ${CMAKE_BINARY_DIR}/generated/embedded_kernels.cpp)
add_custom_command(
  OUTPUT ${PHONGCL_EMBED_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${PHONGCL_EMBED_CPP} -DROOT=${CMAKE_SOURCE_DIR}/kernels
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  DEPENDS ${PHONGCL_KERNEL_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  COMMENT "Embedding OpenCL kernels")

file(GLOB_RECURSE PHONGCL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/*.cpp)
list(REMOVE_ITEM PHONGCL_CORE_SOURCES ${CMAKE_SOURCE_DIR}/host/main.cpp)
add_library(phongcl_core STATIC ${PHONGCL_CORE_SOURCES} ${PHONGCL_EMBED_CPP} ${CMAKE_BINARY_DIR}/generated/version.cpp)
target_include_directories(phongcl_core PUBLIC ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR})
target_compile_definitions(phongcl_core PUBLIC
  CL_HPP_TARGET_OPENCL_VERSION=300 CL_HPP_MINIMUM_OPENCL_VERSION=200 CL_HPP_ENABLE_EXCEPTIONS
  GLM_FORCE_CTOR_INIT GLM_ENABLE_EXPERIMENTAL _USE_MATH_DEFINES
  PHONGCL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_compile_options(phongcl_core PUBLIC -Wall -Wextra -fno-math-errno)
target_link_libraries(phongcl_core PUBLIC OpenCL::OpenCL glm::glm OpenMeshCore OpenMeshTools
                      OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)

if(embree_FOUND)
  target_link_libraries(phongcl_core PUBLIC embree)
  target_compile_definitions(phongcl_core PUBLIC PHONGCL_HAVE_EMBREE=1)
  message(STATUS "phongcl: Embree ${embree_VERSION} found: bench --peer embree, embree-render")
else()
  message(STATUS "phongcl: Embree 3 not found: bench --peer is unavailable (install libembree-dev)")
endif()

add_executable(phongcl host/main.cpp)
target_link_libraries(phongcl PRIVATE phongcl_core)
set_target_properties(phongcl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(PHONGCL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # tests/ by kind, one executable and one CTest label each: unit (no OpenCL device needed, so `ctest -L unit` runs
  # anywhere), device (the kernels on an OpenCL device: PoCL here; without a platform they fail, never skip), cli
  # (runs the phongcl binary).
  set(PHONGCL_TEST_KINDS unit device cli)
  set(PHONGCL_TEST_DEFINITIONS
    PHONGCL_REFERENCE_DIR="${CMAKE_SOURCE_DIR}/tests/data/reference" PHONGCL_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
    PHONGCL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # Only the test that compares the copy of the conformance references with their published original knows where
  # that lies (beside the repository; absent in a clone on its own, and the test then skips).
  set_source_files_properties(${CMAKE_SOURCE_DIR}/tests/unit/test_reference_copy.cpp PROPERTIES
    COMPILE_DEFINITIONS PHONGCL_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
  foreach(_kind IN LISTS PHONGCL_TEST_KINDS)
    file(GLOB_RECURSE _sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/${_kind}/*.cpp)
    add_executable(phongcl_${_kind}_tests ${_sources})
    target_link_libraries(phongcl_${_kind}_tests PRIVATE phongcl_core GTest::gtest GTest::gtest_main)
    target_compile_definitions(phongcl_${_kind}_tests PRIVATE ${PHONGCL_TEST_DEFINITIONS})
    gtest_discover_tests(phongcl_${_kind}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS ${_kind})
  endforeach()
  target_compile_definitions(phongcl_cli_tests PRIVATE PHONGCL_BINARY="$<TARGET_FILE:phongcl>")
  add_dependencies(phongcl_cli_tests phongcl)
endif()

# The sanitizer job's test binary (.ci/sanitize): the unit tests (tests/unit/), linked against the core without the
# modules that need an OpenCL device (cl, render, bench, the normals command that renders through them, Embree's
# builder), so that the ASan build compiles only what those tests use.
if(PHONGCL_SANITIZE AND PHONGCL_BUILD_TESTS)
  set(_host_sources ${PHONGCL_CORE_SOURCES})
  list(FILTER _host_sources EXCLUDE REGEX "/host/(cl|render|bench)/")
  list(FILTER _host_sources EXCLUDE REGEX "/(normals/normals_command|bvh/embree_builder)\\.cpp$")
  add_library(phongcl_host STATIC ${_host_sources} ${CMAKE_BINARY_DIR}/generated/version.cpp)
  target_include_directories(phongcl_host PUBLIC ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR})
  target_compile_definitions(phongcl_host PUBLIC GLM_FORCE_CTOR_INIT GLM_ENABLE_EXPERIMENTAL _USE_MATH_DEFINES
                             PHONGCL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(phongcl_host PUBLIC -Wall -Wextra -fno-math-errno)
  target_link_libraries(phongcl_host PUBLIC glm::glm OpenMeshCore OpenMeshTools OpenImageIO::OpenImageIO
                        nlohmann_json::nlohmann_json Threads::Threads)
  file(GLOB_RECURSE _host_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/unit/*.cpp)
  add_executable(phongcl_host_tests ${_host_tests})
  target_link_libraries(phongcl_host_tests PRIVATE phongcl_host GTest::gtest GTest::gtest_main)
  target_compile_definitions(phongcl_host_tests PRIVATE ${PHONGCL_TEST_DEFINITIONS})
endif()

if(PHONGCL_FUZZ)
  add_subdirectory(fuzz)
endif()
