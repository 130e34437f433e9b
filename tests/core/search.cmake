affordance_add_test(kdtree_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/kdtree_test.cc
                    LIBS affordance_core)
# All points' radius neighbourhoods at once, exact against KdTree::Radius (a validation frame's
# voxels too, skipped without ../shared/data).
affordance_add_test(radius_neighbours_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/radius_neighbours_test.cc
                    LIBS affordance_core)
