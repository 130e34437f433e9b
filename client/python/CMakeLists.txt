# The Python client: stubs generated from proto/affordance/v1/affordance.proto with protoc and
# Debian's grpc_python_plugin (protobuf-compiler-grpc) into <build>/python, next to the
# hand-written package affordance_client/ (python3-grpcio, python3-protobuf). The ctest
# python_client_test runs the example against the real daemon.
find_package(Protobuf REQUIRED)
find_program(AFFORDANCE_GRPC_PYTHON_PLUGIN grpc_python_plugin)
find_program(AFFORDANCE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT AFFORDANCE_GRPC_PYTHON_PLUGIN OR NOT AFFORDANCE_PYTHON3)
  message(STATUS "Python client stubs skipped (needs grpc_python_plugin and /usr/bin/python3)")
  return()
endif()
set(AFFORDANCE_PYTHON_OUT ${CMAKE_BINARY_DIR}/python)
set(proto_root ${PROJECT_SOURCE_DIR}/proto)
set(stubs ${AFFORDANCE_PYTHON_OUT}/affordance/v1/affordance_pb2.py
          ${AFFORDANCE_PYTHON_OUT}/affordance/v1/affordance_pb2_grpc.py)
add_custom_command(
  OUTPUT ${stubs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${AFFORDANCE_PYTHON_OUT}
  COMMAND protobuf::protoc -I ${proto_root} --python_out=${AFFORDANCE_PYTHON_OUT}
          --grpc_python_out=${AFFORDANCE_PYTHON_OUT}
          --plugin=protoc-gen-grpc_python=${AFFORDANCE_GRPC_PYTHON_PLUGIN}
          ${proto_root}/affordance/v1/affordance.proto
  DEPENDS ${proto_root}/affordance/v1/affordance.proto
  COMMENT "Generating Python stubs for affordance/v1/affordance.proto")
add_custom_target(affordance_python_stubs ALL DEPENDS ${stubs})

if(AFFORDANCE_BUILD_TESTS)
  add_test(NAME python_client_test
           COMMAND ${AFFORDANCE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_client.py)
  set_tests_properties(
    python_client_test
    PROPERTIES TIMEOUT 120
               ENVIRONMENT
               "PYTHONPATH=${AFFORDANCE_PYTHON_OUT}:${CMAKE_CURRENT_SOURCE_DIR};BIN_DIR=${CMAKE_RUNTIME_OUTPUT_DIRECTORY};TEST_DATA_DIR=${AFFORDANCE_TEST_DATA_DIR}")
endif()
