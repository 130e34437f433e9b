list(APPEND AFFORDANCE_CORE_SOURCES pipeline/pipeline.cc)
