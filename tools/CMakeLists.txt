# Measurement tools (not installed).
add_executable(primgeom_stats primgeom_stats.cc)
target_link_libraries(primgeom_stats PRIVATE affordance_core ${PCL_LIBRARIES} affordance_warnings)
target_include_directories(primgeom_stats SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(primgeom_stats PRIVATE ${PCL_DEFINITIONS})

add_executable(foreign_views foreign_views.cc)
target_link_libraries(foreign_views PRIVATE affordance_core affordance_warnings)
