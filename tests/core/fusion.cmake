affordance_add_test(view_fusion_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/view_fusion_test.cc
                    LIBS affordance_core)
