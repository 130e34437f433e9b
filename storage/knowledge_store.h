#pragma once
// The IB knowledge base on disk: one SQLite file (WAL, synchronous=FULL, busy timeout,
// BEGIN IMMEDIATE writes, migrations by PRAGMA user_version). Representations are stored as
// versioned, checksummed blobs so any configured similarity works without the original cloud.
//
// Thread-safety: one KnowledgeStore is used by one writer at a time (the server serialises
// Teach/Forget); Backup may run concurrently with writes (it uses its own connection). Every
// other method takes an internal mutex around the store's single connection, so concurrent
// calls are safe but do not run in parallel.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/cloud.h"
#include "core/learning/instance.h"
#include "core/learning/learner.h"
#include "core/status.h"

namespace affordance::storage {

struct InstanceMetadata {
  std::string name;
  std::string source;
  std::string note;
  std::int64_t created_unix_ms = 0;  // set by the store when 0
  std::string content_sha256;        // hex SHA-256 of the cloud as uploaded; "" when unknown
};

struct StoredInstance {
  core::Instance instance;  // id, labels, representation (index not built), IB3 record
  InstanceMetadata metadata;
  std::size_t stored_cloud_points = 0;
};

// Learner state that must survive restarts (IB3 class frequencies, instances taught).
struct LearnerState {
  std::map<std::vector<std::string>, int> class_counts;
  int taught = 0;
};

struct StoreOptions {
  int busy_timeout_ms = 5000;
  bool quick_check_on_open = true;
  bool create_if_missing = true;
  // Opens the file read-only (inspection tools): writes fail with FailedPrecondition, and a
  // schema older than this binary's is refused since it cannot be migrated.
  bool read_only = false;
  // synchronous=FULL: a commit that returned OK survives power loss. false (bulk imports and
  // benchmarks only) = synchronous=OFF: much faster writes, but a crash of the OS may lose or
  // corrupt recent commits. The daemon never sets it.
  bool durable = true;
  // Page size of a file this call creates (a power of two, 512..65536); an existing file keeps
  // its own. 32 KiB holds a whole cloud blob in one page: quick_check and LoadAll, which read
  // every page at start-up, run ~3x faster than with SQLite's default 4 KiB (bench/startup).
  int new_file_page_size = 32768;
  // Holds an exclusive lock on the file while open (storage/store_lock.h): a second opener with
  // this set gets FailedPrecondition naming the holder. The daemon sets it; tools reading a
  // store beside a running daemon do not.
  bool exclusive = false;
};

// A page of ids for ListIds (keyset paging: pass the last id of a page as `after_id`).
struct ListQuery {
  std::string label;              // only instances carrying it; empty = all
  core::InstanceId after_id = 0;  // ids strictly greater
  int limit = 100;                // at most this many (<= 0: no limit)
};

class KnowledgeStore {
 public:
  // Opens or creates the database, applies migrations, runs quick_check. FailedPrecondition for
  // a schema newer than this binary knows, for an existing empty (0-byte) file (a truncated
  // store must not be taken for a new one) and, with options.exclusive, for a store another
  // process holds; DataLoss when quick_check fails.
  static core::StatusOr<std::unique_ptr<KnowledgeStore>> Open(const std::string& path,
                                                              const StoreOptions& options = {});
  ~KnowledgeStore();
  KnowledgeStore(const KnowledgeStore&) = delete;
  KnowledgeStore& operator=(const KnowledgeStore&) = delete;

  // Every instance, ordered by id. DataLoss names the instance whose blob fails its checksum.
  core::StatusOr<std::vector<StoredInstance>> LoadAll() const;
  core::StatusOr<LearnerState> LoadLearnerState() const;

  // One transaction: inserts `candidate` when plan.store (the returned id is the new one, else 0),
  // applies plan.record_updates and plan.drops, saves `state`. Durable when it returns OK.
  // The store assigns ids (never reused): candidate.id is ignored, candidate.record is ignored in
  // favour of plan.new_record. Updates and drops of ids not stored are skipped. On error nothing
  // of the transaction is kept.
  core::StatusOr<core::InstanceId> CommitTeach(const core::TeachPlan& plan,
                                               const core::Instance& candidate,
                                               const InstanceMetadata& metadata,
                                               const LearnerState& state);
  // A small named value kept beside the learner state (e.g. "seed" -> "pending"); an empty value
  // removes it. GetMarker returns "" when absent. Durable when SetMarker returns OK.
  core::Status SetMarker(const std::string& key, const std::string& value);
  core::StatusOr<std::string> GetMarker(const std::string& key) const;

  // Deletes the given ids in one transaction; returns how many existed.
  core::StatusOr<int> Remove(const std::vector<core::InstanceId>& ids);
  core::StatusOr<std::optional<StoredInstance>> Get(core::InstanceId id) const;

  // Listing without decoding any blob: ids in ascending order, instance count, label counts.
  core::StatusOr<std::vector<core::InstanceId>> ListIds(const ListQuery& query) const;
  core::StatusOr<std::int64_t> Count() const;
  core::StatusOr<std::map<std::string, int>> CountByLabel() const;
  // Full PRAGMA integrity_check (slow on a large file); DataLoss with its first findings.
  core::Status IntegrityCheck() const;

  // Online backup to a new file (VACUUM INTO); does not block readers or the writer for long.
  core::Status Backup(const std::string& destination_path) const;

  // Named state beside the learner's (the open-set calibration): stored as is, one value per
  // key ("learner" is taken). Load gives nullopt for a key never saved.
  core::Status SaveState(const std::string& key, std::string_view value);
  core::StatusOr<std::optional<std::string>> LoadState(const std::string& key) const;

  const std::string& path() const { return path_; }
  std::int64_t SizeBytes() const;  // database + WAL
  static int SchemaVersion();      // the version this binary writes

 private:
  KnowledgeStore() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

}  // namespace affordance::storage
