# Storage suites: real SQLite files in a temporary directory, and a real PostgreSQL 15 server
# started by the suite itself (tests/storage/postgres_server.h; skipped when not installed).
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)  # zlib's crc32 is the reference for storage/crc32
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)

affordance_add_test(storage_test
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/crc32_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/representation_codec_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/knowledge_store_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/knowledge_store_corruption_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/knowledge_store_failure_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/knowledge_store_backup_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/knowledge_store_crash_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/calibration_codec_test.cc
  LIBS affordance_storage SQLite::SQLite3 ZLIB::ZLIB)

# The shared suite (each test on SQLite and on PostgreSQL), the PostgreSQL-only tests and the
# migrate command: one ctest test, so one test server (initdb + start, ~2 s) for all of them.
affordance_add_test(store_suite_test ONE_PROCESS
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/store_suite_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/store_deferred_clouds_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/store_change_window_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/postgres_tls_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/postgres_store_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/migrate_test.cc
          ${CMAKE_CURRENT_SOURCE_DIR}/postgres_server.cc
  LIBS affordance_storage affordance_admin SQLite::SQLite3 PkgConfig::LIBPQ)

# Not a test: prints commit latency and LoadAll time (see its --help).
add_executable(knowledge_store_measure ${CMAKE_CURRENT_SOURCE_DIR}/knowledge_store_measure.cc)
target_link_libraries(knowledge_store_measure PRIVATE affordance_storage affordance_warnings)
set_target_properties(knowledge_store_measure PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                         ${CMAKE_BINARY_DIR}/tests)
