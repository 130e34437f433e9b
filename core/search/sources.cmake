list(APPEND AFFORDANCE_CORE_SOURCES search/kdtree.cc search/normals.cc search/euclidean_clusters.cc
     search/radius_neighbours.cc)
