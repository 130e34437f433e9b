affordance_add_test(learner_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/learner_test.cc
                    LIBS affordance_core)
