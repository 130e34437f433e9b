affordance_add_test(primgeom_ransac_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/primgeom_ransac_test.cc
                    LIBS affordance_core)
affordance_add_test(primgeom_selection_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/primgeom_selection_test.cc
                    LIBS affordance_core)
affordance_add_test(primgeom_degenerate_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/primgeom_degenerate_test.cc
                    LIBS affordance_core)
affordance_add_test(primgeom_hull_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/primgeom_hull_test.cc
                    LIBS affordance_core)
# Compared with PCL as the reference (EuclideanClusterExtraction, NormalEstimation, ConvexHull).
affordance_add_test(primgeom_pcl_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/primgeom_pcl_test.cc
                    LIBS ${AFFORDANCE_PCL_TEST_LIBS})
target_include_directories(primgeom_pcl_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(primgeom_pcl_test PRIVATE ${PCL_DEFINITIONS})
