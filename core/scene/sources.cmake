list(APPEND AFFORDANCE_CORE_SOURCES scene/scene.cc scene/voxel_grid.cc scene/plane_ransac.cc
     scene/support_hull.cc scene/convex_segments.cc scene/depth_edges.cc
     scene/occlusion_merge.cc scene/containment_merge.cc scene/support_contact.cc
     scene/segmentation_metrics.cc)
list(APPEND AFFORDANCE_CORE_SOURCES scene/image_reprojection.cc)
list(APPEND AFFORDANCE_CORE_SOURCES scene/rim_merge.cc scene/ray_bulge.cc)
