affordance_add_test(scene_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_extract_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/scene_metrics_test.cc
                    LIBS affordance_core)
# The 45 labelled mOSD frames (skipped without ../shared/data).
affordance_add_test(scene_osd_eval_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_osd_eval_test.cc
                    LIBS affordance_core)
affordance_add_test(scene_evaluation_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_evaluation_test.cc
                    LIBS affordance_core)
# Stacked, touching and occluded objects in ray-cast organized frames (ground truth by construction).
affordance_add_test(scene_clutter_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_clutter_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/scene_containment_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/scene_depth_edges_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/scene_occlusion_bend_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/scene_support_contact_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/scene_rim_merge_test.cc
                            ${CMAKE_CURRENT_SOURCE_DIR}/scene_ray_bulge_test.cc
                    LIBS affordance_core)
# Regression guard on the 25 held-out mOSD validation frames (skipped without ../shared/data).
affordance_add_test(scene_validation_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_validation_test.cc
                    LIBS affordance_core)
# The scene's voxel grid and its radix sort, exact against std::sort.
affordance_add_test(scene_voxel_grid_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_voxel_grid_test.cc
                    LIBS affordance_core)
# Unorganized frames put back on their pixel grid (a real mOSD frame, skipped without ../shared/data).
affordance_add_test(scene_image_reprojection_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_image_reprojection_test.cc
                    LIBS affordance_core)
# The support hull against the analytic polygon of its points.
affordance_add_test(scene_support_hull_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scene_support_hull_test.cc
                    LIBS affordance_core)
# Sorting a scene object's pixel indices by a bitmap, against std::sort.
affordance_add_test(sort_indices_test
                    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sort_indices_test.cc
                    LIBS affordance_core)
