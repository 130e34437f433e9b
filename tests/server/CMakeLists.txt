# Daemon tests. server_unit_test: config, manifests, status mapping, upload decoding.
# daemon_test: starts the real affordanced (BIN_DIR) on a free loopback port and drives it with a
# gRPC client and the real `affordance` CLI.
find_package(nlohmann_json REQUIRED)

# The one daemon harness (daemon_process.h) of every suite that starts affordanced: processes,
# environment, signals, channels with TLS and tokens (client/credentials.cc), the CLI.
add_library(affordance_daemon_harness STATIC daemon_process.cc
                                             ${PROJECT_SOURCE_DIR}/client/credentials.cc)
target_include_directories(affordance_daemon_harness PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(affordance_daemon_harness
                      PUBLIC affordance_proto affordance_grpc_health_proto affordance_core
                      PRIVATE affordance_warnings)
target_compile_definitions(affordance_daemon_harness
                           PRIVATE TEST_DATA_DIR="${AFFORDANCE_TEST_DATA_DIR}"
                                   BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# The docs/CLI.md example shapes (json_doc.h) for the suites that compare answers with them,
# compiled once.
add_library(affordance_test_json_doc STATIC json_doc.cc)
target_link_libraries(affordance_test_json_doc
                      PUBLIC nlohmann_json::nlohmann_json affordance_daemon_harness
                      PRIVATE affordance_warnings)

affordance_add_test(server_unit_test SOURCES server_unit_test.cc
                    LIBS affordance_server affordance_config)

# HealthService on an in-process gRPC server over loopback.
affordance_add_test(health_service_test SOURCES health_service_test.cc LIBS affordance_server)

affordance_add_test(daemon_test SOURCES daemon_test.cc
                    LIBS affordance_daemon_harness affordance_proto affordance_grpc_health_proto
                         affordance_grpc_reflection_proto affordance_manifest affordance_core
                         nlohmann_json::nlohmann_json)
add_dependencies(daemon_test affordanced affordance)

# ClassifyScene and Capture on the real daemon (fakenect replay for the Kinect path).
if(NOT DEFINED AFFORDANCE_FAKENECT_LIB_DIR)
  set(AFFORDANCE_FAKENECT_LIB_DIR /usr/lib/x86_64-linux-gnu/fakenect)
endif()
affordance_add_test(scene_daemon_test SOURCES scene_daemon_test.cc
                    LIBS affordance_test_json_doc affordance_daemon_harness affordance_proto affordance_grpc_health_proto affordance_manifest
                         affordance_core nlohmann_json::nlohmann_json)
target_compile_definitions(scene_daemon_test PRIVATE
                           FAKENECT_LIB_DIR="${AFFORDANCE_FAKENECT_LIB_DIR}")
add_dependencies(scene_daemon_test affordanced affordance)

# KinectCamera (lazy open, retry, serialisation, averaging) and the scene/capture config.
affordance_add_test(scene_server_unit_test SOURCES kinect_camera_test.cc scene_config_test.cc
                    LIBS affordance_server affordance_config)

# Classify / Teach with several views of one object (fused by registration) on the real daemon.
affordance_add_test(view_daemon_test SOURCES view_daemon_test.cc
                    LIBS affordance_daemon_harness affordance_proto affordance_grpc_health_proto affordance_manifest
                         affordance_core nlohmann_json::nlohmann_json)
add_dependencies(view_daemon_test affordanced affordance)

# Teaching from a mesh file (rendered views with their provenance) on the real daemon.
affordance_add_test(mesh_daemon_test SOURCES mesh_daemon_test.cc
                    LIBS affordance_daemon_harness affordance_proto affordance_grpc_health_proto affordance_manifest
                         affordance_core nlohmann_json::nlohmann_json)
add_dependencies(mesh_daemon_test affordanced affordance)
# Open-set answers (unknown, calibrated confidence, persisted calibration) on the real daemon.
affordance_add_test(open_set_daemon_test SOURCES open_set_daemon_test.cc
                    LIBS affordance_daemon_harness affordance_proto affordance_grpc_health_proto affordance_manifest
                         affordance_core nlohmann_json::nlohmann_json)
add_dependencies(open_set_daemon_test affordanced affordance)
# The CLI and the daemon's command line as a user meets them (real binaries; docs/CLI.md).
affordance_add_test(cli_test SOURCES cli_test.cc
                                      ${PROJECT_SOURCE_DIR}/client/server_address.cc
                    LIBS affordance_test_json_doc affordance_daemon_harness affordance_proto affordance_grpc_health_proto affordance_manifest
                         nlohmann_json::nlohmann_json)
add_dependencies(cli_test affordanced affordance)
# export --as-taught against the taught files, read back by PCL (the reference).
find_package(SQLite3 REQUIRED)
affordance_add_test(cli_export_test SOURCES cli_export_test.cc
                    LIBS affordance_daemon_harness ${AFFORDANCE_PCL_TEST_LIBS} SQLite::SQLite3
                         nlohmann_json::nlohmann_json)
target_include_directories(cli_export_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(cli_export_test PRIVATE ${PCL_DEFINITIONS})
add_dependencies(cli_export_test affordanced affordance)
# eval in every mode: --json and --report, the misclassified thumbnails (no daemon).
affordance_add_test(cli_eval_test SOURCES cli_eval_test.cc
                    LIBS affordance_test_json_doc affordance_daemon_harness affordance_drawing nlohmann_json::nlohmann_json)
add_dependencies(cli_eval_test affordance)

# Two real daemons on one real PostgreSQL 15 server (tests/storage/postgres_server.h): sharing,
# a daemon killed mid-import, the server stopped and started again.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
affordance_add_test(fleet_test SOURCES fleet_test.cc
                                       ${PROJECT_SOURCE_DIR}/tests/storage/postgres_server.cc
                    LIBS affordance_daemon_harness affordance_proto affordance_grpc_health_proto affordance_core
                         PkgConfig::LIBPQ)
add_dependencies(fleet_test affordanced)
