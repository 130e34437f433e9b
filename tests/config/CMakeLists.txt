# config/: the composed validation of the daemon's configuration (no daemon needed).
find_package(yaml-cpp REQUIRED)
affordance_add_test(config_validation_test SOURCES config_validation_test.cc
                    LIBS affordance_config yaml-cpp)
target_compile_definitions(config_validation_test PRIVATE
                           PROJECT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
