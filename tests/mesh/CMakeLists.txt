# mesh/: assimp-backed mesh files in and out.
affordance_add_test(mesh_loader_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_loader_test.cc
                    LIBS affordance_mesh)
