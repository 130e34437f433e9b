#include "core/io/ply_header.h"

#include <array>
#include <utility>

#include "core/io/text_scan.h"

namespace affordance::core::io {
namespace {

constexpr std::size_t kMaxElements = 64;
constexpr std::size_t kMaxProperties = 1024;  // per element

Status Bad(const std::string& what) { return InvalidArgument("PLY: " + what); }

bool ParseTypeName(std::string_view name, ScalarType* t) {
  struct Entry {
    std::string_view name;
    ScalarType type;
  };
  static constexpr std::array<Entry, 16> kTypes = {{
      {"char", {ScalarKind::kSigned, 1}},
      {"int8", {ScalarKind::kSigned, 1}},
      {"uchar", {ScalarKind::kUnsigned, 1}},
      {"uint8", {ScalarKind::kUnsigned, 1}},
      {"short", {ScalarKind::kSigned, 2}},
      {"int16", {ScalarKind::kSigned, 2}},
      {"ushort", {ScalarKind::kUnsigned, 2}},
      {"uint16", {ScalarKind::kUnsigned, 2}},
      {"int", {ScalarKind::kSigned, 4}},
      {"int32", {ScalarKind::kSigned, 4}},
      {"uint", {ScalarKind::kUnsigned, 4}},
      {"uint32", {ScalarKind::kUnsigned, 4}},
      {"float", {ScalarKind::kFloat, 4}},
      {"float32", {ScalarKind::kFloat, 4}},
      {"double", {ScalarKind::kFloat, 8}},
      {"float64", {ScalarKind::kFloat, 8}},
  }};
  for (const Entry& e : kTypes) {
    if (e.name == name) {
      *t = e.type;
      return true;
    }
  }
  return false;
}

Status ParseProperty(const std::vector<std::string_view>& t, PlyElement* element) {
  PlyProperty p;
  if (t.size() >= 2 && t[1] == "list") {
    if (t.size() != 5) return Bad("property list needs a count type, an item type and a name");
    if (!ParseTypeName(t[2], &p.count_type)) return Bad("unknown property type " + Quote(t[2]));
    if (!IsInteger(p.count_type))
      return Bad("list count type " + Quote(t[2]) + " is not an integer");
    if (!ParseTypeName(t[3], &p.type)) return Bad("unknown property type " + Quote(t[3]));
    p.is_list = true;
    p.name = std::string(t[4]);
  } else {
    if (t.size() != 3) return Bad("property needs a type and a name");
    if (!ParseTypeName(t[1], &p.type)) return Bad("unknown property type " + Quote(t[1]));
    p.name = std::string(t[2]);
  }
  for (const PlyProperty& other : element->properties) {
    if (other.name == p.name) return Bad("duplicate property '" + p.name + "'");
  }
  if (element->properties.size() >= kMaxProperties) return Bad("too many properties");
  element->min_binary_bytes += p.is_list ? p.count_type.size : p.type.size;
  element->properties.push_back(std::move(p));
  return Status::Ok();
}

Status ResolveVertex(const ReadLimits& limits, PlyHeader* h) {
  for (int i = 0; i < static_cast<int>(h->elements.size()); ++i) {
    if (h->elements[i].name == "vertex") {
      if (h->vertex >= 0) return Bad("duplicate element 'vertex'");
      h->vertex = i;
    }
  }
  if (h->vertex < 0) return Bad("no element 'vertex'");
  const PlyElement& v = h->elements[h->vertex];
  if (v.count > limits.max_points) {
    return ResourceExhausted("PLY: " + std::to_string(v.count) + " vertices exceed the limit of " +
                             std::to_string(limits.max_points));
  }
  if (v.count > 0xffffffffu) return Bad("vertex count exceeds 2^32-1");
  std::array<std::pair<const char*, int*>, 6> roles = {{{"x", &h->x},
                                                        {"y", &h->y},
                                                        {"z", &h->z},
                                                        {"red", &h->red},
                                                        {"green", &h->green},
                                                        {"blue", &h->blue}}};
  for (int i = 0; i < static_cast<int>(v.properties.size()); ++i) {
    for (auto& [name, index] : roles) {
      if (v.properties[i].name == name) *index = i;
    }
  }
  for (int r = 0; r < 3; ++r) {
    const auto [name, index] = roles[r];
    if (*index < 0) return Bad(std::string("vertex has no property '") + name + "'");
    const PlyProperty& p = v.properties[*index];
    if (p.is_list || p.type.kind != ScalarKind::kFloat) {
      return Bad(std::string("vertex property '") + name + "' must be float or double");
    }
  }
  const int colors = (h->red >= 0) + (h->green >= 0) + (h->blue >= 0);
  if (colors != 0 && colors != 3) return Bad("vertex colour needs all of red, green and blue");
  for (int r = 3; r < 6 && colors == 3; ++r) {
    const PlyProperty& p = v.properties[*roles[r].second];
    if (p.is_list || p.type.kind != ScalarKind::kUnsigned || p.type.size != 1) {
      return Bad(std::string("vertex property '") + roles[r].first + "' must be uchar");
    }
  }
  return Status::Ok();
}

// Every instance takes at least min_binary_bytes (binary) or two characters per property (ascii):
// counts that cannot fit in the payload are rejected before anything is allocated.
Status CheckCountsFit(const PlyHeader& h, std::size_t body_size) {
  std::uint64_t total = 0;
  for (const PlyElement& e : h.elements) {
    const std::uint64_t per_instance =
        h.format == PlyFormat::kAscii ? 2 * e.properties.size() : e.min_binary_bytes;
    std::uint64_t bytes;
    if (!CheckedMul(e.count, per_instance, &bytes) || !CheckedAdd(total, bytes, &total) ||
        total > body_size + 1) {
      return Bad("truncated data: element '" + e.name + "' count " + std::to_string(e.count) +
                 " does not fit in the " + std::to_string(body_size) + " bytes after the header");
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<PlyHeader> ParsePlyHeader(std::string_view bytes, const ReadLimits& limits) {
  if (bytes.size() > limits.max_bytes) {
    return ResourceExhausted("PLY: input of " + std::to_string(bytes.size()) +
                             " bytes exceeds the limit of " + std::to_string(limits.max_bytes));
  }
  std::size_t pos = 0;
  if (NextLine(bytes, &pos) != "ply") return Bad("missing 'ply' magic line");
  PlyHeader h;
  bool has_format = false, ended = false;
  std::vector<std::string_view> t;
  while (!ended) {
    if (pos >= bytes.size()) return Bad("header has no end_header line");
    SplitTokens(NextLine(bytes, &pos), &t);
    if (t.empty()) continue;
    const std::string_view key = t[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      ended = true;
    } else if (key == "format") {
      if (has_format) return Bad("duplicate format line");
      has_format = true;
      if (t.size() != 3) return Bad("format needs a type and a version");
      if (t[1] == "ascii") {
        h.format = PlyFormat::kAscii;
      } else if (t[1] == "binary_little_endian") {
        h.format = PlyFormat::kBinaryLittleEndian;
      } else if (t[1] == "binary_big_endian") {
        h.format = PlyFormat::kBinaryBigEndian;
      } else {
        return Bad("unknown format " + Quote(t[1]));
      }
      if (t[2] != "1.0") return Bad("unsupported version " + Quote(t[2]));
    } else if (key == "element") {
      if (t.size() != 3) return Bad("element needs a name and a count");
      if (h.elements.size() >= kMaxElements) return Bad("too many elements");
      PlyElement e;
      e.name = std::string(t[1]);
      if (!ParseUnsigned(t[2], &e.count)) {
        return Bad("element '" + e.name + "' count " + Quote(t[2]) +
                   " is not a non-negative integer");
      }
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) return Bad("property before any element");
      AFF_RETURN_IF_ERROR(ParseProperty(t, &h.elements.back()));
    } else {
      return Bad("unknown header line " + Quote(key));
    }
  }
  if (!has_format) return Bad("missing format line");
  h.body_offset = pos;
  AFF_RETURN_IF_ERROR(ResolveVertex(limits, &h));
  AFF_RETURN_IF_ERROR(CheckCountsFit(h, bytes.size() - pos));
  return h;
}

}  // namespace affordance::core::io
