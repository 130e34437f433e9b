# The CLI's pieces that need no daemon: the mapping of gRPC answers onto core::Status.
affordance_add_test(client_unit_test
                    SOURCES grpc_status_test.cc ${PROJECT_SOURCE_DIR}/client/grpc_status.cc
                    LIBS affordance_core affordance_proto)
target_include_directories(client_unit_test PRIVATE ${PROJECT_SOURCE_DIR})
