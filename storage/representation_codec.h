#pragma once
// The on-disk encoding of a core::Representation and of the learner state: small versioned
// little-endian binary formats (independent of the host's byte order and struct layout).
//
// Cloud v1:       u32 n, then n x (f32 x, f32 y, f32 z).
// Primitives v1:  u32 n, then n x { u8 type, u32 c, c x f32 coefficient, i32 inliers,
//                 f32 area_m2, f32 volume_m3, 3 x f32 centroid, 3 x f32 extent_m,
//                 u32 p, p x (3 x f32) points }.
// Descriptor v1:  u32 n, then n x f32.
// Learner state:  u32 format version (1), u32 CRC32 of the payload, payload = u32 n, then
//                 n x { u32 l, l x (u32 length, bytes) label, i32 count }, i32 taught.
// The kd-tree is not stored: Representation::BuildIndex rebuilds it (core::Learner does so
// lazily, on the instance's first use by a similarity that reads it).
//
// Decoders never trust a stored count: every count is checked against the bytes left before
// anything is allocated, trailing bytes are an error, and any malformed input yields DataLoss
// (FailedPrecondition for a format version newer than this binary knows).
#include <string>
#include <string_view>
#include <vector>

#include "core/pipeline/representation.h"
#include "core/status.h"
#include "storage/knowledge_store.h"

namespace affordance::storage {

// The representations table's `kind` column.
enum class BlobKind { kCloud, kPrimitives, kDescriptor };
inline constexpr BlobKind kAllBlobKinds[] = {BlobKind::kCloud, BlobKind::kPrimitives,
                                             BlobKind::kDescriptor};
const char* BlobKindName(BlobKind kind);  // "cloud", "primitives", "descriptor"
bool ParseBlobKind(std::string_view name, BlobKind* kind);

// The format version each encoder writes.
int BlobFormatVersion(BlobKind kind);

struct EncodedBlob {
  BlobKind kind;
  int format_version;
  std::string bytes;
};

std::string EncodeCloud(const core::Points& cloud);
std::string EncodePrimitives(const std::vector<core::Primitive>& primitives);
std::string EncodeDescriptor(const std::vector<float>& descriptor);
// The three blobs of a representation, in kAllBlobKinds order.
std::vector<EncodedBlob> EncodeRepresentation(const core::Representation& representation);

core::StatusOr<core::Points> DecodeCloud(std::string_view bytes, int format_version);
core::StatusOr<std::vector<core::Primitive>> DecodePrimitives(std::string_view bytes,
                                                              int format_version);
core::StatusOr<std::vector<float>> DecodeDescriptor(std::string_view bytes, int format_version);
// The point count of a cloud blob of `blob_bytes` bytes, without its data (a v1 cloud is its
// count and 12 bytes a point); DataLoss when no cloud has that size.
core::StatusOr<std::size_t> CloudPointsOfSize(std::int64_t blob_bytes, int format_version);
// Decodes one blob into the matching member of `representation`.
core::Status DecodeInto(BlobKind kind, std::string_view bytes, int format_version,
                        core::Representation* representation);

std::string EncodeLearnerState(const LearnerState& state);
core::StatusOr<LearnerState> DecodeLearnerState(std::string_view bytes);

}  // namespace affordance::storage
