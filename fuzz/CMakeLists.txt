# libFuzzer targets. Configure a separate build with clang:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DAFFORDANCE_BUILD_FUZZERS=ON \
#         -DAFFORDANCE_BUILD_TESTS=OFF -DAFFORDANCE_BUILD_BENCH=OFF
# (fuzz_request_decode needs the generated affordance.v1 messages: AFFORDANCE_BUILD_SERVER=ON)
# or run scripts/fuzz, which does that and runs every target for a bounded time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AFFORDANCE_BUILD_FUZZERS=ON needs clang (-DCMAKE_CXX_COMPILER=clang++)")
endif()

# The code under test is compiled into each fuzzer with coverage instrumentation and sanitizers;
# linking the ordinary (uninstrumented) affordance_core would leave libFuzzer blind to its
# branches and ASan blind to its memory accesses. core/io needs only core/status and the label
# rule (the manifest reader's, with core/util/printable) from the rest.
set(AFFORDANCE_CORE_SOURCES "")
include(${PROJECT_SOURCE_DIR}/core/io/sources.cmake)
list(TRANSFORM AFFORDANCE_CORE_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/core/)
set(AFFORDANCE_FUZZ_IO_SOURCES ${AFFORDANCE_CORE_SOURCES} ${PROJECT_SOURCE_DIR}/core/status.cc
                               ${PROJECT_SOURCE_DIR}/core/learning/label_rule.cc
                               ${PROJECT_SOURCE_DIR}/core/util/printable.cc)

set(AFFORDANCE_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                          -fno-omit-frame-pointer -g)

# affordance_add_fuzzer(name [extra sources...]): name.cc + the readers + extra sources.
function(affordance_add_fuzzer name)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cc ${ARGN}
                         ${AFFORDANCE_FUZZ_IO_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen affordance_warnings)
  target_compile_options(${name} PRIVATE ${AFFORDANCE_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE ${AFFORDANCE_FUZZ_FLAGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

affordance_add_fuzzer(fuzz_cloud_reader)

# A Classify/Teach request: Protobuf parsing (libprotobuf, not instrumented), then the daemon's
# cloud decoding and core preprocessing (instrumented, compiled in like the readers above).
if(TARGET affordance_proto)
  affordance_add_fuzzer(fuzz_request_decode ${PROJECT_SOURCE_DIR}/server/cloud_decode.cc
                        ${PROJECT_SOURCE_DIR}/core/preprocess/preprocess.cc
                        ${PROJECT_SOURCE_DIR}/core/search/kdtree.cc)
  target_link_libraries(fuzz_request_decode PRIVATE affordance_proto)
else()
  message(STATUS "fuzz_request_decode needs AFFORDANCE_BUILD_SERVER=ON (affordance.v1 messages)")
endif()

# Mesh files: assimp (not instrumented) behind the loader's own checks (instrumented).
find_package(assimp REQUIRED)
affordance_add_fuzzer(fuzz_mesh_loader ${PROJECT_SOURCE_DIR}/mesh/mesh_loader.cc
                      ${PROJECT_SOURCE_DIR}/mesh/declared_counts.cc
                      ${PROJECT_SOURCE_DIR}/core/virtual_sensor/triangle_mesh.cc)
target_link_libraries(fuzz_mesh_loader PRIVATE assimp::assimp)
