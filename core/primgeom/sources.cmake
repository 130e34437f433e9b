list(APPEND AFFORDANCE_CORE_SOURCES primgeom/primitive.cc primgeom/primgeom.cc)
