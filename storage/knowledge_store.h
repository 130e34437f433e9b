#pragma once
// The IB knowledge base behind one interface, two backends: an embedded SQLite file
// (storage/sqlite_store.h, the default) and a PostgreSQL server shared by a fleet of daemons
// (storage/postgres_store.h). Representations are stored as versioned, checksummed blobs so any
// configured similarity works without the original cloud. Both backends pass the same suite
// (tests/storage/store_suite_test.cc) and write the same schema version.
//
// Thread-safety: every method may be called from any thread. The daemon serialises its own
// Teach/Forget; several stores (processes or daemons) on one PostgreSQL database may commit
// concurrently, and every commit is assigned the next change sequence in commit order.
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
  int busy_timeout_ms = 5000;       // SQLite only
  bool quick_check_on_open = true;  // SQLite only
  // SQLite only, with quick_check_on_open: the check runs on a connection of its own, on a
  // second thread, while the caller loads. Open returns before it ends; LoadAll,
  // LoadAllWithoutClouds, ChangesSince and LoadLearnerState read meanwhile, and the load calls
  // return the check's DataLoss after reading; every other call (every write) waits for the
  // check first and fails with its DataLoss. A start-up then takes about the longer of the two
  // instead of their sum (bench/startup_deferred_bench.cc, startup_scale). A store needing a
  // migration or a checksum stamp is checked before that write, as without it.
  bool check_while_loading = false;
  // false: NotFound when there is no file (SQLite) or no knowledge base in the database.
  bool create_if_missing = true;
  // Opens the store read-only (inspection tools): writes fail with FailedPrecondition, and a
  // schema older than this binary's is refused since it cannot be migrated.
  bool read_only = false;
  // synchronous=FULL (PostgreSQL: synchronous_commit on): a commit that returned OK survives
  // power loss. false (bulk imports and benchmarks only) = synchronous=OFF (PostgreSQL:
  // synchronous_commit off): much faster writes, but a crash may lose recent commits (SQLite:
  // or corrupt them). The daemon never sets it.
  bool durable = true;
  // SQLite only: the page size of a file this call creates (a power of two, 512..65536); an
  // existing file keeps its own. 32 KiB holds a whole cloud blob in one page: quick_check and
  // LoadAll, which read every page at start-up, run ~3x faster than with SQLite's default 4 KiB
  // (bench/startup).
  int new_file_page_size = 32768;
  // Holds an exclusive lock on the file while open (storage/store_lock.h): a second opener with
  // this set gets FailedPrecondition naming the holder. The daemon sets it; tools reading a
  // store beside a running daemon do not. SQLite only: on PostgreSQL several daemons share one
  // base by design (commits serialise in the server), so it is ignored there.
  bool exclusive = false;
  // PostgreSQL only: each statement is cancelled after this long (SET statement_timeout on every
  // connection; 0 = none), and at most this many connections are open at once (callers wait
  // for a free one, up to statement_timeout_ms, then get Unavailable).
  int statement_timeout_ms = 30000;
  int max_connections = 4;
  // PostgreSQL only: seconds to wait for a connection (libpq connect_timeout) unless the URI
  // sets its own.
  int connect_timeout_s = 10;
  // The change feed keeps the rows of at least the last `change_window` change sequences;
  // PruneChanges deletes older ones (0 = keeps every row). A follower further behind is told to
  // reload (ChangeBatch::reload).
  std::int64_t change_window = 100000;
};

// A page of ids for ListIds (keyset paging: pass the last id of a page as `after_id`).
struct ListQuery {
  std::string label;              // only instances carrying it; empty = all
  core::InstanceId after_id = 0;  // ids strictly greater
  int limit = 100;                // at most this many (<= 0: no limit)
};

