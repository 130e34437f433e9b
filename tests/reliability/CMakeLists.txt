# Reliability suites: the real affordanced (BIN_DIR) on loopback. reliability_unit_test covers
# the pieces (authorization, metrics, HTTP endpoint, watchdog, config); the others start daemons:
# systemd notification and unit checks, security (tokens, TLS, mTLS, per-peer limits), metrics
# scrape, crash safety (>= 50 SIGKILLs), load (16 clients), graceful shutdown under load; and
# the install/package layout (install_test.sh).
find_package(SQLite3 REQUIRED)

affordance_add_test(reliability_unit_test SOURCES reliability_unit_test.cc
                    ../server/daemon_process.cc
                    LIBS affordance_daemon_support affordance_config affordance_proto
                         affordance_grpc_health_proto)

add_library(affordance_reliability_harness STATIC reliable_daemon.cc ../server/daemon_process.cc
                                                  ${PROJECT_SOURCE_DIR}/client/credentials.cc)
target_include_directories(affordance_reliability_harness PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(affordance_reliability_harness
                      PUBLIC affordance_proto affordance_grpc_health_proto
                             affordance_grpc_reflection_proto affordance_manifest affordance_core
                      PRIVATE affordance_warnings)
target_compile_definitions(affordance_reliability_harness
                           PRIVATE TEST_DATA_DIR="${AFFORDANCE_TEST_DATA_DIR}"
                                   BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

foreach(suite systemd security metrics crash load shutdown fiu)
  affordance_add_test(reliability_${suite}_test SOURCES ${suite}_test.cc
                      LIBS affordance_reliability_harness SQLite::SQLite3)
  add_dependencies(reliability_${suite}_test affordanced)
endforeach()
# The Kinect gauge after a capture replayed by Debian's fakenect (skips when it is absent).
if(NOT DEFINED AFFORDANCE_FAKENECT_LIB_DIR)
  set(AFFORDANCE_FAKENECT_LIB_DIR /usr/lib/x86_64-linux-gnu/fakenect)
endif()
target_compile_definitions(reliability_metrics_test
                           PRIVATE FAKENECT_LIB_DIR="${AFFORDANCE_FAKENECT_LIB_DIR}")

# Packaging: cmake --install into a DESTDIR, then cpack -G DEB and dpkg-deb -c (install_test.sh).
add_test(NAME reliability_install_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(reliability_install_test PROPERTIES TIMEOUT 600)
