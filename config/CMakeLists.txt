# affordance_config: YAML -> server::DaemonConfig (core's structs filled from a file, so the core
# stays free of YAML) and the teaching-manifest names shared by the daemon and the CLI.
find_package(yaml-cpp REQUIRED)

# The manifest reader is the core's (config/manifest.h names it for the daemon and the CLI).
add_library(affordance_manifest INTERFACE)
target_link_libraries(affordance_manifest INTERFACE affordance_core)

add_library(affordance_config STATIC config_loader.cc daemon_config.cc)
target_link_libraries(affordance_config PUBLIC affordance_core affordance_manifest
                      PRIVATE yaml-cpp affordance_warnings)
