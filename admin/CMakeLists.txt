# affordance-admin: offline maintenance of a knowledge base (storage only, no daemon): verify,
# migrate. The commands are a library so the storage suites can test them.
find_package(CLI11 CONFIG REQUIRED)
add_library(affordance_admin STATIC verify.cc migrate.cc)
target_link_libraries(affordance_admin PUBLIC affordance_storage affordance_core
                      PRIVATE affordance_warnings)
add_executable(affordance-admin main.cc)
target_link_libraries(affordance-admin PRIVATE affordance_admin CLI11::CLI11 affordance_warnings)
