list(APPEND AFFORDANCE_CORE_SOURCES descriptor/shape_descriptor.cc)
