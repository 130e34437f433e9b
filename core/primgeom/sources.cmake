list(APPEND AFFORDANCE_CORE_SOURCES
     primgeom/primitive.cc
     primgeom/primgeom.cc
    
     primgeom/shape_model.cc
     primgeom/plane_model.cc
     primgeom/sphere_model.cc
     primgeom/cylinder_model.cc
     primgeom/cone_model.cc
     primgeom/ransac.cc
     primgeom/shape_stats.cc
     primgeom/type_selection.cc
     primgeom/convex_hull.cc
     primgeom/hull_2d.cc
     primgeom/hull_3d.cc)
