list(APPEND AFFORDANCE_CORE_SOURCES io/text_scan.cc io/scalar.cc io/lzf.cc io/pcd_header.cc
     io/pcd_reader.cc io/ply_header.cc io/ply_reader.cc io/cloud_reader.cc io/pcd_writer.cc io/csv_table.cc io/manifest.cc)
