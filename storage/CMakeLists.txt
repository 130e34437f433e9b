# affordance_storage: the knowledge base on disk (SQLite). Sees core and SQLite, never gRPC.
find_package(SQLite3 REQUIRED)

add_library(affordance_storage STATIC crc32.cc sqlite_handle.cc representation_codec.cc schema.cc
                                      knowledge_store.cc store_lock.cc calibration_codec.cc)
target_link_libraries(affordance_storage PUBLIC affordance_core PRIVATE SQLite::SQLite3
                      affordance_warnings)
