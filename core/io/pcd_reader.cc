// ReadPcd: header (pcd_header.cc), then one of three body decoders. binary stores points row-wise
// (array of structures); binary_compressed stores LZF(column-wise fields: all x, then all y, ...)
// behind two uint32 sizes; ascii has one line of values per point.
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/io/lzf.h"
#include "core/io/pcd_header.h"
#include "core/io/scalar.h"
#include "core/io/text_scan.h"

namespace affordance::core {
namespace {

using io::PcdField;
using io::PcdHeader;

constexpr std::uint32_t kRgbMask = 0x00ffffffu;

Status Bad(const std::string& what) { return InvalidArgument("PCD: " + what); }

// Allocates the output once the header and payload sizes are known to be consistent.
Cloud MakeCloud(const PcdHeader& h) {
  Cloud cloud;
  cloud.width = h.width;
  cloud.height = h.height;
  cloud.points.resize(h.points);
  if (h.color >= 0) cloud.rgb.resize(h.points);
  if (h.label >= 0) cloud.label.resize(h.points);
  return cloud;
}

// Decodes one coordinate of every point from `base` + i * stride (little-endian).
void DecodeCoordinate(const char* base, std::size_t stride, io::ScalarType type, int axis,
                      Points* points) {
  const std::size_t n = points->size();
  if (io::IsFloat32(type)) {
    for (std::size_t i = 0; i < n; ++i) std::memcpy(&(*points)[i][axis], base + i * stride, 4);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      double v;
      std::memcpy(&v, base + i * stride, 8);
      (*points)[i][axis] = static_cast<float>(v);
    }
  }
}

// The low 32 bits of every point's field, masked; a 4-byte field is copied as it is stored.
void DecodeUint32(const char* base, std::size_t stride, io::ScalarType type, std::uint32_t mask,
                  std::vector<std::uint32_t>* out) {
  if (type.size == 4) {
    for (std::size_t i = 0; i < out->size(); ++i) {
      std::uint32_t bits;
      std::memcpy(&bits, base + i * stride, 4);
      (*out)[i] = bits & mask;
    }
    return;
  }
  for (std::size_t i = 0; i < out->size(); ++i) {
    const io::ScalarValue v = io::LoadScalar(base + i * stride, type, /*big_endian=*/false);
    (*out)[i] = static_cast<std::uint32_t>(v.bits) & mask;
  }
}

// Field f of point i lives at base(f) + i * stride(f): row-wise for binary, column-wise for
// (decompressed) binary_compressed.
template <typename BaseOf, typename StrideOf>
Cloud DecodeBinaryLayout(const PcdHeader& h, BaseOf base_of, StrideOf stride_of) {
  Cloud cloud = MakeCloud(h);
  const int axes[3] = {h.x, h.y, h.z};
  for (int axis = 0; axis < 3; ++axis) {
    const PcdField& f = h.fields[axes[axis]];
    DecodeCoordinate(base_of(f), stride_of(f), f.type, axis, &cloud.points);
  }
  if (h.color >= 0) {
    const PcdField& f = h.fields[h.color];
    DecodeUint32(base_of(f), stride_of(f), f.type, kRgbMask, &cloud.rgb);
  }
  if (h.label >= 0) {
    const PcdField& f = h.fields[h.label];
    const io::ScalarType t = f.type;
    if (io::IsInteger(t) && t.size == 4) {  // its value is its bits (signed: two's complement)
      DecodeUint32(base_of(f), stride_of(f), t, 0xffffffffu, &cloud.label);
      return cloud;
    }
    for (std::size_t i = 0; i < h.points; ++i) {
      const io::ScalarValue v = io::LoadScalar(base_of(f) + i * stride_of(f), t, false);
      cloud.label[i] = static_cast<std::uint32_t>(v.integer);
    }
  }
  return cloud;
}

StatusOr<Cloud> DecodeBinary(const PcdHeader& h, std::string_view payload) {
  const std::size_t need = h.points * h.point_step;  // bounded by ParsePcdHeader
  if (payload.size() < need) {
    return Bad("truncated binary data: need " + std::to_string(need) + " bytes, have " +
               std::to_string(payload.size()));
  }
  const char* data = payload.data();
  return DecodeBinaryLayout(
      h, [&](const PcdField& f) { return data + f.offset; },
      [&](const PcdField&) { return h.point_step; });
}

StatusOr<Cloud> DecodeCompressed(const PcdHeader& h, std::string_view payload,
                                 const ReadLimits& limits) {
  if (payload.size() < 8) {
    return Bad("truncated binary_compressed data: " + std::to_string(payload.size()) +
               " bytes, need 8 for compressed_size and uncompressed_size");
  }
  std::uint32_t compressed_size, uncompressed_size;
  std::memcpy(&compressed_size, payload.data(), 4);
  std::memcpy(&uncompressed_size, payload.data() + 4, 4);
  const std::size_t need = h.points * h.point_step;
  if (uncompressed_size > limits.max_bytes) {
    return ResourceExhausted("PCD: uncompressed_size (" + std::to_string(uncompressed_size) +
                             ") exceeds the byte limit of " + std::to_string(limits.max_bytes));
  }
  if (uncompressed_size != need) {
    return Bad("uncompressed_size (" + std::to_string(uncompressed_size) +
               ") != WIDTH*HEIGHT*point_step (" + std::to_string(need) + ")");
  }
  const std::string_view compressed = payload.substr(8);
  if (compressed_size > compressed.size()) {
    return Bad("truncated binary_compressed data: compressed_size " +
               std::to_string(compressed_size) + " but only " + std::to_string(compressed.size()) +
               " bytes follow");
  }
  if (need > 0 && compressed_size == 0) return Bad("compressed_size is 0 for a non-empty cloud");
  // Allocate only what the bytes actually sent can expand to: a bomb declaring millions of points
  // in a few bytes is refused before any allocation.
  if (uncompressed_size / io::kLzfMaxExpansion > compressed_size) {
    return Bad("uncompressed_size (" + std::to_string(uncompressed_size) + ") is more than " +
               std::to_string(io::kLzfMaxExpansion) + " times compressed_size (" +
               std::to_string(compressed_size) + "), beyond what LZF can expand to");
  }
  // Not zeroed: LzfDecompress writes every byte up to what it returns, and that must be need.
  const std::unique_ptr<char[]> columns(new char[need]);
  StatusOr<std::size_t> written =
      io::LzfDecompress(compressed.substr(0, compressed_size), columns.get(), need);
  if (!written.ok()) return Bad("corrupt binary_compressed data: " + written.status().message());
  if (*written != need) {
    return Bad("binary_compressed data decompressed to " + std::to_string(*written) +
               " bytes, expected " + std::to_string(need));
  }
  const char* data = columns.get();
  return DecodeBinaryLayout(
      h, [&](const PcdField& f) { return data + h.points * f.offset; },
      [&](const PcdField& f) { return f.bytes; });
}

bool IsAllDigits(std::string_view token) {
  if (token.empty()) return false;
  for (char c : token) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

// A float rgb in ascii is written by PCL as the uint32 of its bits; older writers print the float.
bool ParseAsciiColor(std::string_view token, const PcdField& f, std::uint32_t* rgb) {
  io::ScalarValue v;
  if (f.type.kind == io::ScalarKind::kFloat && IsAllDigits(token)) {
    if (!io::ParseScalar(token, {io::ScalarKind::kUnsigned, 4}, &v)) return false;
  } else if (!io::ParseScalar(token, f.type, &v)) {
    return false;
  }
  *rgb = static_cast<std::uint32_t>(v.bits) & kRgbMask;
  return true;
}

StatusOr<Cloud> DecodeAscii(const PcdHeader& h, std::string_view payload) {
  // Each point needs values_per_point tokens of >= 1 character plus a separator: reject absurd
  // POINTS for a short payload before allocating.
  std::uint64_t min_bytes;
  if (io::CheckedMul(h.points, 2 * h.values_per_point, &min_bytes) && min_bytes > 0 &&
      payload.size() + 1 < min_bytes) {
    return Bad("truncated ascii data: " + std::to_string(h.points) + " points need at least " +
               std::to_string(min_bytes - 1) + " bytes, have " + std::to_string(payload.size()));
  }
  Cloud cloud = MakeCloud(h);
  std::vector<std::string_view> tokens;
  tokens.reserve(h.values_per_point);
  std::size_t pos = 0;
  std::size_t point = 0;
  while (pos < payload.size()) {
    const std::string_view line = io::NextLine(payload, &pos);
    io::SplitTokens(line, &tokens);
    if (tokens.empty()) continue;
    if (point == h.points)
      return Bad("ascii data has more lines than POINTS (" + std::to_string(h.points) + ")");
    if (tokens.size() != h.values_per_point) {
      return Bad("ascii point " + std::to_string(point) + " has " + std::to_string(tokens.size()) +
                 " values, expected " + std::to_string(h.values_per_point));
    }
    for (int fi = 0; fi < static_cast<int>(h.fields.size()); ++fi) {
      const PcdField& f = h.fields[fi];
      for (std::uint32_t c = 0; c < f.count; ++c) {
        const std::string_view token = tokens[f.first_value + c];
        io::ScalarValue v;
        bool ok;
        if (fi == h.color) {
          ok = ParseAsciiColor(token, f, &cloud.rgb[point]);
        } else {
          ok = io::ParseScalar(token, f.type, &v);
        }
        if (!ok) {
          return Bad("ascii point " + std::to_string(point) + ": invalid value " +
                     io::Quote(token) + " for field '" + f.name + "'");
        }
        if (fi == h.x) cloud.points[point].x() = static_cast<float>(v.number);
        if (fi == h.y) cloud.points[point].y() = static_cast<float>(v.number);
        if (fi == h.z) cloud.points[point].z() = static_cast<float>(v.number);
        if (fi == h.label) cloud.label[point] = static_cast<std::uint32_t>(v.integer);
      }
    }
    ++point;
  }
  if (point != h.points) {
    return Bad("truncated ascii data: " + std::to_string(point) + " of " +
               std::to_string(h.points) + " points");
  }
  return cloud;
}

}  // namespace

StatusOr<Cloud> ReadPcd(std::string_view bytes, const ReadLimits& limits) {
  AFF_ASSIGN_OR_RETURN(PcdHeader header, io::ParsePcdHeader(bytes, limits));
  const std::string_view payload = bytes.substr(header.data_offset);
  switch (header.data) {
    case io::PcdData::kAscii:
      return DecodeAscii(header, payload);
    case io::PcdData::kBinary:
      return DecodeBinary(header, payload);
    case io::PcdData::kBinaryCompressed:
      return DecodeCompressed(header, payload, limits);
  }
  return Internal("PCD: unhandled DATA encoding");
}

}  // namespace affordance::core
