# The bench's peers (bench/tools only, never linked into the daemon): PCL's ICP and kd-tree
# compiled here without OpenMP (always), nanoflann and Open3D when found. Each found peer defines
# AFFORDANCE_BENCH_HAVE_<PEER> for peers.cc; scripts/bench turns AFFORDANCE_BENCH_PEERS on (the
# packages are looked for in bench/CMakeLists.txt).
add_library(affordance_bench_peers STATIC peers.cc pcl_noomp_peers.cc)
target_include_directories(affordance_bench_peers PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(affordance_bench_peers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(affordance_bench_peers PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(affordance_bench_peers PUBLIC Eigen3::Eigen PRIVATE ${PCL_LIBRARIES}
                      affordance_warnings)
# PCL's TransformationEstimationSVD trips GCC 12's false -Warray-bounds (as in bench/).
target_compile_options(affordance_bench_peers PRIVATE -Wno-array-bounds)

if(nanoflann_FOUND)
  target_sources(affordance_bench_peers PRIVATE nanoflann_peers.cc)
  target_link_libraries(affordance_bench_peers PRIVATE nanoflann::nanoflann)
  target_compile_definitions(affordance_bench_peers PRIVATE AFFORDANCE_BENCH_HAVE_NANOFLANN=1)
else()
  message(STATUS "bench: nanoflann not found (libnanoflann-dev), its rows are skipped")
endif()

if(Open3D_FOUND AND OpenMP_CXX_FOUND)
  # Its own library: Open3D's OpenMP (to hold it to one thread) stays out of the PCL build above.
  add_library(affordance_bench_open3d STATIC open3d_peers.cc)
  target_include_directories(affordance_bench_open3d PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(affordance_bench_open3d PRIVATE Open3D::Open3D OpenMP::OpenMP_CXX
                        Eigen3::Eigen affordance_warnings)
  target_link_libraries(affordance_bench_peers PRIVATE affordance_bench_open3d)
  target_compile_definitions(affordance_bench_peers PRIVATE AFFORDANCE_BENCH_HAVE_OPEN3D=1)
else()
  message(STATUS "bench: Open3D (libopen3d-dev) or OpenMP not found, its rows are skipped")
endif()
