affordance_add_test(kdtree_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/kdtree_test.cc
                    LIBS affordance_core)
