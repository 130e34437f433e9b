list(APPEND AFFORDANCE_CORE_SOURCES registration/icp.cc registration/rigid_fit.cc)
list(APPEND AFFORDANCE_CORE_SOURCES registration/overlap_icp.cc)
