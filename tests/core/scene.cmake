affordance_add_test(scene_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_extract_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/scene_metrics_test.cc
                    LIBS affordance_core)
# The 45 labelled mOSD frames: loaded with PCL here until core/io's reader links.
affordance_add_test(scene_osd_eval_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_osd_eval_test.cc
                    LIBS ${AFFORDANCE_PCL_TEST_LIBS})
target_include_directories(scene_osd_eval_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(scene_osd_eval_test PRIVATE ${PCL_DEFINITIONS})
