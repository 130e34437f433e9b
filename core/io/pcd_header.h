#pragma once
// PCD v0.5-0.7 header: parsed and fully validated (field table, sizes, counts, limits) before any
// payload is touched, so the body decoders can trust every size in it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/io/scalar.h"
#include "core/status.h"

namespace affordance::core::io {

enum class PcdData { kAscii, kBinary, kBinaryCompressed };

struct PcdField {
  std::string name;  // "_" marks padding
  ScalarType type;
  std::uint32_t count = 1;      // values per point
  std::size_t offset = 0;       // bytes before this field in one point (binary row layout)
  std::size_t bytes = 0;        // size * count
  std::size_t first_value = 0;  // index of its first value in an ascii line
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint32_t width = 0;
  std::uint32_t height = 1;
  std::size_t points = 0;            // == width * height
  std::size_t point_step = 0;        // bytes per point, sum of field bytes
  std::size_t values_per_point = 0;  // sum of counts (ascii tokens per line)
  PcdData data = PcdData::kAscii;
  std::size_t data_offset = 0;  // first payload byte, just after the DATA line
  // Indices into fields; x, y, z always present (F 4 or F 8, COUNT 1); -1 when absent.
  int x = -1, y = -1, z = -1, color = -1, label = -1;
};

// Limits: WIDTH*HEIGHT > max_points or a payload larger than max_bytes -> ResourceExhausted;
// anything malformed -> InvalidArgument "PCD: ...".
StatusOr<PcdHeader> ParsePcdHeader(std::string_view bytes, const ReadLimits& limits);

}  // namespace affordance::core::io
