list(APPEND AFFORDANCE_CORE_SOURCES search/kdtree.cc search/normals.cc)
