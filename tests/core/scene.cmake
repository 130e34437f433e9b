affordance_add_test(scene_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_extract_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/scene_metrics_test.cc
                    LIBS affordance_core)
# The 45 labelled mOSD frames (skipped without ../shared/data).
affordance_add_test(scene_osd_eval_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_osd_eval_test.cc
                    LIBS affordance_core)
affordance_add_test(scene_evaluation_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_evaluation_test.cc
                    LIBS affordance_core)
