# affordance_proto: the affordance.v1 messages and gRPC stubs, generated at build time.
# affordance_grpc_health_proto: stubs of the standard grpc.health.v1 service (the daemon serves
# it with server/health_service; the CLI and tests call it).
# affordance_grpc_reflection_proto: client stubs of grpc.reflection.v1alpha, for tests only (the
# daemon links gRPC::grpc++_reflection, which carries its own copy).
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

set(AFFORDANCE_GRPC_PROTO_DIR /usr/share/grpc-proto CACHE PATH
    "Root of the grpc-proto files (grpc/health/v1/health.proto)")
set(AFFORDANCE_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${AFFORDANCE_PROTO_OUT})

# The project's own protos (under this directory): protobuf_generate + grpc_cpp_plugin.
function(affordance_grpc_library target proto_file)
  add_library(${target} STATIC ${proto_file})
  protobuf_generate(TARGET ${target} LANGUAGE cpp PROTOC_OUT_DIR ${AFFORDANCE_PROTO_OUT})
  protobuf_generate(TARGET ${target} LANGUAGE grpc PROTOC_OUT_DIR ${AFFORDANCE_PROTO_OUT}
                    GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
                    PLUGIN "protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>")
  target_include_directories(${target} PUBLIC ${AFFORDANCE_PROTO_OUT})
  target_link_libraries(${target} PUBLIC protobuf::libprotobuf gRPC::grpc++)
endfunction()

# Protos installed elsewhere (grpc-proto): protobuf_generate only handles files below the
# current source directory, so protoc is called directly.
function(affordance_external_grpc_library target root proto_file)
  string(REGEX REPLACE "\\.proto$" "" stem ${proto_file})
  set(outputs ${AFFORDANCE_PROTO_OUT}/${stem}.pb.h ${AFFORDANCE_PROTO_OUT}/${stem}.pb.cc
              ${AFFORDANCE_PROTO_OUT}/${stem}.grpc.pb.h ${AFFORDANCE_PROTO_OUT}/${stem}.grpc.pb.cc)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND protobuf::protoc -I ${root} --cpp_out=${AFFORDANCE_PROTO_OUT}
            --grpc_out=${AFFORDANCE_PROTO_OUT}
            --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin> ${root}/${proto_file}
    DEPENDS ${root}/${proto_file} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "Generating C++ stubs for ${proto_file}")
  add_library(${target} STATIC ${outputs})
  target_include_directories(${target} PUBLIC ${AFFORDANCE_PROTO_OUT})
  target_link_libraries(${target} PUBLIC protobuf::libprotobuf gRPC::grpc++)
endfunction()

affordance_grpc_library(affordance_proto affordance/v1/affordance.proto)
affordance_external_grpc_library(affordance_grpc_health_proto ${AFFORDANCE_GRPC_PROTO_DIR}
                                 grpc/health/v1/health.proto)
affordance_external_grpc_library(affordance_grpc_reflection_proto ${AFFORDANCE_GRPC_PROTO_DIR}
                                 grpc/reflection/v1alpha/reflection.proto)
