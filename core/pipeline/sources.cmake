list(APPEND AFFORDANCE_CORE_SOURCES pipeline/pipeline.cc pipeline/object_isolation.cc
     pipeline/surface_split.cc pipeline/crop_border.cc pipeline/large_object_profile.cc)
