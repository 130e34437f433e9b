# affordance_mesh: mesh files in and out through assimp (OBJ, STL, PLY with faces, OFF, glTF, ...)
# as core::TriangleMesh; the core renders them (core/virtual_sensor) without seeing assimp.
find_package(assimp REQUIRED)
add_library(affordance_mesh STATIC declared_counts.cc mesh_loader.cc mesh_writer.cc)
target_link_libraries(affordance_mesh PUBLIC affordance_core PRIVATE assimp::assimp
                      affordance_warnings)