// What changed after a change sequence (ChangesSince): the instances added since and still
// stored (decoded, with metadata), the ids removed since, the IB3 records updated since (of
// instances not in `added`), and the latest sequence, to pass to the next call.
struct ChangeBatch {
  std::vector<StoredInstance> added;
  std::vector<core::InstanceId> removed;
  std::vector<std::pair<core::InstanceId, core::ClassificationRecord>> record_updates;
  std::int64_t latest_seq = 0;
  // The rows after the asked sequence were pruned (PruneChanges): added, removed and
  // record_updates are empty and the caller must reload the whole base (LoadAll).
  bool reload = false;
};

// A whole knowledge base, for copying one store into another (affordance-admin migrate).
// last_assigned_id is the highest id ever assigned (removed ones included), so the copy never
// reuses one either.
struct StoreSnapshot {
  std::vector<StoredInstance> instances;
  LearnerState state;
  std::map<std::string, std::string> markers;
  core::InstanceId last_assigned_id = 0;
};

class KnowledgeStore {
 public:
  // `locator` is a file path (SQLite) or a libpq URI starting with postgresql:// or postgres://
  // (IsPostgresLocator). Opens or creates the database and applies migrations.
  // SQLite: runs quick_check; FailedPrecondition for a schema newer than this binary knows, for
  // an existing empty (0-byte) file (a truncated store must not be taken for a new one) and,
  // with options.exclusive, for a store another process holds; DataLoss when quick_check fails.
  // PostgreSQL: Unavailable when the server cannot be reached; FailedPrecondition for a newer
  // schema. Messages never contain a password (see locator()).
  static core::StatusOr<std::unique_ptr<KnowledgeStore>> Open(const std::string& locator,
                                                              const StoreOptions& options = {});
  virtual ~KnowledgeStore();
  KnowledgeStore(const KnowledgeStore&) = delete;
  KnowledgeStore& operator=(const KnowledgeStore&) = delete;

  // Every instance, ordered by id. DataLoss names the instance whose blob fails its checksum.
  virtual core::StatusOr<std::vector<StoredInstance>> LoadAll() const = 0;
  virtual core::StatusOr<LearnerState> LoadLearnerState() const = 0;

  // One transaction: inserts `candidate` when plan.store (the returned id is the new one, else 0),
  // applies plan.record_updates and plan.drops, saves `state`. Durable when it returns OK.
  // The store assigns ids (never reused): candidate.id is ignored, candidate.record is ignored in
  // favour of plan.new_record. Updates and drops of ids not stored are skipped. On error nothing
  // of the transaction is kept.
  virtual core::StatusOr<core::InstanceId> CommitTeach(const core::TeachPlan& plan,
                                                       const core::Instance& candidate,
                                                       const InstanceMetadata& metadata,
                                                       const LearnerState& state) = 0;
  // A small named value kept beside the learner state (e.g. "seed" -> "pending"); an empty value
  // removes it. GetMarker returns "" when absent. Durable when SetMarker returns OK.
  virtual core::Status SetMarker(const std::string& key, const std::string& value) = 0;
  virtual core::StatusOr<std::string> GetMarker(const std::string& key) const = 0;

  // Deletes the given ids in one transaction; returns how many existed.
  virtual core::StatusOr<int> Remove(const std::vector<core::InstanceId>& ids) = 0;
  virtual core::StatusOr<std::optional<StoredInstance>> Get(core::InstanceId id) const = 0;

  // Listing without decoding any blob: ids in ascending order, instance count, label counts.
  virtual core::StatusOr<std::vector<core::InstanceId>> ListIds(const ListQuery& query) const = 0;
  virtual core::StatusOr<std::int64_t> Count() const = 0;
  virtual core::StatusOr<std::map<std::string, int>> CountByLabel() const = 0;
  // A full check (SQLite: PRAGMA integrity_check and foreign keys, slow on a large file;
  // PostgreSQL: no orphan rows); DataLoss with its first findings.
  virtual core::Status IntegrityCheck() const = 0;

