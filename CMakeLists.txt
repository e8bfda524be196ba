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

# Debian 12's OpenImageIO target lists /usr/include/opencv4, which does not exist, and the generate step
# fails: drop it.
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

# Kernel sources are embedded into the binary as strings keyed by their path below kernels/ (cl/kernel_source.h).
file(GLOB_RECURSE PHONGCL_KERNEL_FILES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/kernels/*.cl ${CMAKE_SOURCE_DIR}/kernels/*.h)
set(PHONGCL_EMBED_CPP ${CMAKE_BINARY_DIR}/generated/embedded_kernels.cpp)
add_custom_command(
  OUTPUT ${PHONGCL_EMBED_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${PHONGCL_EMBED_CPP} -DROOT=${CMAKE_SOURCE_DIR}/kernels
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  DEPENDS ${PHONGCL_KERNEL_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  COMMENT "Embedding OpenCL kernels")

# Two libraries. phongcl_core: the renderer, from the scene file to the image (core, scene, mesh, lights, bvh, render,
# cl, image, reference, and every folder of host/ added later). phongcl_tools: the tools built on it, the normal-
# weighting comparison (host/normals) and bench and sweep (host/bench). phongcl_tools links phongcl_core, never the
# reverse: a core file that calls into a tool fails to link (phongcl_core_link_check below), and one that includes a
# tool header fails the layering check (cmake/check_layering.cmake). host/main.cpp, the command line, links both.
set(PHONGCL_TOOL_DIRS bench normals sweep)
file(GLOB_RECURSE PHONGCL_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/*.cpp)
list(REMOVE_ITEM PHONGCL_HOST_SOURCES ${CMAKE_SOURCE_DIR}/host/main.cpp)
list(JOIN PHONGCL_TOOL_DIRS "|" _tool_dirs)
list(JOIN PHONGCL_TOOL_DIRS "," _tool_dirs_comma)
set(PHONGCL_CORE_SOURCES ${PHONGCL_HOST_SOURCES})
list(FILTER PHONGCL_CORE_SOURCES EXCLUDE REGEX "^${CMAKE_SOURCE_DIR}/host/(${_tool_dirs})/")
set(PHONGCL_TOOL_SOURCES ${PHONGCL_HOST_SOURCES})
list(FILTER PHONGCL_TOOL_SOURCES INCLUDE REGEX "^${CMAKE_SOURCE_DIR}/host/(${_tool_dirs})/")

# What every library of host/ compiles with (the sanitizer job's phongcl_host too).
add_library(phongcl_settings INTERFACE)
target_include_directories(phongcl_settings INTERFACE ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR})
target_compile_definitions(phongcl_settings INTERFACE GLM_FORCE_CTOR_INIT GLM_ENABLE_EXPERIMENTAL _USE_MATH_DEFINES)
target_compile_options(phongcl_settings INTERFACE -Wall -Wextra -fno-math-errno)

add_library(phongcl_core STATIC ${PHONGCL_CORE_SOURCES} ${PHONGCL_EMBED_CPP} ${CMAKE_BINARY_DIR}/generated/version.cpp)
target_compile_definitions(phongcl_core PUBLIC
  CL_HPP_TARGET_OPENCL_VERSION=300 CL_HPP_MINIMUM_OPENCL_VERSION=200 CL_HPP_ENABLE_EXCEPTIONS)
target_link_libraries(phongcl_core PUBLIC phongcl_settings OpenCL::OpenCL glm::glm OpenMeshCore OpenMeshTools
                      OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
# The render path's vertex normals (mesh/face_weights.h, one face at a time) give the same bits as the comparison
# tool's vector clones (normals/face_block.cpp) only if neither contracts a * b + c into an FMA.
set_source_files_properties(${CMAKE_SOURCE_DIR}/host/mesh/vertex_normals.cpp PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off)

add_library(phongcl_tools STATIC ${PHONGCL_TOOL_SOURCES})
target_link_libraries(phongcl_tools PUBLIC phongcl_core)
# The vector clones of the face loops: no FMA (the same bits as the scalar kernel), and -fno-trapping-math so that
# GCC may execute both sides of the kernel's selects, which its vectoriser needs (no result changes: only the
# unused floating-point exception flags may differ).
set_source_files_properties(${CMAKE_SOURCE_DIR}/host/normals/face_block.cpp PROPERTIES COMPILE_OPTIONS
                            "-ffp-contract=off;-fno-trapping-math")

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
target_link_libraries(phongcl PRIVATE phongcl_tools phongcl_core)
set_target_properties(phongcl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The core links on its own: every object of phongcl_core in one executable, with no tool beside it. A core file
# that calls a function of phongcl_tools leaves an undefined reference here and the build fails.
add_executable(phongcl_core_link_check ${CMAKE_SOURCE_DIR}/cmake/core_link_check.cpp)
target_link_libraries(phongcl_core_link_check PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,phongcl_core>")

# No core file includes a tool header, no mesh/ file includes normals/, no scene/ file includes mesh/: checked on
# every build that touches host/ (and by CTest, Layering.*).
file(GLOB_RECURSE _host_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/*.h ${CMAKE_SOURCE_DIR}/host/*.cpp)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/layering.stamp
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DTOOL_DIRS=${_tool_dirs_comma}
          -P ${CMAKE_SOURCE_DIR}/cmake/check_layering.cmake
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_BINARY_DIR}/layering.stamp
  DEPENDS ${_host_files} ${CMAKE_SOURCE_DIR}/cmake/check_layering.cmake
  COMMENT "Checking the layering of host/" VERBATIM)
add_custom_target(phongcl_layering ALL DEPENDS ${CMAKE_BINARY_DIR}/layering.stamp)
add_dependencies(phongcl_core phongcl_layering)

if(PHONGCL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # tests/ by kind, one executable and one CTest label each: unit (no OpenCL device needed, so `ctest -L unit` runs
  # anywhere), device (the kernels on an OpenCL device: PoCL here; without a platform they fail, never skip), cli
  # (runs the phongcl binary).
  set(PHONGCL_TEST_KINDS unit device cli)
  # A test file left directly in tests/ would belong to no executable and never run: refuse it.
  file(GLOB _stray_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  if(_stray_tests)
    message(FATAL_ERROR "tests/ holds test files of no kind (${_stray_tests}): move each into tests/unit/ (no "
                        "OpenCL), tests/device/ (OpenCL device) or tests/cli/ (runs the phongcl binary)")
  endif()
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
    target_link_libraries(phongcl_${_kind}_tests PRIVATE phongcl_tools GTest::gtest GTest::gtest_main)
    target_compile_definitions(phongcl_${_kind}_tests PRIVATE ${PHONGCL_TEST_DEFINITIONS})
    gtest_discover_tests(phongcl_${_kind}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS ${_kind})
  endforeach()
  target_compile_definitions(phongcl_cli_tests PRIVATE PHONGCL_BINARY="$<TARGET_FILE:phongcl>")
  add_dependencies(phongcl_cli_tests phongcl)
  # tests/mpi/: the phongcl binary under mpirun, only where MPI is (label mpi).
  if(MPI_CXX_FOUND)
    file(GLOB_RECURSE _sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/mpi/*.cpp)
    add_executable(phongcl_mpi_tests ${_sources})
    target_link_libraries(phongcl_mpi_tests PRIVATE phongcl_tools GTest::gtest GTest::gtest_main)
    target_compile_definitions(phongcl_mpi_tests PRIVATE ${PHONGCL_TEST_DEFINITIONS}
                               PHONGCL_BINARY="$<TARGET_FILE:phongcl>" PHONGCL_MPIEXEC="${MPIEXEC_EXECUTABLE}")
    add_dependencies(phongcl_mpi_tests phongcl)
    gtest_discover_tests(phongcl_mpi_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS mpi)
  endif()

  # The layering check on host/ itself, and on small trees that each break one rule (tests/unit/layering/), so
  # that the check is known to catch what it is for.
  add_test(NAME Layering.HostFollowsTheLayers
           COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DTOOL_DIRS=${_tool_dirs_comma}
                   -P ${CMAKE_SOURCE_DIR}/cmake/check_layering.cmake)
  set_tests_properties(Layering.HostFollowsTheLayers PROPERTIES LABELS unit)
  foreach(_case mesh_includes_normals scene_includes_mesh core_includes_tool)
    add_test(NAME Layering.Catches_${_case}
             COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR}/tests/unit/layering/${_case}
                     -DTOOL_DIRS=${_tool_dirs_comma} -P ${CMAKE_SOURCE_DIR}/cmake/check_layering.cmake)
    file(STRINGS ${CMAKE_SOURCE_DIR}/tests/unit/layering/${_case}/expected.txt _expected)
    set_tests_properties(Layering.Catches_${_case} PROPERTIES LABELS unit WILL_FAIL TRUE)
    add_test(NAME Layering.Names_${_case}
             COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR}/tests/unit/layering/${_case}
                     -DTOOL_DIRS=${_tool_dirs_comma} -P ${CMAKE_SOURCE_DIR}/cmake/check_layering.cmake)
    set_tests_properties(Layering.Names_${_case} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${_expected}")
  endforeach()
endif()

# The sanitizer job's test binary (.ci/sanitize): the unit tests (tests/unit/), linked against the core without the
# modules that need an OpenCL device (cl, render, bench, the normals command that renders through them, Embree's
# builder), so that the ASan build compiles only what those tests use.
if(PHONGCL_SANITIZE AND PHONGCL_BUILD_TESTS)
  set(_host_sources ${PHONGCL_HOST_SOURCES})
  list(FILTER _host_sources EXCLUDE REGEX "/host/(cl|render|bench)/")
  list(FILTER _host_sources EXCLUDE REGEX "/(normals/normals_command|bvh/embree_builder)\\.cpp$")
  add_library(phongcl_host STATIC ${_host_sources} ${CMAKE_BINARY_DIR}/generated/version.cpp)
  target_link_libraries(phongcl_host PUBLIC phongcl_settings glm::glm OpenMeshCore OpenMeshTools
                        OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json Threads::Threads)
  file(GLOB_RECURSE _host_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/unit/*.cpp)
  add_executable(phongcl_host_tests ${_host_tests})
  target_link_libraries(phongcl_host_tests PRIVATE phongcl_host GTest::gtest GTest::gtest_main)
  target_compile_definitions(phongcl_host_tests PRIVATE ${PHONGCL_TEST_DEFINITIONS})
endif()

if(PHONGCL_FUZZ)
  add_subdirectory(fuzz)
endif()
