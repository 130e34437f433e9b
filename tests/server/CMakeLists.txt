# Daemon tests. server_unit_test: config, manifests, status mapping, upload decoding.
# daemon_test: starts the real affordanced (BIN_DIR) on a free loopback port and drives it with a
# gRPC client and the real `affordance` CLI.
find_package(nlohmann_json REQUIRED)

affordance_add_test(server_unit_test SOURCES server_unit_test.cc
                    LIBS affordance_server affordance_config)

affordance_add_test(daemon_test SOURCES daemon_test.cc daemon_process.cc
                    LIBS affordance_proto affordance_grpc_health_proto
                         affordance_grpc_reflection_proto affordance_manifest affordance_core
                         nlohmann_json::nlohmann_json)
add_dependencies(daemon_test affordanced affordance)
