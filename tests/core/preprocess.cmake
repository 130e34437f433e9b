affordance_add_test(preprocess_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/preprocess_test.cc
                    LIBS ${AFFORDANCE_PCL_TEST_LIBS})
target_include_directories(preprocess_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
