# Measurement tools (not installed).
add_executable(primgeom_stats primgeom_stats.cc)
target_link_libraries(primgeom_stats PRIVATE affordance_core ${PCL_LIBRARIES} affordance_warnings)
target_include_directories(primgeom_stats SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(primgeom_stats PRIVATE ${PCL_DEFINITIONS})

# Box and cylinder models for teaching from meshes (scripts/evaluate).
add_executable(primitive_meshes primitive_meshes.cc)
target_link_libraries(primitive_meshes PRIVATE affordance_mesh affordance_warnings)

# Rendered views beside the real objects: density, noise, extents, descriptors (scripts/evaluate).
add_executable(mesh_vs_real mesh_vs_real.cc)
target_link_libraries(mesh_vs_real PRIVATE affordance_mesh affordance_warnings)
