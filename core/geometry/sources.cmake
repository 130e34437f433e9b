list(APPEND AFFORDANCE_CORE_SOURCES geometry/local_surface.cc geometry/neighbourhood_pca.cc)
