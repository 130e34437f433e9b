// ReadPly: header (ply_header.cc), then every element in order. Binary bodies are walked with a
// bounds-checked cursor (lists skipped by their length prefix); ascii bodies hold one instance per
// line and every token is parsed strictly, skipped or not.
#include <string>
#include <vector>

#include "core/io/cloud_reader.h"
#include "core/io/ply_header.h"
#include "core/io/scalar.h"
#include "core/io/text_scan.h"

namespace affordance::core {
namespace {

using io::PlyElement;
using io::PlyHeader;
using io::PlyProperty;

Status Bad(const std::string& what) { return InvalidArgument("PLY: " + what); }

std::string Where(const PlyElement& e, std::uint64_t instance) {
  return "element '" + e.name + "' " + std::to_string(instance);
}

// Where each vertex property goes: 0..2 = x,y,z; 3..5 = red,green,blue; -1 = skipped.
std::vector<int> VertexRoles(const PlyHeader& h) {
  std::vector<int> roles(h.elements[h.vertex].properties.size(), -1);
  const int indices[6] = {h.x, h.y, h.z, h.red, h.green, h.blue};
  for (int r = 0; r < 6; ++r) {
    if (indices[r] >= 0) roles[indices[r]] = r;
  }
  return roles;
}

void Assign(int role, const io::ScalarValue& v, std::size_t i, Cloud* cloud) {
  if (role < 0) return;
  if (role < 3) {
    cloud->points[i][role] = static_cast<float>(v.number);
  } else {
    const int shift = 16 - 8 * (role - 3);  // red, green, blue -> 0x00RRGGBB
    cloud->rgb[i] |= static_cast<std::uint32_t>(v.bits & 0xff) << shift;
  }
}

class BinaryCursor {
 public:
  BinaryCursor(std::string_view body, bool big_endian) : body_(body), big_endian_(big_endian) {}
  bool Read(io::ScalarType t, io::ScalarValue* v) {
    if (body_.size() - pos_ < t.size) return false;
    *v = io::LoadScalar(body_.data() + pos_, t, big_endian_);
    pos_ += t.size;
    return true;
  }
  bool Skip(std::uint64_t bytes) {
    if (bytes > body_.size() - pos_) return false;
    pos_ += static_cast<std::size_t>(bytes);
    return true;
  }

 private:
  std::string_view body_;
  bool big_endian_;
  std::size_t pos_ = 0;
};

Status ReadBinaryBody(const PlyHeader& h, std::string_view body, Cloud* cloud) {
  BinaryCursor cursor(body, h.format == io::PlyFormat::kBinaryBigEndian);
  const std::vector<int> roles = VertexRoles(h);
  for (int ei = 0; ei < static_cast<int>(h.elements.size()); ++ei) {
    const PlyElement& e = h.elements[ei];
    if (e.properties.empty()) continue;
    const bool is_vertex = ei == h.vertex;
    for (std::uint64_t n = 0; n < e.count; ++n) {
      for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
        const PlyProperty& p = e.properties[pi];
        io::ScalarValue v;
        if (p.is_list) {
          if (!cursor.Read(p.count_type, &v)) return Bad("truncated data in " + Where(e, n));
          if (v.integer < 0) return Bad("negative list length in " + Where(e, n));
          std::uint64_t bytes;
          if (!io::CheckedMul(static_cast<std::uint64_t>(v.integer), p.type.size, &bytes) ||
              !cursor.Skip(bytes)) {
            return Bad("truncated list '" + p.name + "' in " + Where(e, n));
          }
          continue;
        }
        if (!cursor.Read(p.type, &v)) return Bad("truncated data in " + Where(e, n));
        if (is_vertex) Assign(roles[pi], v, n, cloud);
      }
    }
  }
  return Status::Ok();
}

Status ReadAsciiBody(const PlyHeader& h, std::string_view body, Cloud* cloud) {
  const std::vector<int> roles = VertexRoles(h);
  std::vector<std::string_view> tokens;
  std::size_t pos = 0;
  auto next_nonblank = [&]() -> bool {
    while (pos < body.size()) {
      io::SplitTokens(io::NextLine(body, &pos), &tokens);
      if (!tokens.empty()) return true;
    }
    return false;
  };
  for (int ei = 0; ei < static_cast<int>(h.elements.size()); ++ei) {
    const PlyElement& e = h.elements[ei];
    if (e.properties.empty()) continue;
    const bool is_vertex = ei == h.vertex;
    for (std::uint64_t n = 0; n < e.count; ++n) {
      if (!next_nonblank()) return Bad("truncated data: missing " + Where(e, n));
      std::size_t t = 0;
      for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
        const PlyProperty& p = e.properties[pi];
        io::ScalarValue v;
        std::uint64_t items = 1;
        if (p.is_list) {
          if (t >= tokens.size()) return Bad("missing values in " + Where(e, n));
          if (!io::ParseScalar(tokens[t], p.count_type, &v) || v.integer < 0) {
            return Bad("invalid list length " + io::Quote(tokens[t]) + " in " + Where(e, n));
          }
          ++t;
          items = static_cast<std::uint64_t>(v.integer);
        }
        if (items > tokens.size() - t) return Bad("missing values in " + Where(e, n));
        for (std::uint64_t k = 0; k < items; ++k, ++t) {
          if (!io::ParseScalar(tokens[t], p.type, &v)) {
            return Bad("invalid value " + io::Quote(tokens[t]) + " for property '" + p.name +
                       "' in " + Where(e, n));
          }
          if (is_vertex && !p.is_list) Assign(roles[pi], v, n, cloud);
        }
      }
      if (t != tokens.size()) {
        return Bad(Where(e, n) + " has " + std::to_string(tokens.size()) + " values, expected " +
                   std::to_string(t));
      }
    }
  }
  if (next_nonblank()) return Bad("ascii data has more lines than its elements declare");
  return Status::Ok();
}

}  // namespace

StatusOr<Cloud> ReadPly(std::string_view bytes, const ReadLimits& limits) {
  AFF_ASSIGN_OR_RETURN(const PlyHeader h, io::ParsePlyHeader(bytes, limits));
  const std::size_t vertices = static_cast<std::size_t>(h.elements[h.vertex].count);
  Cloud cloud;
  cloud.width = static_cast<std::uint32_t>(vertices);  // <= max_points (checked)
  cloud.height = 1;
  cloud.points.resize(vertices);
  if (h.red >= 0) cloud.rgb.assign(vertices, 0);
  const std::string_view body = bytes.substr(h.body_offset);
  AFF_RETURN_IF_ERROR(h.format == io::PlyFormat::kAscii ? ReadAsciiBody(h, body, &cloud)
                                                        : ReadBinaryBody(h, body, &cloud));
  return cloud;
}

}  // namespace affordance::core
