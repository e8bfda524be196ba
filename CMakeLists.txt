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
# render and sweep over MPI ranks (host/mpi/, docs/CLUSTER.md) when an MPI library is found.
option(PHONGCL_MPI "Use MPI when CMake finds it" ON)

find_package(OpenCL REQUIRED)
find_package(glm REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Embree 3 (Debian's libembree-dev) is optional: the CPU peers of `phongcl bench` (bench/embree_peer.h).
find_package(embree 3 QUIET)
# MPI is optional too (Debian's libopenmpi-dev and openmpi-bin). Only the C API is used: no C++ bindings.
if(PHONGCL_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX QUIET)
endif()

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

if(MPI_CXX_FOUND)
  target_link_libraries(phongcl_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(phongcl_core PUBLIC PHONGCL_HAVE_MPI=1)
  message(STATUS "phongcl: MPI ${MPI_CXX_VERSION} found (${MPIEXEC_EXECUTABLE}): render and sweep over mpirun ranks")
else()
  message(STATUS "phongcl: MPI not found or PHONGCL_MPI=OFF: render and sweep run in one process "
                 "(install libopenmpi-dev openmpi-bin)")
endif()

add_executable(phongcl host/main.cpp)
target_link_libraries(phongcl PRIVATE phongcl_core)
set_target_properties(phongcl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(PHONGCL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE PHONGCL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  # The mpirun tests exist only where MPI does.
  if(NOT MPI_CXX_FOUND)
    list(FILTER PHONGCL_TEST_SOURCES EXCLUDE REGEX "/tests/test_mpi\\.cpp$")
  endif()
  add_executable(phongcl_tests ${PHONGCL_TEST_SOURCES})
  target_link_libraries(phongcl_tests PRIVATE phongcl_core GTest::gtest GTest::gtest_main)
  target_compile_definitions(phongcl_tests PRIVATE
    PHONGCL_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared" PHONGCL_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
    PHONGCL_BINARY="$<TARGET_FILE:phongcl>")
  add_dependencies(phongcl_tests phongcl)
  if(MPI_CXX_FOUND)
    target_compile_definitions(phongcl_tests PRIVATE PHONGCL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  include(GoogleTest)
  gtest_discover_tests(phongcl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endif()

# The sanitizer job's test binary (.ci/sanitize): the host tests alone, linked against the core without the modules
# that need an OpenCL device (cl, render, bench, the normals command that renders through them, Embree's builder),
# so that the ASan build compiles only what those tests use.
if(PHONGCL_SANITIZE AND PHONGCL_BUILD_TESTS)
  set(_host_sources ${PHONGCL_CORE_SOURCES})
  list(FILTER _host_sources EXCLUDE REGEX "/host/(cl|render|bench|mpi)/")
  list(FILTER _host_sources EXCLUDE REGEX "/(normals/normals_command|bvh/embree_builder)\\.cpp$")
  add_library(phongcl_host STATIC ${_host_sources} ${CMAKE_BINARY_DIR}/generated/version.cpp)
  target_include_directories(phongcl_host PUBLIC ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR})
  target_compile_definitions(phongcl_host PUBLIC GLM_FORCE_CTOR_INIT GLM_ENABLE_EXPERIMENTAL _USE_MATH_DEFINES
                             PHONGCL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(phongcl_host PUBLIC -Wall -Wextra -fno-math-errno)
  target_link_libraries(phongcl_host PUBLIC glm::glm OpenMeshCore OpenMeshTools OpenImageIO::OpenImageIO
                        nlohmann_json::nlohmann_json Threads::Threads)
  set(_host_tests ${PHONGCL_TEST_SOURCES})
  list(FILTER _host_tests EXCLUDE REGEX "/tests/(test_device_[a-z_]+|test_geometry|device_support)\\.cpp$")
  list(FILTER _host_tests EXCLUDE REGEX "/tests/(test_cli|test_conformance|test_mpi)\\.cpp$")
  add_executable(phongcl_host_tests ${_host_tests})
  target_link_libraries(phongcl_host_tests PRIVATE phongcl_host GTest::gtest GTest::gtest_main)
  # The test suite's own folders (PHONGCL_SHARED_DIR, PHONGCL_DATA_DIR), not the phongcl binary it does not run.
  get_target_property(_test_defs phongcl_tests COMPILE_DEFINITIONS)
  list(FILTER _test_defs EXCLUDE REGEX "^PHONGCL_(BINARY|MPIEXEC)=")
  target_compile_definitions(phongcl_host_tests PRIVATE ${_test_defs})
endif()

if(PHONGCL_FUZZ)
  add_subdirectory(fuzz)
endif()
