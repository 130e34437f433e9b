#include "core/io/pcd_header.h"

#include <array>
#include <optional>

#include "core/io/text_scan.h"

namespace affordance::core::io {
namespace {

constexpr std::size_t kMaxFields = 1024;
constexpr std::uint64_t kMaxCount = 1 << 20;  // values of one field per point

using Tokens = std::vector<std::string_view>;

Status Bad(const std::string& what) { return InvalidArgument("PCD: " + what); }

// Raw header entries as read, before cross-validation.
struct RawHeader {
  std::optional<Tokens> fields, sizes, types, counts;
  std::optional<std::uint64_t> width, height, points;
  bool has_version = false, has_viewpoint = false;
  std::optional<PcdData> data;
};

Status ParseSingleUnsigned(const Tokens& t, const char* key, std::optional<std::uint64_t>* out) {
  if (out->has_value()) return Bad(std::string("duplicate ") + key);
  if (t.size() != 2) return Bad(std::string(key) + " needs exactly one value");
  std::uint64_t v;
  if (!ParseUnsigned(t[1], &v)) {
    return Bad(std::string(key) + " " + Quote(t[1]) + " is not a non-negative integer");
  }
  *out = v;
  return Status::Ok();
}

Status StoreList(const Tokens& t, const char* key, std::optional<Tokens>* out) {
  if (out->has_value()) return Bad(std::string("duplicate ") + key);
  if (t.size() < 2) return Bad(std::string(key) + " has no entries");
  if (t.size() - 1 > kMaxFields) return Bad(std::string(key) + " has too many entries");
  *out = Tokens(t.begin() + 1, t.end());
  return Status::Ok();
}

Status ParseLine(const Tokens& t, RawHeader* raw) {
  const std::string_view key = t[0];
  if (key == "VERSION") {
    if (raw->has_version) return Bad("duplicate VERSION");
    raw->has_version = true;
    static constexpr std::array<std::string_view, 6> kVersions = {"0.5", ".5",  "0.6",
                                                                  ".6",  "0.7", ".7"};
    if (t.size() != 2) return Bad("VERSION needs exactly one value");
    for (std::string_view v : kVersions) {
      if (t[1] == v) return Status::Ok();
    }
    return Bad("unsupported VERSION " + Quote(t[1]));
  }
  if (key == "FIELDS" || key == "COLUMNS") return StoreList(t, "FIELDS", &raw->fields);
  if (key == "SIZE") return StoreList(t, "SIZE", &raw->sizes);
  if (key == "TYPE") return StoreList(t, "TYPE", &raw->types);
  if (key == "COUNT") return StoreList(t, "COUNT", &raw->counts);
  if (key == "WIDTH") return ParseSingleUnsigned(t, "WIDTH", &raw->width);
  if (key == "HEIGHT") return ParseSingleUnsigned(t, "HEIGHT", &raw->height);
  if (key == "POINTS") return ParseSingleUnsigned(t, "POINTS", &raw->points);
  if (key == "VIEWPOINT") {
    // Parsed for validity only: like PCL, the sensor pose does not transform the points.
    if (raw->has_viewpoint) return Bad("duplicate VIEWPOINT");
    raw->has_viewpoint = true;
    if (t.size() != 8) return Bad("VIEWPOINT needs 7 values (tx ty tz qw qx qy qz)");
    for (std::size_t i = 1; i < t.size(); ++i) {
      double v;
      if (!ParseDouble(t[i], &v)) return Bad("VIEWPOINT value " + Quote(t[i]) + " is not a number");
    }
    return Status::Ok();
  }
  if (key == "DATA") {
    if (t.size() != 2) return Bad("DATA needs exactly one value");
    if (t[1] == "ascii") {
      raw->data = PcdData::kAscii;
    } else if (t[1] == "binary") {
      raw->data = PcdData::kBinary;
    } else if (t[1] == "binary_compressed") {
      raw->data = PcdData::kBinaryCompressed;
    } else {
      return Bad("unknown DATA encoding " + Quote(t[1]) +
                 " (expected ascii, binary or binary_compressed)");
    }
    return Status::Ok();
  }
  return Bad("unknown header keyword " + Quote(key));
}

Status ParseFieldType(std::string_view type, std::string_view size_token, PcdField* f) {
  std::uint64_t size;
  if (!ParseUnsigned(size_token, &size)) {
    return Bad("SIZE " + Quote(size_token) + " of field '" + f->name + "' is not an integer");
  }
  if (size == 0) return Bad("field '" + f->name + "' has zero size");
  if (type.size() != 1 || (type[0] != 'F' && type[0] != 'U' && type[0] != 'I')) {
    return Bad("unknown field TYPE " + Quote(type) + " of field '" + f->name +
               "' (expected F, U or I)");
  }
  const bool is_float = type[0] == 'F';
  const bool valid_size =
      is_float ? (size == 4 || size == 8) : (size == 1 || size == 2 || size == 4 || size == 8);
  if (!valid_size) {
    return Bad("unsupported SIZE " + std::to_string(size) + " for TYPE " + std::string(type) +
               " of field '" + f->name + "'");
  }
  f->type.kind = is_float ? ScalarKind::kFloat
                          : (type[0] == 'U' ? ScalarKind::kUnsigned : ScalarKind::kSigned);
  f->type.size = static_cast<std::uint8_t>(size);
  return Status::Ok();
}

Status BuildFields(const RawHeader& raw, PcdHeader* h) {
  if (!raw.fields) return Bad("missing FIELDS");
  if (!raw.sizes) return Bad("missing SIZE");
  if (!raw.types) return Bad("missing TYPE");
  const std::size_t n = raw.fields->size();
  auto check_len = [n](const Tokens& list, const char* key) {
    return list.size() == n ? Status::Ok()
                            : Bad(std::string(key) + " has " + std::to_string(list.size()) +
                                  " entries but FIELDS has " + std::to_string(n));
  };
  AFF_RETURN_IF_ERROR(check_len(*raw.sizes, "SIZE"));
  AFF_RETURN_IF_ERROR(check_len(*raw.types, "TYPE"));
  if (raw.counts) AFF_RETURN_IF_ERROR(check_len(*raw.counts, "COUNT"));

  h->fields.resize(n);
  std::size_t offset = 0, values = 0;
  for (std::size_t i = 0; i < n; ++i) {
    PcdField& f = h->fields[i];
    f.name = std::string((*raw.fields)[i]);
    AFF_RETURN_IF_ERROR(ParseFieldType((*raw.types)[i], (*raw.sizes)[i], &f));
    std::uint64_t count = 1;
    if (raw.counts && !ParseUnsigned((*raw.counts)[i], &count)) {
      return Bad("COUNT " + Quote((*raw.counts)[i]) + " of field '" + f.name +
                 "' is not an integer");
    }
    if (count == 0 || count > kMaxCount) {
      return Bad("COUNT " + std::to_string(count) + " of field '" + f.name + "' is out of range");
    }
    f.count = static_cast<std::uint32_t>(count);
    f.bytes = f.type.size * f.count;  // <= 8 * 2^20, no overflow
    f.offset = offset;
    f.first_value = values;
    offset += f.bytes;  // <= 1024 * 8 * 2^20, no overflow
    values += f.count;
    for (std::size_t j = 0; j < i; ++j) {
      if (f.name != "_" && h->fields[j].name == f.name)
        return Bad("duplicate field '" + f.name + "'");
    }
  }
  h->point_step = offset;
  h->values_per_point = values;

  for (int i = 0; i < static_cast<int>(n); ++i) {
    const std::string& name = h->fields[i].name;
    if (name == "x") h->x = i;
    if (name == "y") h->y = i;
    if (name == "z") h->z = i;
    if ((name == "rgb" || name == "rgba") && h->color < 0) h->color = i;
    if (name == "label") h->label = i;
  }
  for (const auto& [index, name] : {std::pair{h->x, "x"}, {h->y, "y"}, {h->z, "z"}}) {
    if (index < 0) return Bad(std::string("missing field '") + name + "'");
    const PcdField& f = h->fields[index];
    if (f.type.kind != ScalarKind::kFloat || f.count != 1) {
      return Bad("field '" + f.name + "' must be F 4 or F 8 with COUNT 1");
    }
  }
  if (h->color >= 0) {
    const PcdField& f = h->fields[h->color];
    if (f.type.size != 4 || f.count != 1) {
      return Bad("field '" + f.name + "' must have SIZE 4 and COUNT 1");
    }
  }
  if (h->label >= 0) {
    const PcdField& f = h->fields[h->label];
    if (!IsInteger(f.type) || f.type.size > 4 || f.count != 1) {
      return Bad("field 'label' must be U or I of SIZE <= 4 with COUNT 1");
    }
  }
  return Status::Ok();
}

Status BuildDimensions(const RawHeader& raw, const ReadLimits& limits, PcdHeader* h) {
  if (!raw.width && !raw.points) return Bad("missing WIDTH");
  // v0.5 files may omit WIDTH/HEIGHT (unorganized) or POINTS (== WIDTH*HEIGHT).
  const std::uint64_t width = raw.width ? *raw.width : *raw.points;
  const std::uint64_t height = raw.height ? *raw.height : 1;
  constexpr std::uint64_t kMaxDim = 0xffffffffu;
  if (width > kMaxDim) return Bad("WIDTH (" + std::to_string(width) + ") exceeds 2^32-1");
  if (height > kMaxDim) return Bad("HEIGHT (" + std::to_string(height) + ") exceeds 2^32-1");
  if (height == 0) return Bad("HEIGHT must be at least 1");
  const std::uint64_t product = width * height;  // both < 2^32: no overflow
  if (raw.points && *raw.points != product) {
    return Bad("WIDTH*HEIGHT (" + std::to_string(width) + "*" + std::to_string(height) + " = " +
               std::to_string(product) + ") != POINTS (" + std::to_string(*raw.points) + ")");
  }
  if (product > limits.max_points) {
    return ResourceExhausted("PCD: " + std::to_string(product) + " points exceed the limit of " +
                             std::to_string(limits.max_points));
  }
  std::uint64_t payload;
  if (!CheckedMul(product, h->point_step, &payload) || payload > limits.max_bytes) {
    return ResourceExhausted("PCD: " + std::to_string(product) + " points of " +
                             std::to_string(h->point_step) + " bytes exceed the byte limit of " +
                             std::to_string(limits.max_bytes));
  }
  h->width = static_cast<std::uint32_t>(width);
  h->height = static_cast<std::uint32_t>(height);
  h->points = static_cast<std::size_t>(product);
  return Status::Ok();
}

}  // namespace

StatusOr<PcdHeader> ParsePcdHeader(std::string_view bytes, const ReadLimits& limits) {
  if (bytes.empty()) return Bad("empty input");
  if (bytes.size() > limits.max_bytes) {
    return ResourceExhausted("PCD: input of " + std::to_string(bytes.size()) +
                             " bytes exceeds the limit of " + std::to_string(limits.max_bytes));
  }
  RawHeader raw;
  Tokens tokens;
  std::size_t pos = 0;
  while (!raw.data) {
    if (pos >= bytes.size()) return Bad("header has no DATA line");
    const std::string_view line = NextLine(bytes, &pos);
    SplitTokens(line, &tokens);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    AFF_RETURN_IF_ERROR(ParseLine(tokens, &raw));
  }
  PcdHeader h;
  h.data = *raw.data;
  h.data_offset = pos;
  AFF_RETURN_IF_ERROR(BuildFields(raw, &h));
  AFF_RETURN_IF_ERROR(BuildDimensions(raw, limits, &h));
  return h;
}

}  // namespace affordance::core::io
