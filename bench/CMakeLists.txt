# affordance_bench: each core algorithm timed beside its PCL baseline on the same real inputs
# (scripts/bench builds and runs it). Timing is our own loop with medians, so Google Benchmark
# is not required; nlohmann-json writes the report. PCL headers appear only in bench/*.cc.
find_package(nlohmann_json 3 QUIET)
if(NOT nlohmann_json_FOUND)
  message(STATUS "bench: nlohmann_json not found, affordance_bench is not built")
  return()
endif()

add_executable(affordance_bench main.cc bench_util.cc clouds.cc icp_pair_bench.cc
                                kdtree_bench.cc voxel_grid_bench.cc primgeom_bench.cc
                                knowledge_base.cc growth_bench.cc scale_bench.cc parallel_bench.cc
                                mesh_render_bench.cc)
target_include_directories(affordance_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(affordance_bench PRIVATE ${PCL_DEFINITIONS}
                           AFFORDANCE_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
target_link_libraries(affordance_bench PRIVATE affordance_core ${PCL_LIBRARIES}
                      nlohmann_json::nlohmann_json affordance_warnings)
# The daemon's start-up case needs the store (built with AFFORDANCE_BUILD_SERVER).
if(TARGET affordance_storage)
  target_sources(affordance_bench PRIVATE startup_bench.cc store_backends_bench.cc
                                          startup_deferred_bench.cc pg_sandbox.cc)
  target_link_libraries(affordance_bench PRIVATE affordance_storage)
  target_compile_definitions(affordance_bench PRIVATE AFFORDANCE_BENCH_HAVE_STORAGE=1
                             AFFORDANCE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# Teach and Classify through the daemon's engine on each backend.
if(TARGET affordance_engine)
  target_sources(affordance_bench PRIVATE engine_backends_bench.cc)
  target_link_libraries(affordance_bench PRIVATE affordance_engine)
  target_compile_definitions(affordance_bench PRIVATE AFFORDANCE_BENCH_HAVE_ENGINE=1)
endif()
# Peers beside PCL (bench/tools): Open3D, nanoflann, PCL without OpenMP. Off by default so that
# a build needs none of them; scripts/bench turns it on.
option(AFFORDANCE_BENCH_PEERS "Bench Open3D, nanoflann and PCL without OpenMP beside PCL" OFF)
if(AFFORDANCE_BENCH_PEERS)
  # Found here so that their imported targets are seen where affordance_bench links.
  find_package(nanoflann QUIET)
  find_package(Open3D QUIET)
  find_package(OpenMP QUIET COMPONENTS CXX)
  add_subdirectory(tools)
  target_link_libraries(affordance_bench PRIVATE affordance_bench_peers)
  target_compile_definitions(affordance_bench PRIVATE AFFORDANCE_BENCH_HAVE_PEERS=1)
endif()
# GCC 12 reports a false -Warray-bounds inside PCL's TransformationEstimationSVD (Eigen umeyama).
target_compile_options(affordance_bench PRIVATE -Wno-array-bounds)

# Modules still being written are placeholders that do not link: leave their case out until
# they land (the case then reports itself as skipped).
foreach(module preprocess primgeom)
  file(READ ${PROJECT_SOURCE_DIR}/core/${module}/${module}.cc content LIMIT 200)
  string(TOUPPER ${module} upper)
  if(content MATCHES "Placeholder: implementation pending")
    message(STATUS "bench: core/${module} is a placeholder, its case is skipped")
  else()
    target_compile_definitions(affordance_bench PRIVATE AFFORDANCE_BENCH_HAVE_${upper}=1)
  endif()
endforeach()
# ClassifyScene through a running daemon over gRPC, 1 and 16 clients (bench/daemon-scene runs it).
if(TARGET affordance_proto)
  add_executable(affordance_daemon_load daemon_load.cc)
  target_link_libraries(affordance_daemon_load PRIVATE affordance_proto
                        nlohmann_json::nlohmann_json affordance_warnings)
endif()
# SegmentScene stage by stage on raw frames, in process, with a digest of every answer.
add_executable(affordance_scene_stages scene_stages.cc)
target_link_libraries(affordance_scene_stages PRIVATE affordance_core affordance_warnings)
