# affordance_core: the algorithms. Sees Eigen and PCL only (never gRPC, Protobuf, SQLite,
# spdlog or libfreenect). Each module lists its sources in <module>/sources.cmake.
set(AFFORDANCE_CORE_SOURCES status.cc util/printable.cc util/worker_pool.cc)
foreach(module io search geometry preprocess primgeom registration fusion descriptor similarity learning scene capture
               virtual_sensor pipeline eval)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${module}/sources.cmake)
endforeach()
list(TRANSFORM AFFORDANCE_CORE_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)

add_library(affordance_core STATIC ${AFFORDANCE_CORE_SOURCES})
target_include_directories(affordance_core PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(affordance_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(affordance_core PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(affordance_core PUBLIC Eigen3::Eigen Threads::Threads
                      PRIVATE pcl_common pcl_search pcl_kdtree pcl_surface affordance_warnings)
