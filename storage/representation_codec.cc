#include "storage/representation_codec.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "storage/crc32.h"

namespace affordance::storage {
namespace {

constexpr int kCloudVersion = 1;
constexpr int kPrimitivesVersion = 1;
constexpr int kDescriptorVersion = 1;
constexpr std::uint32_t kLearnerStateVersion = 1;

// Smallest encodings, used to bound counts before allocating.
constexpr std::size_t kPointBytes = 12;
constexpr std::size_t kPrimitiveMinBytes = 1 + 4 + 4 + 4 + 4 + 12 + 12 + 4;
constexpr std::size_t kLabelSetMinBytes = 4 + 4;
constexpr std::size_t kLabelMinBytes = 4;

class ByteWriter {
 public:
  void U8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void U32(std::uint32_t v) {
    for (int shift = 0; shift < 32; shift += 8) U8(static_cast<std::uint8_t>(v >> shift));
  }
  void I32(std::int32_t v) { U32(static_cast<std::uint32_t>(v)); }
  void F32(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    U32(bits);
  }
  void Vec3(const Eigen::Vector3f& v) {
    F32(v.x());
    F32(v.y());
    F32(v.z());
  }
  void Count(std::size_t n) { U32(static_cast<std::uint32_t>(n)); }
  void Bytes(std::string_view bytes) { out_.append(bytes.data(), bytes.size()); }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

// Reads little-endian values; every accessor returns false instead of reading past the end.
class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  std::size_t remaining() const { return bytes_.size() - pos_; }
  bool done() const { return pos_ == bytes_.size(); }

