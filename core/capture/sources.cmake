list(APPEND AFFORDANCE_CORE_SOURCES capture/depth_to_cloud.cc capture/pnm.cc
     capture/replay_source.cc)
