#pragma once
// The backend-neutral half of loading and committing an instance: its metadata checksum, label
// validation, and the checks every loaded row passes (blob CRC, decoding, every kind present,
// labels present). Both SQLite and PostgreSQL rows go through these, so a damaged row is the
// same DataLoss, naming the instance, whichever backend holds it.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.h"
#include "storage/knowledge_store.h"

namespace affordance::storage {

// CRC-32 of an instance's labels and metadata in a canonical form: created_ms in decimal, then
// name, source, note and the sorted labels, each ended by a NUL.
std::uint32_t MetadataCrc(std::int64_t created_ms, const std::string& name,
                          const std::string& source, const std::string& note,
                          std::vector<std::string> labels);

// An instance's checksum for comparing two copies of a base (affordance-admin migrate): its
// metadata checksum, IB3 record, content hash and the CRC of every encoded blob.
std::uint32_t InstanceChecksum(const StoredInstance& stored);

// The labels of a new instance, sorted and unique; InvalidArgument when none or one is empty.
core::StatusOr<std::vector<std::string>> NormalizedLabels(const std::vector<std::string>& labels);

// Wall-clock milliseconds since the Unix epoch (created_ms of a new instance).
std::int64_t NowUnixMs();

// "instance <id>: <message>", same code.
core::Status InstanceError(core::InstanceId id, const core::Status& status);

// The instance of `id` in `loaded` (sorted by id), or null.
StoredInstance* FindLoaded(std::vector<StoredInstance>& loaded, core::InstanceId id);

// FindLoaded for rows that come in id order (every load query orders by instance id): `*cursor`
// (start it at 0) is where the previous look-up ended, so a pass over ordered rows steps forward
// instead of searching the whole vector for every row. Rows in any order are still found.
StoredInstance* FindLoadedInOrder(std::vector<StoredInstance>& loaded, core::InstanceId id,
                                  std::size_t* cursor);

// DataLoss when a stored metadata checksum (null for SQLite rows before schema v2) does not
// match the loaded labels and metadata.
core::Status VerifyMetadata(const StoredInstance& stored, std::optional<std::int64_t> crc);

// Checks one representation row against its stored CRC, decodes it into `stored` and records
// its kind in `kinds_seen` (a bit per BlobKind).
core::Status DecodeStoredBlob(std::string_view kind_name, std::int64_t format_version,
                              std::int64_t stored_crc, std::string_view data,
                              StoredInstance* stored, unsigned* kinds_seen);

// After every row of an instance: DataLoss when a kind or every label is missing; sets
// stored_cloud_points (unless NoteCloudSize did).
core::Status FinishLoaded(StoredInstance* stored, unsigned kinds_seen);

// LoadAllWithoutClouds' stand-in for an instance's cloud row: marks the kind seen and sets
// stored_cloud_points from the blob's size (storage/representation_codec.h CloudPointsOfSize)
// instead of decoding it; DataLoss when the size cannot be a cloud.
core::Status NoteCloudSize(std::int64_t format_version, std::int64_t blob_bytes,
                           StoredInstance* stored, unsigned* kinds_seen);

// A page of LoadClouds: the cloud row of `id` checked against its CRC and decoded.
core::StatusOr<core::Points> DecodeStoredCloud(core::InstanceId id, std::int64_t format_version,
                                               std::int64_t stored_crc, std::string_view data);

// IntegrityCheck's finding for `count` instances without their labels or their three blobs
// (kIncompleteInstancesSql, both backends): OK for none, else DataLoss.
core::Status IncompleteInstancesFinding(std::int64_t count);

// A taught cloud row read back (KnowledgeStore::GetTaughtCloud): `data` when it matches its
// stored CRC, else DataLoss naming the instance.
core::StatusOr<std::optional<std::string>> CheckedTaughtCloud(core::InstanceId id,
                                                              std::int64_t stored_crc,
                                                              std::string_view data);

}  // namespace affordance::storage
