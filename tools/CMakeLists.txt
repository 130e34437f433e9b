# Measurement tools (not installed).
add_executable(primgeom_stats primgeom_stats.cc)
target_link_libraries(primgeom_stats PRIVATE affordance_core ${PCL_LIBRARIES} affordance_warnings)
target_include_directories(primgeom_stats SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(primgeom_stats PRIVATE ${PCL_DEFINITIONS})

# scene_validation: the raw-scene validation table, ours beside PCL's tabletop chain and LCCP
# (scripts/evaluate runs it). The PCL segmenters live here only, never in the daemon.
find_package(nlohmann_json 3 QUIET)
if(nlohmann_json_FOUND)
  add_executable(scene_validation scene_validation.cc scene_baselines.cc)
  target_link_libraries(scene_validation PRIVATE affordance_core ${PCL_LIBRARIES}
                        nlohmann_json::nlohmann_json affordance_warnings)
  target_include_directories(scene_validation PRIVATE ${PROJECT_SOURCE_DIR})
  target_include_directories(scene_validation SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(scene_validation PRIVATE ${PCL_DEFINITIONS})
endif()
