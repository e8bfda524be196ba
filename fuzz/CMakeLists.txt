# libFuzzer targets for the scene reader and the mesh readers (fuzz/README.md). Configured from the top level with
# -DPHONGCL_FUZZ=ON and CMAKE_CXX_COMPILER=clang++ (in a build folder of its own, e.g. build-fuzz); only the readers'
# sources are compiled here, instrumented with -fsanitize=fuzzer,address,undefined.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PHONGCL_FUZZ needs clang++ (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
# The readers, instrumented for coverage and the sanitizers (no OpenCL, OpenMesh or OIIO needed).
add_library(phongcl_fuzz_readers STATIC
  ${CMAKE_SOURCE_DIR}/host/core/error.cpp
  ${CMAKE_SOURCE_DIR}/host/mesh/mesh_text.cpp
  ${CMAKE_SOURCE_DIR}/host/mesh/obj_reader.cpp
  ${CMAKE_SOURCE_DIR}/host/mesh/off_reader.cpp
  ${CMAKE_SOURCE_DIR}/host/mesh/ply_reader.cpp
  ${CMAKE_SOURCE_DIR}/host/mesh/stl_reader.cpp
  ${CMAKE_SOURCE_DIR}/host/scene/json_validation.cpp
  ${CMAKE_SOURCE_DIR}/host/scene/scene.cpp
  ${CMAKE_SOURCE_DIR}/host/scene/scene_reader.cpp)
target_include_directories(phongcl_fuzz_readers PUBLIC ${CMAKE_SOURCE_DIR}/host ${CMAKE_SOURCE_DIR})
target_compile_definitions(phongcl_fuzz_readers PUBLIC GLM_FORCE_CTOR_INIT GLM_ENABLE_EXPERIMENTAL _USE_MATH_DEFINES)
# The library itself: coverage and sanitizers, but no libFuzzer main (that comes with each target's link).
target_compile_options(phongcl_fuzz_readers PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
target_link_libraries(phongcl_fuzz_readers PUBLIC glm::glm nlohmann_json::nlohmann_json)

add_custom_target(fuzzers)
foreach(_t scene obj off ply stl)
  add_executable(fuzz_${_t} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_target.cpp)
  target_compile_definitions(fuzz_${_t} PRIVATE PHONGCL_FUZZ_TARGET="${_t}")
  target_compile_options(fuzz_${_t} PRIVATE ${_fuzz_flags})
  target_link_options(fuzz_${_t} PRIVATE ${_fuzz_flags})
  target_link_libraries(fuzz_${_t} PRIVATE phongcl_fuzz_readers)
  set_target_properties(fuzz_${_t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(fuzzers fuzz_${_t})
endforeach()
