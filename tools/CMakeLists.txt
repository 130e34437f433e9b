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
# Box and cylinder models for teaching from meshes (scripts/evaluate).
add_executable(primitive_meshes primitive_meshes.cc)
target_link_libraries(primitive_meshes PRIVATE affordance_mesh affordance_warnings)

# Rendered views beside the real objects: density, noise, extents, descriptors (scripts/evaluate).
add_executable(mesh_vs_real mesh_vs_real.cc)
target_link_libraries(mesh_vs_real PRIVATE affordance_mesh affordance_warnings)
add_executable(foreign_views foreign_views.cc)
target_link_libraries(foreign_views PRIVATE affordance_core affordance_warnings)
