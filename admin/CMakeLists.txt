# affordance-admin: offline maintenance of a knowledge base file (storage only, no daemon).
find_package(CLI11 CONFIG REQUIRED)
add_executable(affordance-admin main.cc verify.cc)
target_link_libraries(affordance-admin PRIVATE affordance_storage affordance_core CLI11::CLI11
                                               affordance_warnings)
