#pragma once
// PLY header ("ply" ... "end_header"): formats, elements, scalar and list properties, validated
// before the body is read (x/y/z presence and types, counts against ReadLimits and payload size).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/io/scalar.h"
#include "core/status.h"

namespace affordance::core::io {

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct PlyProperty {
  std::string name;
  ScalarType type;  // the item type for lists
  bool is_list = false;
  ScalarType count_type;  // lists only: integer type of the length prefix
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  std::size_t min_binary_bytes = 0;  // one instance with every list empty
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  int vertex = -1;  // index of the "vertex" element
  // Property indices within the vertex element; x, y, z present (float or double, not lists).
  int x = -1, y = -1, z = -1;
  int red = -1, green = -1, blue = -1;  // all three (uchar) or none
  std::size_t body_offset = 0;          // first byte after "end_header\n"
};

StatusOr<PlyHeader> ParsePlyHeader(std::string_view bytes, const ReadLimits& limits);

}  // namespace affordance::core::io
