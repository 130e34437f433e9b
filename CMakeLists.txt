cmake_minimum_required(VERSION 3.18)
project(affordance VERSION 0.1.0 LANGUAGES CXX)

# Release with warnings by default; never force a build type on a consumer that chose one.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(AFFORDANCE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(AFFORDANCE_BUILD_SERVER "Build the daemon, store and gRPC client" ON)
option(AFFORDANCE_BUILD_BENCH "Build the benchmarks (bench/)" ON)
option(AFFORDANCE_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(AFFORDANCE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
include(cmake/precompiled_headers.cmake)

# PCL's VTK config wants MPI headers; nothing here uses PCL's visualisation (platform notes).
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters search kdtree segmentation
             sample_consensus surface registration features)
find_package(Threads REQUIRED)

add_library(affordance_warnings INTERFACE)
target_compile_options(affordance_warnings INTERFACE -Wall -Wextra)
if(AFFORDANCE_SANITIZE)
  # Under ASan, Eigen stops trusting malloc's 16-byte alignment and over-allocates with its own
  # header, while the prebuilt PCL does not: buffers crossing the boundary (pcl::PointCloud) are
  # then read or freed 8 bytes off. glibc's malloc is 16-byte aligned, so say so to Eigen.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  # UBSan without five of its checks, which together double the instrumented compile time of
  # Eigen- and PCL-heavy files (sphere_model.cc 56.6 -> 22.1 CPU-s, scene.cc 30.0 -> 11.4):
  # null (a null access faults, and ASan reports the fault with its stack), alignment (on x86-64
  # only aligned vector loads fault, and those ASan reports; other misaligned accesses go
  # unreported), object-size and pointer-overflow (out-of-bounds accesses are ASan's), vptr
  # (dynamic type checks of polymorphic calls). docs/RELIABILITY.md, "Sanitizer suite".
  target_compile_options(
    affordance_warnings INTERFACE -fsanitize=address,undefined
                                  -fno-sanitize=null,alignment,object-size,pointer-overflow,vptr
                                  -fno-omit-frame-pointer)
  target_link_options(affordance_warnings INTERFACE -fsanitize=address,undefined)
endif()

if(AFFORDANCE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  set(AFFORDANCE_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/tests/data)
  # Optional larger data set: suites that need it skip when it does not exist.
  get_filename_component(AFFORDANCE_SHARED_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../shared/data
                         ABSOLUTE)
endif()

add_subdirectory(core)
add_subdirectory(mesh)
add_subdirectory(drawing)
add_subdirectory(client)
if(AFFORDANCE_BUILD_SERVER)
  add_subdirectory(proto)
  add_subdirectory(buildinfo)
  add_subdirectory(config)
  add_subdirectory(storage)
  add_subdirectory(engine)
  add_subdirectory(admin)
  add_subdirectory(server)
  add_subdirectory(capture)
  add_subdirectory(deploy)
elseif(AFFORDANCE_BUILD_BENCH)
  # The bench's start-up, store and engine cases (scripts/bench builds without the server).
  add_subdirectory(config)
  add_subdirectory(storage)
  add_subdirectory(engine)
endif()
if(AFFORDANCE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(AFFORDANCE_BUILD_BENCH)
  add_subdirectory(bench)
  add_subdirectory(tools)
endif()
if(AFFORDANCE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
