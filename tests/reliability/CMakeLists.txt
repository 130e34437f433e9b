# Reliability suites: the real affordanced (BIN_DIR) on loopback. reliability_unit_test covers
# the pieces (authorization, metrics, HTTP endpoint, watchdog, config); the others start daemons:
# systemd notification and unit checks, security (tokens, TLS, mTLS, per-peer limits), metrics
# scrape, crash safety (>= 50 SIGKILLs), load (16 clients), graceful shutdown under load; and
# the install/package layout (install_test.sh).
find_package(SQLite3 REQUIRED)
# The soak's peak-RSS bound: the Release daemon stays far below 1 GiB; ASan's shadow memory and
# quarantine multiply it.
if(AFFORDANCE_SANITIZE)
  set(AFFORDANCE_SOAK_RSS_BOUND_MB 4096)
else()
  set(AFFORDANCE_SOAK_RSS_BOUND_MB 1024)
endif()

affordance_add_test(reliability_unit_test SOURCES reliability_unit_test.cc
                    LIBS affordance_reliability_harness affordance_daemon_support affordance_config affordance_proto
                         affordance_grpc_health_proto)

add_library(affordance_reliability_harness STATIC reliability_helpers.cc)
target_include_directories(affordance_reliability_harness PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(affordance_reliability_harness
                      PUBLIC affordance_daemon_harness affordance_proto affordance_grpc_health_proto
                             affordance_grpc_reflection_proto affordance_manifest affordance_core
                      PRIVATE affordance_warnings)
target_compile_definitions(affordance_reliability_harness
                           PRIVATE TEST_DATA_DIR="${AFFORDANCE_TEST_DATA_DIR}"
                                   BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

foreach(suite systemd security metrics crash load shutdown fiu hostile)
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
target_compile_definitions(reliability_hostile_test PRIVATE BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(reliability_hostile_test affordance affordance-admin)

# Packaging: cmake --install into a DESTDIR, then cpack -G DEB and dpkg-deb -c (install_test.sh).
add_test(NAME reliability_install_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(reliability_install_test PROPERTIES TIMEOUT 600)

# The hostile soak (scripts/soak runs it for 5 minutes; ctest for 20 s).
add_executable(affordance_soak soak.cc)
target_link_libraries(affordance_soak PRIVATE affordance_reliability_harness affordance_warnings)
add_dependencies(affordance_soak affordanced)
# Alone (RUN_SERIAL) and with a 10 s probe deadline: a listener that stops accepting fails every
# probe, while a busy shared machine must not fail one.
add_test(NAME reliability_soak_test
         COMMAND affordance_soak --seconds 20 --rss-bound-mb ${AFFORDANCE_SOAK_RSS_BOUND_MB}
                 --probe-deadline-s 10)
set_tests_properties(reliability_soak_test PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
