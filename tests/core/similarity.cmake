affordance_add_test(similarity_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/primgeom_score_test.cc
                    ${CMAKE_CURRENT_SOURCE_DIR}/descriptor_test.cc LIBS affordance_core)
