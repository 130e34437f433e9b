list(APPEND AFFORDANCE_CORE_SOURCES fusion/view_fusion.cc)
