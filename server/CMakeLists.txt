# affordance_server: the affordance.v1 service over core + storage (library, for tests);
# affordanced: the daemon binary.
find_package(gRPC CONFIG REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

add_library(affordance_server STATIC status_mapping.cc cloud_decode.cc describe_timed.cc
                                     proto_convert.cc request_log.cc affordance_service.cc
                                     daemon.cc)
target_link_libraries(affordance_server
                      PUBLIC affordance_proto affordance_config affordance_storage affordance_core
                             gRPC::grpc++ gRPC::grpc++_reflection spdlog::spdlog
                      PRIVATE affordance_warnings)
target_compile_definitions(affordance_server PRIVATE AFFORDANCE_VERSION="${PROJECT_VERSION}")

add_executable(affordanced main.cc)
target_link_libraries(affordanced PRIVATE affordance_server affordance_config CLI11::CLI11
                      affordance_warnings)