  // Online backup to a new SQLite file (never a partial one; FailedPrecondition when it exists).
  // SQLite: VACUUM INTO, which does not block readers or the writer for long. PostgreSQL: one
  // consistent snapshot of the base imported into the file (the database itself is backed up
  // with pg_dump, docs/DEPLOY.md).
  virtual core::Status Backup(const std::string& destination_path) const = 0;

  // Where the store lives, safe to show: the file path, or the URI without its password.
  virtual const std::string& locator() const = 0;
  const std::string& path() const { return locator(); }
  // SQLite: database + WAL; PostgreSQL: pg_database_size (0 when it cannot be read).
  virtual std::int64_t SizeBytes() const = 0;
  static int SchemaVersion();  // the version this binary writes (both backends)

  // The change feed. Every commit (CommitTeach, Remove, SetMarker) takes the next change
  // sequence, in commit order. ChangesSince(seq) answers what changed after `seq` (0 = since
  // the store was created); WaitForChange blocks up to timeout_ms and answers true as soon as a
  // sequence newer than `seq` exists (PostgreSQL: LISTEN/NOTIFY; SQLite: polls).
  virtual core::StatusOr<ChangeBatch> ChangesSince(std::int64_t seq) const = 0;
  virtual core::StatusOr<bool> WaitForChange(std::int64_t seq, int timeout_ms) const = 0;

  // The whole base (Export) and its copy into an empty store, ids kept, in one transaction
  // (Import; FailedPrecondition when the store already holds instances or a learner state).
  virtual core::StatusOr<StoreSnapshot> Export() const = 0;
  virtual core::Status Import(const StoreSnapshot& snapshot) = 0;

  // Start-up without the clouds: the classifiers that do not align clouds (descriptor, PrimGeom,
  // the default cascade) need only an instance's descriptor and primitives, and the cloud blobs
  // are most of the bytes a base holds (bench/startup_deferred). LoadAllWithoutClouds is LoadAll
  // with representation.cloud left empty (its blob neither read nor checked) and
  // stored_cloud_points taken from the cloud blob's size. LoadClouds then reads the clouds of up
  // to `limit` instances with ids greater than `after_id`, ascending (keyset paging), each
  // checked and decoded as LoadAll does (DataLoss names the instance).
  virtual core::StatusOr<std::vector<StoredInstance>> LoadAllWithoutClouds() const = 0;
  virtual core::StatusOr<std::vector<std::pair<core::InstanceId, core::Points>>> LoadClouds(
      core::InstanceId after_id, int limit) const = 0;

  // The change sequences this store object committed (CommitTeach, Remove, SetMarker, Import
  // that returned OK) since the last call, ascending: a follower that has applied everything up
  // to one of them may skip it, its own commit, rather than fetch it back.
  virtual std::vector<std::int64_t> TakeOwnCommits() = 0;
  // Deletes the change feed's rows older than the last options.change_window sequences, in one
  // transaction with the sequence it pruned through (ChangesSince of an older sequence answers
  // reload); returns how many rows it deleted. Never needed for correctness: it bounds the table.
  virtual core::StatusOr<std::int64_t> PruneChanges() = 0;

  // The cloud an instance was taught from, as its caller encoded it (opaque bytes, checksummed),
  // kept beside the instance and removed with it, so that the instance can be given back as
  // taught. Not part of LoadAll, Get, the change feed or Export. PutTaughtCloud replaces an
  // earlier one; NotFound when no instance has the id. GetTaughtCloud: nullopt when none is
  // kept (instances stored before schema v5, or whose put failed); DataLoss when the bytes fail
  // their checksum.
  virtual core::Status PutTaughtCloud(core::InstanceId id, std::string_view bytes) = 0;
  virtual core::StatusOr<std::optional<std::string>> GetTaughtCloud(core::InstanceId id) const = 0;

 protected:
  KnowledgeStore() = default;
};

}  // namespace affordance::storage