  bool U8(std::uint8_t* v) {
    if (remaining() < 1) return false;
    *v = static_cast<std::uint8_t>(bytes_[pos_++]);
    return true;
  }
  bool U32(std::uint32_t* v) {
    if (remaining() < 4) return false;
    std::uint32_t value = 0;
    for (int i = 0; i < 4; ++i) {
      value |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes_[pos_ + i])) << (8 * i);
    }
    pos_ += 4;
    *v = value;
    return true;
  }
  bool I32(std::int32_t* v) {
    std::uint32_t bits;
    if (!U32(&bits)) return false;
    *v = static_cast<std::int32_t>(bits);
    return true;
  }
  bool F32(float* v) {
    std::uint32_t bits;
    if (!U32(&bits)) return false;
    std::memcpy(v, &bits, sizeof bits);
    return true;
  }
  bool Vec3(Eigen::Vector3f* v) { return F32(&v->x()) && F32(&v->y()) && F32(&v->z()); }
  // A count of elements of at least min_element_bytes each that must fit in what is left.
  bool Count(std::size_t min_element_bytes, std::size_t* n) {
    std::uint32_t count;
    if (!U32(&count)) return false;
    if (count > remaining() / min_element_bytes) return false;
    *n = count;
    return true;
  }
  bool Raw(void* out, std::size_t n) {
    if (remaining() < n) return false;
    std::memcpy(out, bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }
  bool Bytes(std::size_t n, std::string* out) {
    if (remaining() < n) return false;
    out->assign(bytes_.data() + pos_, n);
    pos_ += n;
    return true;
  }

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

core::Status Malformed(const char* what, std::string_view detail) {
  return core::DataLoss(std::string("malformed ") + what + " blob: " + std::string(detail));
}

core::Status CheckVersion(const char* what, int version, int known) {
  if (version > known) {
    return core::FailedPrecondition(std::string(what) + " blob format v" + std::to_string(version) +
                                    " is newer than this binary (v" + std::to_string(known) + ")");
  }
  if (version < 1) return Malformed(what, "format version " + std::to_string(version));
  return core::Status::Ok();
}

void WritePoints(const core::Points& points, ByteWriter* w) {
  w->Count(points.size());
  for (const auto& p : points) w->Vec3(p);
}

bool ReadPoints(ByteReader* r, core::Points* points) {
  std::size_t n;
  if (!r->Count(kPointBytes, &n)) return false;
  points->resize(n);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  // The wire layout is the host's: copy the block (the count was checked against the bytes).
  static_assert(sizeof(core::Point) == kPointBytes, "Eigen::Vector3f must be 3 packed floats");
  return n == 0 || r->Raw(points->data(), n * kPointBytes);
#else
  for (auto& p : *points) {
    if (!r->Vec3(&p)) return false;
  }
  return true;
#endif
}

bool ReadPrimitive(ByteReader* r, core::Primitive* primitive) {
  std::uint8_t type;
  if (!r->U8(&type) || type > static_cast<std::uint8_t>(core::PrimitiveType::kCone)) return false;
  primitive->type = static_cast<core::PrimitiveType>(type);
  std::size_t coefficients;
  if (!r->Count(4, &coefficients)) return false;
  primitive->coefficients.resize(coefficients);
  for (float& c : primitive->coefficients) {
    if (!r->F32(&c)) return false;
  }
  return r->I32(&primitive->inliers) && r->F32(&primitive->area_m2) &&
         r->F32(&primitive->volume_m3) && r->Vec3(&primitive->centroid) &&
         r->Vec3(&primitive->extent_m) && ReadPoints(r, &primitive->points);
}

}  // namespace

const char* BlobKindName(BlobKind kind) {
  switch (kind) {
    case BlobKind::kCloud:
      return "cloud";
    case BlobKind::kPrimitives:
      return "primitives";
    case BlobKind::kDescriptor:
      return "descriptor";
  }
  return "unknown";
}

bool ParseBlobKind(std::string_view name, BlobKind* kind) {
  for (BlobKind k : kAllBlobKinds) {
    if (name == BlobKindName(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

int BlobFormatVersion(BlobKind kind) {
  switch (kind) {
    case BlobKind::kCloud:
      return kCloudVersion;
    case BlobKind::kPrimitives:
      return kPrimitivesVersion;
    case BlobKind::kDescriptor:
      return kDescriptorVersion;
  }
  return 0;
}

std::string EncodeCloud(const core::Points& cloud) {
  ByteWriter w;
  WritePoints(cloud, &w);
  return w.Take();
}

std::string EncodePrimitives(const std::vector<core::Primitive>& primitives) {
  ByteWriter w;
  w.Count(primitives.size());
  for (const auto& p : primitives) {
    w.U8(static_cast<std::uint8_t>(p.type));
    w.Count(p.coefficients.size());
    for (float c : p.coefficients) w.F32(c);
    w.I32(p.inliers);
    w.F32(p.area_m2);
    w.F32(p.volume_m3);
    w.Vec3(p.centroid);
    w.Vec3(p.extent_m);
    WritePoints(p.points, &w);
  }
  return w.Take();
}

std::string EncodeDescriptor(const std::vector<float>& descriptor) {
  ByteWriter w;
  w.Count(descriptor.size());
  for (float v : descriptor) w.F32(v);
  return w.Take();
}

std::vector<EncodedBlob> EncodeRepresentation(const core::Representation& representation) {
  return {{BlobKind::kCloud, kCloudVersion, EncodeCloud(representation.cloud)},
          {BlobKind::kPrimitives, kPrimitivesVersion, EncodePrimitives(representation.primitives)},
          {BlobKind::kDescriptor, kDescriptorVersion, EncodeDescriptor(representation.descriptor)}};
}

core::StatusOr<core::Points> DecodeCloud(std::string_view bytes, int format_version) {
  AFF_RETURN_IF_ERROR(CheckVersion("cloud", format_version, kCloudVersion));
  ByteReader r(bytes);
  core::Points points;
  if (!ReadPoints(&r, &points)) return Malformed("cloud", "point count exceeds the blob");
  if (!r.done()) return Malformed("cloud", std::to_string(r.remaining()) + " trailing bytes");
  return points;
}

core::StatusOr<std::vector<core::Primitive>> DecodePrimitives(std::string_view bytes,
                                                              int format_version) {
  AFF_RETURN_IF_ERROR(CheckVersion("primitives", format_version, kPrimitivesVersion));
  ByteReader r(bytes);
  std::size_t n;
  if (!r.Count(kPrimitiveMinBytes, &n)) {
    return Malformed("primitives", "primitive count exceeds the blob");
  }
  std::vector<core::Primitive> primitives(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!ReadPrimitive(&r, &primitives[i])) {
      return Malformed("primitives", "primitive " + std::to_string(i) + " is truncated or invalid");
    }
  }
  if (!r.done()) return Malformed("primitives", std::to_string(r.remaining()) + " trailing bytes");
  return primitives;
}

core::StatusOr<std::vector<float>> DecodeDescriptor(std::string_view bytes, int format_version) {
  AFF_RETURN_IF_ERROR(CheckVersion("descriptor", format_version, kDescriptorVersion));
  ByteReader r(bytes);
  std::size_t n;
  if (!r.Count(4, &n)) return Malformed("descriptor", "length exceeds the blob");
  std::vector<float> descriptor(n);
  for (float& v : descriptor) r.F32(&v);  // cannot fail: the count was checked
  if (!r.done()) return Malformed("descriptor", std::to_string(r.remaining()) + " trailing bytes");
  return descriptor;
}

core::Status DecodeInto(BlobKind kind, std::string_view bytes, int format_version,
                        core::Representation* representation) {
  switch (kind) {
    case BlobKind::kCloud: {
      AFF_ASSIGN_OR_RETURN(auto cloud, DecodeCloud(bytes, format_version));
      representation->cloud = std::move(cloud);
      return core::Status::Ok();
    }
    case BlobKind::kPrimitives: {
      AFF_ASSIGN_OR_RETURN(auto primitives, DecodePrimitives(bytes, format_version));
      representation->primitives = std::move(primitives);
      return core::Status::Ok();
    }
    case BlobKind::kDescriptor: {
      AFF_ASSIGN_OR_RETURN(auto descriptor, DecodeDescriptor(bytes, format_version));
      representation->descriptor = std::move(descriptor);
      return core::Status::Ok();
    }
  }
  return core::Internal("unknown blob kind");
}

std::string EncodeLearnerState(const LearnerState& state) {
  ByteWriter payload;
  payload.Count(state.class_counts.size());
  for (const auto& [labels, count] : state.class_counts) {
    payload.Count(labels.size());
    for (const auto& label : labels) {
      payload.Count(label.size());
      payload.Bytes(label);
    }
    payload.I32(count);
  }
  payload.I32(state.taught);
  const std::string body = payload.Take();
  ByteWriter framed;
  framed.U32(kLearnerStateVersion);
  framed.U32(Crc32(body));
  framed.Bytes(body);
  return framed.Take();
}

core::StatusOr<LearnerState> DecodeLearnerState(std::string_view bytes) {
  ByteReader header(bytes);
  std::uint32_t version, crc;
  if (!header.U32(&version) || !header.U32(&crc)) {
    return Malformed("learner state", "shorter than its header");
  }
  const int clamped_version = static_cast<int>(std::min<std::uint32_t>(version, 1u << 30));
  AFF_RETURN_IF_ERROR(
      CheckVersion("learner state", clamped_version, static_cast<int>(kLearnerStateVersion)));
  const std::string_view body = bytes.substr(8);
  if (Crc32(body) != crc) return core::DataLoss("learner state fails its CRC32 check");
  ByteReader r(body);
  LearnerState state;
  std::size_t sets;
  if (!r.Count(kLabelSetMinBytes, &sets)) return Malformed("learner state", "bad set count");
  for (std::size_t i = 0; i < sets; ++i) {
    std::size_t labels_in_set;
    if (!r.Count(kLabelMinBytes, &labels_in_set)) {
      return Malformed("learner state", "bad label count");
    }
    std::vector<std::string> labels(labels_in_set);
    for (auto& label : labels) {
      std::size_t length;
      if (!r.Count(1, &length)) return Malformed("learner state", "bad label length");
      if (!r.Bytes(length, &label)) return Malformed("learner state", "truncated label");
    }
    std::int32_t count;
    if (!r.I32(&count)) return Malformed("learner state", "truncated count");
    state.class_counts[std::move(labels)] = count;
  }
  if (!r.I32(&state.taught)) return Malformed("learner state", "truncated");
  if (!r.done()) return Malformed("learner state", "trailing bytes");
  return state;
}

}  // namespace affordance::storage
