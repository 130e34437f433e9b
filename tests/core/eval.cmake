affordance_add_test(sensor_model_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sensor_model_test.cc
                    LIBS affordance_core)
affordance_add_test(furniture_evaluation_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/furniture_evaluation_test.cc
                    LIBS affordance_core)
affordance_add_test(self_views_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/self_views_test.cc
                    LIBS affordance_core)
