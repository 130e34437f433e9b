affordance_add_test(learner_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/learner_test.cc
                    LIBS affordance_core)
# Lazy kd-trees against eager building on the real osd_sample objects (needs the pipeline).
affordance_add_test(learner_lazy_index_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/learner_lazy_index_test.cc
                    LIBS affordance_core)
# Open-set rejection, calibrated confidence and their measures on synthetic descriptor bases.
affordance_add_test(open_set_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/open_set_test.cc
                    LIBS affordance_core)
# The descriptor matrix against DescriptorDistance, the shortlist against a brute-force ranking.
affordance_add_test(descriptor_matrix_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/descriptor_matrix_test.cc
                    LIBS affordance_core)
