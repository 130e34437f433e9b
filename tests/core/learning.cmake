affordance_add_test(learner_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/learner_test.cc
                    LIBS affordance_core)
# Lazy kd-trees against eager building on the real osd_sample objects (needs the pipeline).
affordance_add_test(learner_lazy_index_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/learner_lazy_index_test.cc
                    LIBS affordance_core)
