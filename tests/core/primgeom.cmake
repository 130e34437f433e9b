affordance_add_test(primgeom_ransac_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/primgeom_ransac_test.cc
                    LIBS affordance_core)
affordance_add_test(primgeom_selection_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/primgeom_selection_test.cc
                    LIBS affordance_core)
affordance_add_test(primgeom_degenerate_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/primgeom_degenerate_test.cc
                    LIBS affordance_core)
# Compared with PCL as the reference (EuclideanClusterExtraction, NormalEstimation, ConvexHull).
affordance_add_test(primgeom_pcl_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/primgeom_pcl_test.cc
                    LIBS ${AFFORDANCE_PCL_TEST_LIBS})
target_include_directories(primgeom_pcl_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(primgeom_pcl_test PRIVATE ${PCL_DEFINITIONS})
# The measurement tool (tools/primgeom_stats.cc) built here until tools/ joins the top level.
if(NOT TARGET primgeom_stats)
  add_executable(primgeom_stats_dev ${PROJECT_SOURCE_DIR}/tools/primgeom_stats.cc)
  target_link_libraries(primgeom_stats_dev PRIVATE affordance_core ${PCL_LIBRARIES}
                                                   affordance_warnings)
  target_include_directories(primgeom_stats_dev SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(primgeom_stats_dev PRIVATE ${PCL_DEFINITIONS})
endif()
