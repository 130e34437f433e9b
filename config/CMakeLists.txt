# affordance_config: YAML -> server::DaemonConfig (core's structs filled from a file, so the core
# stays free of YAML) and the teaching-manifest parser shared by the daemon and the CLI.
find_package(yaml-cpp REQUIRED)

add_library(affordance_manifest STATIC manifest.cc)
target_include_directories(affordance_manifest PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(affordance_manifest PRIVATE affordance_warnings)

add_library(affordance_config STATIC config_loader.cc)
target_link_libraries(affordance_config PUBLIC affordance_core affordance_manifest
                      PRIVATE yaml-cpp affordance_warnings)
