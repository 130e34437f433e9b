list(APPEND AFFORDANCE_CORE_SOURCES similarity/similarity.cc)
