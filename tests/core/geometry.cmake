affordance_add_test(neighbourhood_pca_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/neighbourhood_pca_test.cc
                    LIBS affordance_core)
