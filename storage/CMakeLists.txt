# affordance_storage: the knowledge base behind one interface (storage/knowledge_store.h), on a
# SQLite file or a PostgreSQL server (libpq). Sees core, SQLite and libpq, never gRPC.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)

add_library(affordance_storage STATIC crc32.cc sqlite_handle.cc representation_codec.cc schema.cc
                                      knowledge_store.cc sqlite_store.cc store_lock.cc
                                      calibration_codec.cc stored_instance.cc postgres_locator.cc
                                      pg_connection.cc postgres_schema.cc postgres_store.cc
                                      backup_file.cc)
target_link_libraries(affordance_storage PUBLIC affordance_core PRIVATE SQLite::SQLite3
                      PkgConfig::LIBPQ affordance_warnings)
