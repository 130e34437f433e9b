#include "storage/stored_instance.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "storage/crc32.h"
#include "storage/representation_codec.h"

namespace affordance::storage {

std::uint32_t MetadataCrc(std::int64_t created_ms, const std::string& name,
                          const std::string& source, const std::string& note,
                          std::vector<std::string> labels) {
  std::sort(labels.begin(), labels.end());
  std::string canonical = std::to_string(created_ms);
  canonical.push_back('\0');
  for (const std::string* part : {&name, &source, &note}) {
    canonical += *part;
    canonical.push_back('\0');
  }
  for (const std::string& label : labels) {
    canonical += label;
    canonical.push_back('\0');
  }
  return Crc32(canonical);
}

std::uint32_t InstanceChecksum(const StoredInstance& stored) {
  const InstanceMetadata& m = stored.metadata;
  std::string header = std::to_string(MetadataCrc(m.created_unix_ms, m.name, m.source, m.note,
                                                  stored.instance.labels)) +
                       '\0' + std::to_string(stored.instance.record.attempts) + '\0' +
                       std::to_string(stored.instance.record.successes) + '\0' + m.content_sha256 +
                       '\0';
  std::uint32_t crc = Crc32(header);
  for (const EncodedBlob& blob : EncodeRepresentation(stored.instance.representation)) {
    crc = Crc32(blob.bytes, crc);
  }
  return crc;
}

core::StatusOr<std::vector<std::string>> NormalizedLabels(const std::vector<std::string>& labels) {
  if (labels.empty()) return core::InvalidArgument("an instance needs a label");
  for (const auto& label : labels) {
    if (label.empty()) return core::InvalidArgument("empty label");
  }
  std::vector<std::string> sorted = labels;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  return sorted;
}

std::int64_t NowUnixMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

core::Status InstanceError(core::InstanceId id, const core::Status& status) {
  return core::Status(status.code(), "instance " + std::to_string(id) + ": " + status.message());
}

namespace {

// The first instance of `loaded` (sorted by id) from `from` on whose id is not below `id`.
std::vector<StoredInstance>::iterator FindLoadedSlot(std::vector<StoredInstance>& loaded,
                                                     std::size_t from, core::InstanceId id) {
  return std::lower_bound(
      loaded.begin() + static_cast<std::ptrdiff_t>(from), loaded.end(), id,
      [](const StoredInstance& s, core::InstanceId value) { return s.instance.id < value; });
}

}  // namespace

StoredInstance* FindLoaded(std::vector<StoredInstance>& loaded, core::InstanceId id) {
  auto it = FindLoadedSlot(loaded, 0, id);
  return it != loaded.end() && it->instance.id == id ? &*it : nullptr;
}

StoredInstance* FindLoadedInOrder(std::vector<StoredInstance>& loaded, core::InstanceId id,
                                  std::size_t* cursor) {
  std::size_t i = *cursor < loaded.size() && loaded[*cursor].instance.id <= id ? *cursor : 0;
  for (int step = 0; step < 2 && i < loaded.size() && loaded[i].instance.id < id; ++step) ++i;
  if (i < loaded.size() && loaded[i].instance.id < id) {
    i = static_cast<std::size_t>(FindLoadedSlot(loaded, i, id) - loaded.begin());
  }
  *cursor = i;
  return i < loaded.size() && loaded[i].instance.id == id ? &loaded[i] : nullptr;
}

core::Status VerifyMetadata(const StoredInstance& s, std::optional<std::int64_t> crc) {
  if (crc && *crc != MetadataCrc(s.metadata.created_unix_ms, s.metadata.name, s.metadata.source,
                                 s.metadata.note, s.instance.labels)) {
    return InstanceError(s.instance.id,
                         core::DataLoss("its labels or metadata fail their checksum"));
  }
  return core::Status::Ok();
}

namespace {

// DataLoss "<what> fails its CRC32 check (stored .., computed ..)" unless `data` matches.
core::Status CheckCrc(const std::string& what, std::int64_t stored_crc, std::string_view data) {
  const auto expected = static_cast<std::uint32_t>(stored_crc);
  const std::uint32_t crc = Crc32(data);
  if (crc == expected && stored_crc == static_cast<std::int64_t>(expected)) {
    return core::Status::Ok();
  }
  char detail[96];
  std::snprintf(detail, sizeof detail, " (stored 0x%08x, computed 0x%08x)", expected, crc);
  return core::DataLoss(what + " fails its CRC32 check" + detail);
}

}  // namespace

core::Status DecodeStoredBlob(std::string_view kind_name, std::int64_t format_version,
                              std::int64_t stored_crc, std::string_view data,
                              StoredInstance* stored, unsigned* kinds_seen) {
  const core::InstanceId id = stored->instance.id;
  BlobKind kind;
  if (!ParseBlobKind(kind_name, &kind)) {
    return InstanceError(
        id, core::DataLoss("unknown representation kind '" + std::string(kind_name) + "'"));
  }
  const core::Status crc =
      CheckCrc(std::string("'") + BlobKindName(kind) + "' blob", stored_crc, data);
  if (!crc.ok()) return InstanceError(id, crc);
  const int clamped = static_cast<int>(std::clamp<std::int64_t>(format_version, -1, 1 << 30));
  core::Status decoded = DecodeInto(kind, data, clamped, &stored->instance.representation);
  if (!decoded.ok()) return InstanceError(id, decoded);
  *kinds_seen |= 1u << static_cast<unsigned>(kind);
  return core::Status::Ok();
}

core::Status FinishLoaded(StoredInstance* stored, unsigned kinds_seen) {
  for (BlobKind kind : kAllBlobKinds) {
    if (!(kinds_seen & (1u << static_cast<unsigned>(kind)))) {
      return InstanceError(
          stored->instance.id,
          core::DataLoss(std::string("no '") + BlobKindName(kind) + "' representation stored"));
    }
  }
  if (stored->instance.labels.empty()) {
    return InstanceError(stored->instance.id, core::DataLoss("no labels stored"));
  }
  if (stored->stored_cloud_points == 0) {
    stored->stored_cloud_points = stored->instance.representation.cloud.size();
  }
  return core::Status::Ok();
}

core::Status NoteCloudSize(std::int64_t format_version, std::int64_t blob_bytes,
                           StoredInstance* stored, unsigned* kinds_seen) {
  const int clamped = static_cast<int>(std::clamp<std::int64_t>(format_version, -1, 1 << 30));
  auto points = CloudPointsOfSize(blob_bytes, clamped);
  if (!points.ok()) return InstanceError(stored->instance.id, points.status());
  stored->stored_cloud_points = *points;
  *kinds_seen |= 1u << static_cast<unsigned>(BlobKind::kCloud);
  return core::Status::Ok();
}

core::StatusOr<core::Points> DecodeStoredCloud(core::InstanceId id, std::int64_t format_version,
                                               std::int64_t stored_crc, std::string_view data) {
  StoredInstance stored;
  stored.instance.id = id;
  unsigned kinds_seen = 0;
  AFF_RETURN_IF_ERROR(DecodeStoredBlob(BlobKindName(BlobKind::kCloud), format_version, stored_crc,
                                       data, &stored, &kinds_seen));
  return std::move(stored.instance.representation.cloud);
}

core::Status IncompleteInstancesFinding(std::int64_t count) {
  if (count == 0) return core::Status::Ok();
  return core::DataLoss(std::to_string(count) + " instances miss their labels or representations");
}

core::StatusOr<std::optional<std::string>> CheckedTaughtCloud(core::InstanceId id,
                                                              std::int64_t stored_crc,
                                                              std::string_view data) {
  const core::Status crc = CheckCrc("the taught cloud", stored_crc, data);
  if (!crc.ok()) return InstanceError(id, crc);
  return std::optional<std::string>(std::string(data));
}

}  // namespace affordance::storage
