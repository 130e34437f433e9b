list(APPEND AFFORDANCE_CORE_SOURCES io/pcd_reader.cc io/ply_reader.cc io/cloud_reader.cc
     io/pcd_writer.cc)
