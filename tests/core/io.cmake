# core/io: readers and writer. The PCL reference test is the only one including pcl/io headers.
affordance_add_test(io_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/io_lzf_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/io_roundtrip_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/io_ply_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/io_malformed_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/io_manifest_test.cc
                    LIBS affordance_core)
affordance_add_test(io_pcl_reference_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/io_pcl_reference_test.cc
                    LIBS ${AFFORDANCE_PCL_TEST_LIBS})
target_include_directories(io_pcl_reference_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(io_pcl_reference_test PRIVATE ${PCL_DEFINITIONS})
