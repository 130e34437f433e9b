list(APPEND AFFORDANCE_CORE_SOURCES registration/icp.cc)
