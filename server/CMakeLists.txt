# affordance_server: the affordance.v1 gRPC adapter over the engine (library, for tests);
# affordanced: the daemon binary. systemd integration (sd_notify, watchdog, journal) needs
# libsystemd.
find_package(gRPC CONFIG REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

# Authorization, metrics and systemd pieces: small and free of the service, for unit tests.
add_library(affordance_daemon_support STATIC auth.cc metrics.cc metrics_http.cc status_mapping.cc
                                             metrics_interceptor.cc notify.cc tls_credentials.cc
                                             peer_name.cc connection_gate.cc)
target_link_libraries(affordance_daemon_support
                      PUBLIC affordance_config affordance_core gRPC::grpc++ PkgConfig::LIBSYSTEMD
                      PRIVATE spdlog::spdlog affordance_warnings)

add_library(affordance_server STATIC cloud_decode.cc proto_convert.cc
                                     engine_messages.cc health_service.cc affordance_service.cc review_handlers.cc
                                     kinect_camera.cc request_clouds.cc retry_hints.cc view_upload.cc daemon.cc startup_check.cc
                                     content_hash.cc)
target_link_libraries(affordance_server
                      PUBLIC affordance_engine affordance_proto affordance_config affordance_storage
                             affordance_core
                             affordance_daemon_support affordance_grpc_health_proto
                             affordance_capture
                             gRPC::grpc++ gRPC::grpc++_reflection spdlog::spdlog
                      PRIVATE affordance_warnings)
target_compile_definitions(affordance_server PRIVATE AFFORDANCE_VERSION="${PROJECT_VERSION}")

find_package(SQLite3 REQUIRED)
add_executable(affordanced main.cc)
target_link_libraries(affordanced PRIVATE affordance_server affordance_config affordance_buildinfo
                      CLI11::CLI11 SQLite::SQLite3 PkgConfig::LIBSYSTEMD affordance_warnings)
