#pragma once
// Safe readers for untrusted point cloud files. Every size in a header is validated against the
// payload and against ReadLimits before anything is allocated; malformed input yields
// InvalidArgument (or ResourceExhausted for limits) with a message naming the problem.
// Thread-safe (pure functions). Implemented without PCL (core/io/pcd_header.cc, pcd_reader.cc,
// ply_header.cc, ply_reader.cc, lzf.cc). Details of the contract:
//  - VIEWPOINT is validated but not applied to the points (as PCL does).
//  - Binary payload bytes after the last point are ignored; ascii lines beyond POINTS (PCD) or
//    beyond the declared elements (PLY) are rejected.
//  - rgba is stored as 0x00RRGGBB (alpha dropped); a float-packed rgb keeps its low 24 bits.
#include <cstddef>
#include <string>
#include <string_view>

#include "core/cloud.h"
#include "core/status.h"

namespace affordance::core {

struct ReadLimits {
  std::size_t max_points = 5'000'000;  // WIDTH*HEIGHT above this -> ResourceExhausted
  std::size_t max_bytes = 256u << 20;  // input (and decompressed payload) size bound
};

// PCD v0.5-0.7: DATA ascii | binary | binary_compressed; organized or not; any extra fields
// (rgb/rgba -> Cloud::rgb, label -> Cloud::label, others skipped). Requires x, y, z fields.
StatusOr<Cloud> ReadPcd(std::string_view bytes, const ReadLimits& limits = {});
// PLY: ascii, binary_little_endian, binary_big_endian; vertex element with x, y, z
// (optional red/green/blue); other elements (faces) skipped.
StatusOr<Cloud> ReadPly(std::string_view bytes, const ReadLimits& limits = {});
// Sniffs the format ("ply" magic -> PLY, else PCD).
StatusOr<Cloud> ReadCloud(std::string_view bytes, const ReadLimits& limits = {});
// Reads the file (bounded by limits.max_bytes) then ReadCloud. NotFound if it cannot be opened.
StatusOr<Cloud> ReadCloudFile(const std::string& path, const ReadLimits& limits = {});

}  // namespace affordance::core
