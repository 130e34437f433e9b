affordance_add_test(icp_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/icp_test.cc
                    LIBS ${AFFORDANCE_PCL_TEST_LIBS})
affordance_add_test(icp_pcl_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/icp_pcl_test.cc
                    LIBS ${AFFORDANCE_PCL_TEST_LIBS})
# GCC 12 reports a false -Warray-bounds inside PCL's TransformationEstimationSVD (Eigen umeyama).
target_compile_options(icp_pcl_test PRIVATE -Wno-array-bounds)
