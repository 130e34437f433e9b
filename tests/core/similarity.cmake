affordance_add_test(similarity_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/primgeom_score_test.cc
                    ${CMAKE_CURRENT_SOURCE_DIR}/descriptor_test.cc LIBS affordance_core)
# The pair memo of `eval`: scored once per ordered pair; a cross-validation answers as without it.
affordance_add_test(similarity_memo_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/similarity_memo_test.cc LIBS affordance_core)
