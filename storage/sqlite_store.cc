#include "storage/sqlite_store.h"

#include <sqlite3.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <future>
#include <mutex>
#include <thread>

#include "storage/backup_file.h"
#include "storage/crc32.h"
#include "storage/own_commits.h"
#include "storage/representation_codec.h"
#include "storage/schema.h"
#include "storage/sqlite_handle.h"
#include "storage/store_lock.h"
#include "storage/store_queries.h"
#include "storage/stored_instance.h"

namespace affordance::storage {
namespace {

using core::Status;
using core::StatusOr;
using sqlite::Database;
using sqlite::ScopedReset;
using sqlite::Statement;
using sqlite::Transaction;

bool FileExists(const std::string& path) {
  struct stat info;
  return ::lstat(path.c_str(), &info) == 0;
}

std::int64_t FileSize(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0 ? static_cast<std::int64_t>(info.st_size) : 0;
}

// Per connection, every time (platform notes): a busy timeout, WAL, durable commits, and
// foreign keys (ON DELETE CASCADE of labels and blobs).
Status ConfigureConnection(Database& db, const StoreOptions& options) {
  const int rc = sqlite3_busy_timeout(db.get(), options.busy_timeout_ms);
  if (rc != SQLITE_OK) return sqlite::ToStatus(rc, db.get(), "busy_timeout");
  if (!options.read_only) {
    // Takes effect only on a new, empty file (before WAL writes its first page); an existing
    // file keeps its page size. Large pages hold a whole cloud blob (~7-15 KB) instead of
    // chaining it over 4 KiB overflow pages (see StoreOptions). A file made with 4 KiB pages
    // gets them by VACUUM in rollback-journal mode (WAL cannot change the page size).
    AFF_RETURN_IF_ERROR(
        db.Exec("PRAGMA page_size = " + std::to_string(options.new_file_page_size)));
    AFF_ASSIGN_OR_RETURN(auto mode, db.QueryText("PRAGMA journal_mode = WAL"));
    if (mode != "wal")
      return core::FailedPrecondition("cannot enable WAL (journal_mode " + mode + ")");
  }
  AFF_RETURN_IF_ERROR(
      db.Exec(options.durable ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = OFF"));
  AFF_RETURN_IF_ERROR(db.Exec("PRAGMA foreign_keys = ON"));
  AFF_ASSIGN_OR_RETURN(auto foreign_keys, db.QueryInt("PRAGMA foreign_keys"));
  if (foreign_keys != 1) return core::FailedPrecondition("SQLite without foreign key support");
  return Status::Ok();
}

// Runs an integrity pragma; DataLoss with its first findings unless it answers "ok".
Status RunCheck(Database& db, const std::string& pragma) {
  AFF_ASSIGN_OR_RETURN(auto statement, Statement::Prepare(db.get(), pragma));
  std::string findings;
  int rows = 0;
  for (;;) {
    AFF_ASSIGN_OR_RETURN(auto row, statement.Step());
    if (!row) break;
    const std::string_view text = statement.ColumnText(0);
    if (rows++ == 0 && text == "ok") continue;
    if (rows <= 5) findings += (findings.empty() ? "" : "; ") + std::string(text);
  }
  if (rows == 1 && findings.empty()) return Status::Ok();
  return core::DataLoss(pragma + " failed: " + findings);
}

// quick_check on a read-only connection of its own (a WAL reader: it blocks no writer), for
// StoreOptions::check_while_loading. DataLoss naming `path` when the file fails it.
Status QuickCheckOnOwnConnection(const std::string& path, int busy_timeout_ms) {
  AFF_ASSIGN_OR_RETURN(auto db, Database::Open(path, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX));
  sqlite3_busy_timeout(db.get(), busy_timeout_ms);
  Status check = RunCheck(db, "PRAGMA quick_check");
  if (!check.ok()) return Status(check.code(), path + ": " + check.message());
  return Status::Ok();
}

// The first column of every row a bound statement answers, as instance ids.
core::StatusOr<std::vector<core::InstanceId>> ColumnIds(Statement& statement) {
  std::vector<core::InstanceId> ids;
  for (;;) {
    AFF_ASSIGN_OR_RETURN(const bool row, statement.Step());
    if (!row) return ids;
    ids.push_back(statement.ColumnInt64(0));
  }
}

}  // namespace

struct SqliteStore::Impl {
  StoreOptions options;
  std::unique_ptr<StoreLock> lock;  // released after the connection closes (declared first)
  Database db;                      // declared first: destroyed after the statements
  mutable std::mutex mu;            // one user of the connection and its statements at a time
  OwnCommits own_commits;
  // StoreOptions::check_while_loading: the quick_check running on its own connection, and its
  // answer once taken. Read and written under mu.
  std::future<Status> open_check;
  Status open_check_status;
  Statement insert_instance, insert_label, insert_representation, update_record, delete_instance,
      upsert_state, bump_change, insert_change;

  Status Prepare() {
    struct Spec {
      Statement* statement;
      const char* sql;
    };
    const Spec specs[] = {
        {&insert_instance,
         "INSERT INTO instances(created_ms, name, source, note, attempts, successes, "
         "metadata_crc32, content_sha256, id) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)"},
        {&insert_label, "INSERT OR IGNORE INTO instance_labels(instance_id, label) VALUES(?1, ?2)"},
        {&insert_representation,
         "INSERT INTO representations(instance_id, kind, format_version, crc32, data) "
         "VALUES(?1, ?2, ?3, ?4, ?5)"},
        {&update_record, "UPDATE instances SET attempts = ?2, successes = ?3 WHERE id = ?1"},
        {&delete_instance, "DELETE FROM instances WHERE id = ?1"},
        {&upsert_state, "INSERT OR REPLACE INTO learner_state(key, value) VALUES(?1, ?2)"},
        {&bump_change, kBumpChangeSql},
        {&insert_change,
         "INSERT OR IGNORE INTO changes(seq, instance_id, kind) VALUES(?1, ?2, ?3)"},
    };
    for (const Spec& spec : specs) {
      AFF_ASSIGN_OR_RETURN(auto statement, Statement::Prepare(db.get(), spec.sql));
      *spec.statement = std::move(statement);
    }
    return Status::Ok();
  }

  // The answer of the open check (OK when none runs), waiting for it if it is still running.
  // Under mu.
  Status AwaitOpenCheck() {
    if (open_check.valid()) open_check_status = open_check.get();
    return open_check_status;
  }

  // Takes the next change sequence (inside the caller's write transaction).
  StatusOr<std::int64_t> BumpChange() {
    ScopedReset reset(bump_change);
    AFF_ASSIGN_OR_RETURN(auto row, bump_change.Step());
    if (!row) return core::Internal("change_head has no row");
    return bump_change.ColumnInt64(0);
  }

  Status RecordChange(std::int64_t seq, core::InstanceId id, const char* kind) {
    AFF_RETURN_IF_ERROR(insert_change.BindInt64(1, seq));
    AFF_RETURN_IF_ERROR(insert_change.BindInt64(2, id));
    AFF_RETURN_IF_ERROR(insert_change.BindText(3, kind));
    return insert_change.Run();
  }

  // Inserts one instance; `id` 0 lets the store assign the next one. `labels` are normalised.
  StatusOr<core::InstanceId> InsertInstance(core::InstanceId id,
                                            const std::vector<std::string>& labels,
                                            const InstanceMetadata& metadata,
                                            const core::ClassificationRecord& record,
                                            const std::vector<EncodedBlob>& blobs) {
    {
      ScopedReset reset(insert_instance);
      const std::int64_t created =
          metadata.created_unix_ms != 0 ? metadata.created_unix_ms : NowUnixMs();
      AFF_RETURN_IF_ERROR(insert_instance.BindInt64(1, created));
      AFF_RETURN_IF_ERROR(insert_instance.BindText(2, metadata.name));
      AFF_RETURN_IF_ERROR(insert_instance.BindText(3, metadata.source));
      AFF_RETURN_IF_ERROR(insert_instance.BindText(4, metadata.note));
      AFF_RETURN_IF_ERROR(insert_instance.BindInt64(5, record.attempts));
      AFF_RETURN_IF_ERROR(insert_instance.BindInt64(6, record.successes));
      AFF_RETURN_IF_ERROR(insert_instance.BindInt64(
          7, MetadataCrc(created, metadata.name, metadata.source, metadata.note, labels)));
      AFF_RETURN_IF_ERROR(insert_instance.BindText(8, metadata.content_sha256));
      AFF_RETURN_IF_ERROR(id != 0 ? insert_instance.BindInt64(9, id) : insert_instance.BindNull(9));
      AFF_RETURN_IF_ERROR(insert_instance.Run());
    }
    id = sqlite3_last_insert_rowid(db.get());
    for (const auto& label : labels) {
      AFF_RETURN_IF_ERROR(insert_label.BindInt64(1, id));
      AFF_RETURN_IF_ERROR(insert_label.BindText(2, label));
      AFF_RETURN_IF_ERROR(insert_label.Run());
    }
    for (const auto& blob : blobs) {
      AFF_RETURN_IF_ERROR(insert_representation.BindInt64(1, id));
      AFF_RETURN_IF_ERROR(insert_representation.BindText(2, BlobKindName(blob.kind)));
      AFF_RETURN_IF_ERROR(insert_representation.BindInt64(3, blob.format_version));
      AFF_RETURN_IF_ERROR(insert_representation.BindInt64(4, Crc32(blob.bytes)));
      AFF_RETURN_IF_ERROR(insert_representation.BindBlob(5, blob.bytes));
      AFF_RETURN_IF_ERROR(insert_representation.Run());
    }
    return id;
  }

  // Rows written before schema v2 have no metadata checksum: compute and store theirs.
  Status StampMetadataChecksums() {
    AFF_ASSIGN_OR_RETURN(auto transaction, Transaction::BeginImmediate(db));
    AFF_ASSIGN_OR_RETURN(
        auto rows,
        Statement::Prepare(
            db.get(),
            "SELECT i.id, i.created_ms, i.name, i.source, i.note, group_concat(l.label, char(0)) "
            "FROM instances i LEFT JOIN instance_labels l ON l.instance_id = i.id "
            "WHERE i.metadata_crc32 IS NULL GROUP BY i.id"));
    std::vector<std::pair<core::InstanceId, std::uint32_t>> stamps;
    for (;;) {
      AFF_ASSIGN_OR_RETURN(auto row, rows.Step());
      if (!row) break;
      std::vector<std::string> labels;
      const std::string_view joined = rows.ColumnText(5);
      for (std::size_t start = 0; start < joined.size();) {
        const std::size_t end = std::min(joined.find('\0', start), joined.size());
        labels.emplace_back(joined.substr(start, end - start));
        start = end + 1;
      }
      stamps.emplace_back(
          rows.ColumnInt64(0),
          MetadataCrc(rows.ColumnInt64(1), std::string(rows.ColumnText(2)),
                      std::string(rows.ColumnText(3)), std::string(rows.ColumnText(4)), labels));
    }
    if (stamps.empty()) return Status::Ok();
    AFF_RETURN_IF_ERROR(AwaitOpenCheck());  // never write into a file that failed its check
    AFF_ASSIGN_OR_RETURN(
        auto update,
        Statement::Prepare(db.get(), "UPDATE instances SET metadata_crc32 = ?2 WHERE id = ?1"));
    for (const auto& [id, crc] : stamps) {
      AFF_RETURN_IF_ERROR(update.BindInt64(1, id));
      AFF_RETURN_IF_ERROR(update.BindInt64(2, crc));
      AFF_RETURN_IF_ERROR(update.Run());
    }
    return transaction.Commit();
  }

  // Loads the selected instances, ordered by id, inside the caller's transaction; `bound` is ?1
  // (an id or a change sequence) unless the selection is kAll. Without clouds: see
  // KnowledgeStore::LoadAllWithoutClouds (kAll only).
  StatusOr<std::vector<StoredInstance>> LoadRows(Selection selection, std::int64_t bound,
                                                 bool with_clouds = true) {
    auto prepare = [&](const std::string& sql) -> StatusOr<Statement> {
      auto statement = Statement::Prepare(db.get(), sql);
      if (statement.ok() && selection != Selection::kAll) {
        Status bound_ok = statement->BindInt64(1, bound);
        if (!bound_ok.ok()) return bound_ok;
      }
      return statement;
    };

    std::vector<StoredInstance> result;
    std::vector<std::optional<std::int64_t>> metadata_crcs;  // per result row; null before v2
    AFF_ASSIGN_OR_RETURN(
        auto instances,
        prepare(kSelectInstancesSql + SelectionCondition(selection, "id") + " ORDER BY id"));
    for (;;) {
      AFF_ASSIGN_OR_RETURN(auto row, instances.Step());
      if (!row) break;
      StoredInstance stored;
      stored.instance.id = instances.ColumnInt64(0);
      stored.metadata.created_unix_ms = instances.ColumnInt64(1);
      stored.metadata.name = std::string(instances.ColumnText(2));
      stored.metadata.source = std::string(instances.ColumnText(3));
      stored.metadata.note = std::string(instances.ColumnText(4));
      stored.instance.record.attempts = static_cast<int>(instances.ColumnInt64(5));
      stored.instance.record.successes = static_cast<int>(instances.ColumnInt64(6));
      metadata_crcs.push_back(instances.ColumnIsNull(7)
                                  ? std::nullopt
                                  : std::optional<std::int64_t>(instances.ColumnInt64(7)));
      stored.metadata.content_sha256 = std::string(instances.ColumnText(8));
      result.push_back(std::move(stored));
    }

    AFF_ASSIGN_OR_RETURN(auto labels,
                         prepare(kSelectLabelsSql + SelectionCondition(selection, "instance_id") +
                                 " ORDER BY instance_id, label"));
    std::size_t cursor = 0;
    for (;;) {
      AFF_ASSIGN_OR_RETURN(auto row, labels.Step());
      if (!row) break;
      if (StoredInstance* stored = FindLoadedInOrder(result, labels.ColumnInt64(0), &cursor)) {
        stored->instance.labels.emplace_back(labels.ColumnText(1));
      }
    }
    for (std::size_t i = 0; i < result.size(); ++i) {
      AFF_RETURN_IF_ERROR(VerifyMetadata(result[i], metadata_crcs[i]));
    }

    AFF_ASSIGN_OR_RETURN(auto blobs,
                         prepare(kSelectBlobsSql + SelectionCondition(selection, "instance_id") +
                                 (with_clouds ? " ORDER BY instance_id" : kExceptCloudsSql)));
    std::vector<unsigned> kinds_seen(result.size(), 0);
    if (!with_clouds) {
      AFF_ASSIGN_OR_RETURN(Statement sizes, Statement::Prepare(db.get(), kCloudSizesSql));
      cursor = 0;
      for (;;) {
        AFF_ASSIGN_OR_RETURN(const bool row, sizes.Step());
        if (!row) break;
        StoredInstance* stored = FindLoadedInOrder(result, sizes.ColumnInt64(0), &cursor);
        if (stored == nullptr) continue;
        AFF_RETURN_IF_ERROR(NoteCloudSize(sizes.ColumnInt64(1), sizes.ColumnInt64(2), stored,
                                          &kinds_seen[stored - result.data()]));
      }
    }
    cursor = 0;
    for (;;) {
      AFF_ASSIGN_OR_RETURN(auto row, blobs.Step());
      if (!row) break;
      StoredInstance* stored = FindLoadedInOrder(result, blobs.ColumnInt64(0), &cursor);
      if (stored == nullptr) continue;
      AFF_RETURN_IF_ERROR(DecodeStoredBlob(blobs.ColumnText(1), blobs.ColumnInt64(2),
                                           blobs.ColumnInt64(3), blobs.ColumnBlob(4), stored,
                                           &kinds_seen[stored - result.data()]));
    }
    for (std::size_t i = 0; i < result.size(); ++i) {
      AFF_RETURN_IF_ERROR(FinishLoaded(&result[i], kinds_seen[i]));
    }
    return result;
  }

  StatusOr<std::vector<StoredInstance>> Load(Selection selection, std::int64_t bound,
                                             bool with_clouds = true) {
    AFF_ASSIGN_OR_RETURN(auto transaction, Transaction::BeginRead(db));
    // The read transaction ends (nothing was written).
    return LoadRows(selection, bound, with_clouds);
  }

  // The ids removed after change `seq`, ascending.
  StatusOr<std::vector<core::InstanceId>> RemovedIds(std::int64_t seq) {
    AFF_ASSIGN_OR_RETURN(auto statement, Statement::Prepare(db.get(), kRemovedSinceSql));
    AFF_RETURN_IF_ERROR(statement.BindInt64(1, seq));
    return ColumnIds(statement);
  }

  StatusOr<std::string> ReadStateValue(const std::string& key) {
    AFF_ASSIGN_OR_RETURN(
        auto statement,
        Statement::Prepare(db.get(), "SELECT value FROM learner_state WHERE key = ?1"));
    AFF_RETURN_IF_ERROR(statement.BindText(1, key));
    AFF_ASSIGN_OR_RETURN(auto row, statement.Step());
    if (!row) return std::string();
    return std::string(statement.ColumnBlob(0));
  }
};

StatusOr<std::unique_ptr<SqliteStore>> SqliteStore::Open(const std::string& path,
                                                         const StoreOptions& options) {
  if (path.empty()) return core::InvalidArgument("empty knowledge base path");
  if (!options.create_if_missing && !FileExists(path)) {
    return core::NotFound("no knowledge base at " + path);
  }
  std::unique_ptr<StoreLock> lock;
  if (options.exclusive && !options.read_only) {
    AFF_ASSIGN_OR_RETURN(auto acquired, StoreLock::Acquire(path));
    lock = std::move(acquired);
  }
  std::error_code size_error;
  if (FileExists(path) && std::filesystem::file_size(path, size_error) == 0 && !size_error) {
    return core::FailedPrecondition(
        path +
        " is an empty file (0 bytes), not a knowledge base; remove it to start a new one "
        "or restore a backup");
  }
  int flags = options.read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (!options.read_only && options.create_if_missing) flags |= SQLITE_OPEN_CREATE;
  flags |= SQLITE_OPEN_NOMUTEX;  // Impl::mu serialises the connection's users

  AFF_ASSIGN_OR_RETURN(auto db, Database::Open(path, flags));
  const int rc = sqlite3_busy_timeout(db.get(), options.busy_timeout_ms);
  if (rc != SQLITE_OK) return sqlite::ToStatus(rc, db.get(), "busy_timeout");
  // Refuse a newer (or foreign) schema before changing anything in the file.
  auto version = CheckSchema(db);
  if (!version.ok())
    return Status(version.status().code(), path + ": " + version.status().message());
  AFF_RETURN_IF_ERROR(ConfigureConnection(db, options));
  const bool migrating = *version < CurrentSchemaVersion();
  if (options.quick_check_on_open && (!options.check_while_loading || migrating)) {
    Status check = RunCheck(db, "PRAGMA quick_check");
    if (!check.ok()) return Status(check.code(), path + ": " + check.message());
  }
  if (migrating) {
    if (options.read_only) {
      return core::FailedPrecondition(
          path + ": database schema v" + std::to_string(*version) + " needs migrating to v" +
          std::to_string(CurrentSchemaVersion()) + "; open it read-write once");
    }
    Status migrated = Migrate(db);
    if (!migrated.ok()) return Status(migrated.code(), path + ": " + migrated.message());
  }

  std::unique_ptr<SqliteStore> store(new SqliteStore());
  store->path_ = path;
  store->impl_ = std::make_unique<Impl>();
  store->impl_->options = options;
  if (options.quick_check_on_open && options.check_while_loading && !migrating) {
    store->impl_->open_check =
        std::async(std::launch::async, QuickCheckOnOwnConnection, path, options.busy_timeout_ms);
  }
  store->impl_->db = std::move(db);
  store->impl_->lock = std::move(lock);
  AFF_RETURN_IF_ERROR(store->impl_->Prepare());
  if (!options.read_only) AFF_RETURN_IF_ERROR(store->impl_->StampMetadataChecksums());
  return store;
}

SqliteStore::~SqliteStore() = default;

StatusOr<std::vector<StoredInstance>> SqliteStore::LoadAll() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_ASSIGN_OR_RETURN(auto loaded, impl_->Load(Selection::kAll, 0));
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  return loaded;
}

StatusOr<std::vector<StoredInstance>> SqliteStore::LoadAllWithoutClouds() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_ASSIGN_OR_RETURN(auto loaded, impl_->Load(Selection::kAll, 0, /*with_clouds=*/false));
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  return loaded;
}

StatusOr<std::vector<std::pair<core::InstanceId, core::Points>>> SqliteStore::LoadClouds(
    core::InstanceId after_id, int limit) const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_ASSIGN_OR_RETURN(Statement page, Statement::Prepare(impl_->db.get(), kCloudPageSql));
  AFF_RETURN_IF_ERROR(page.BindInt64(1, after_id));
  AFF_RETURN_IF_ERROR(page.BindInt64(2, limit > 0 ? limit : -1));  // SQLite: -1 = no limit
  std::vector<std::pair<core::InstanceId, core::Points>> clouds;
  for (;;) {
    AFF_ASSIGN_OR_RETURN(const bool row, page.Step());
    if (!row) return clouds;
    const core::InstanceId id = page.ColumnInt64(0);
    AFF_ASSIGN_OR_RETURN(
        core::Points cloud,
        DecodeStoredCloud(id, page.ColumnInt64(2), page.ColumnInt64(3), page.ColumnBlob(4)));
    clouds.emplace_back(id, std::move(cloud));
  }
}

std::vector<std::int64_t> SqliteStore::TakeOwnCommits() { return impl_->own_commits.Take(); }

StatusOr<std::int64_t> SqliteStore::PruneChanges() {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_ASSIGN_OR_RETURN(Transaction transaction, Transaction::BeginImmediate(impl_->db));
  AFF_ASSIGN_OR_RETURN(const std::int64_t latest, impl_->db.QueryInt(kLatestChangeSql));
  AFF_ASSIGN_OR_RETURN(const std::string pruned, impl_->ReadStateValue(kPrunedThroughKey));
  const std::int64_t floor =
      PruneFloor(latest, impl_->options.change_window, ParsePrunedThrough(pruned));
  if (floor == 0) return std::int64_t{0};
  AFF_ASSIGN_OR_RETURN(Statement prune, Statement::Prepare(impl_->db.get(), kPruneChangesSql));
  AFF_RETURN_IF_ERROR(prune.BindInt64(1, floor));
  AFF_RETURN_IF_ERROR(prune.Run());
  const std::int64_t deleted = sqlite3_changes(impl_->db.get());
  AFF_RETURN_IF_ERROR(impl_->upsert_state.BindText(1, kPrunedThroughKey));
  AFF_RETURN_IF_ERROR(impl_->upsert_state.BindBlob(2, std::to_string(floor)));
  AFF_RETURN_IF_ERROR(impl_->upsert_state.Run());
  AFF_RETURN_IF_ERROR(transaction.Commit());
  return deleted;
}

StatusOr<std::optional<StoredInstance>> SqliteStore::Get(core::InstanceId id) const {
  if (id <= 0) return std::optional<StoredInstance>();
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_ASSIGN_OR_RETURN(auto loaded, impl_->Load(Selection::kOne, id));
  if (loaded.empty()) return std::optional<StoredInstance>();
  return std::optional<StoredInstance>(std::move(loaded.front()));
}

StatusOr<LearnerState> SqliteStore::LoadLearnerState() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_ASSIGN_OR_RETURN(auto value, impl_->ReadStateValue(kLearnerStateKey));
  if (value.empty()) return LearnerState{};
  return DecodeLearnerState(value);
}

Status SqliteStore::SetMarker(const std::string& key, const std::string& value) {
  if (key.empty() || key == kLearnerStateKey) return core::InvalidArgument("reserved marker key");
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_ASSIGN_OR_RETURN(auto transaction, Transaction::BeginImmediate(impl_->db));
  const std::string sql = value.empty() ? "DELETE FROM learner_state WHERE key = ?1"
                                        : "INSERT OR REPLACE INTO learner_state(key, value) "
                                          "VALUES(?1, CAST(?2 AS BLOB))";
  AFF_ASSIGN_OR_RETURN(auto statement, Statement::Prepare(impl_->db.get(), sql.c_str()));
  AFF_RETURN_IF_ERROR(statement.BindText(1, std::string(kMarkerPrefix) + key));
  if (!value.empty()) AFF_RETURN_IF_ERROR(statement.BindText(2, value));
  AFF_RETURN_IF_ERROR(statement.Run());
  AFF_ASSIGN_OR_RETURN(const std::int64_t seq, impl_->BumpChange());
  return impl_->own_commits.Note(transaction.Commit(), seq);
}

StatusOr<std::string> SqliteStore::GetMarker(const std::string& key) const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  return impl_->ReadStateValue(std::string(kMarkerPrefix) + key);
}

StatusOr<core::InstanceId> SqliteStore::CommitTeach(const core::TeachPlan& plan,
                                                    const core::Instance& candidate,
                                                    const InstanceMetadata& metadata,
                                                    const LearnerState& state) {
  std::vector<std::string> labels;
  std::vector<EncodedBlob> blobs;
  if (plan.store) {
    AFF_ASSIGN_OR_RETURN(auto normalized, NormalizedLabels(candidate.labels));
    labels = std::move(normalized);
    blobs = EncodeRepresentation(candidate.representation);  // before taking the lock
  }
  const std::string encoded_state = EncodeLearnerState(state);

  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_ASSIGN_OR_RETURN(auto transaction, Transaction::BeginImmediate(impl_->db));
  AFF_ASSIGN_OR_RETURN(auto seq, impl_->BumpChange());
  core::InstanceId id = 0;
  if (plan.store) {
    AFF_ASSIGN_OR_RETURN(auto inserted,
                         impl_->InsertInstance(0, labels, metadata, plan.new_record, blobs));
    id = inserted;
    AFF_RETURN_IF_ERROR(impl_->RecordChange(seq, id, "add"));
  }
  for (const auto& [update_id, record] : plan.record_updates) {
    AFF_RETURN_IF_ERROR(impl_->update_record.BindInt64(1, update_id));
    AFF_RETURN_IF_ERROR(impl_->update_record.BindInt64(2, record.attempts));
    AFF_RETURN_IF_ERROR(impl_->update_record.BindInt64(3, record.successes));
    AFF_RETURN_IF_ERROR(impl_->update_record.Run());
    if (sqlite3_changes(impl_->db.get()) > 0) {
      AFF_RETURN_IF_ERROR(impl_->RecordChange(seq, update_id, "record"));
    }
  }
  for (core::InstanceId drop : plan.drops) {
    AFF_RETURN_IF_ERROR(impl_->delete_instance.BindInt64(1, drop));
    AFF_RETURN_IF_ERROR(impl_->delete_instance.Run());
    if (sqlite3_changes(impl_->db.get()) > 0) {
      AFF_RETURN_IF_ERROR(impl_->RecordChange(seq, drop, "remove"));
    }
  }
  AFF_RETURN_IF_ERROR(impl_->upsert_state.BindText(1, kLearnerStateKey));
  AFF_RETURN_IF_ERROR(impl_->upsert_state.BindBlob(2, encoded_state));
  AFF_RETURN_IF_ERROR(impl_->upsert_state.Run());
  AFF_RETURN_IF_ERROR(impl_->own_commits.Note(transaction.Commit(), seq));
  return id;
}

StatusOr<int> SqliteStore::Remove(const std::vector<core::InstanceId>& ids) {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_ASSIGN_OR_RETURN(auto transaction, Transaction::BeginImmediate(impl_->db));
  AFF_ASSIGN_OR_RETURN(auto seq, impl_->BumpChange());
  int removed = 0;
  for (core::InstanceId id : ids) {
    AFF_RETURN_IF_ERROR(impl_->delete_instance.BindInt64(1, id));
    AFF_RETURN_IF_ERROR(impl_->delete_instance.Run());
    const int changed = sqlite3_changes(impl_->db.get());
    removed += changed;
    if (changed > 0) AFF_RETURN_IF_ERROR(impl_->RecordChange(seq, id, "remove"));
  }
  AFF_RETURN_IF_ERROR(impl_->own_commits.Note(transaction.Commit(), seq));
  return removed;
}

StatusOr<std::vector<core::InstanceId>> SqliteStore::ListIds(const ListQuery& query) const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  const char* sql =
      query.label.empty()
          ? "SELECT id FROM instances WHERE id > ?1 ORDER BY id LIMIT ?2"
          : "SELECT instance_id FROM instance_labels WHERE label = ?3 AND instance_id > ?1 "
            "ORDER BY instance_id LIMIT ?2";
  AFF_ASSIGN_OR_RETURN(auto statement, Statement::Prepare(impl_->db.get(), sql));
  AFF_RETURN_IF_ERROR(statement.BindInt64(1, query.after_id));
  AFF_RETURN_IF_ERROR(statement.BindInt64(2, query.limit > 0 ? query.limit : -1));
  if (!query.label.empty()) AFF_RETURN_IF_ERROR(statement.BindText(3, query.label));
  return ColumnIds(statement);
}

StatusOr<std::int64_t> SqliteStore::Count() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  return impl_->db.QueryInt("SELECT count(*) FROM instances");
}

StatusOr<std::map<std::string, int>> SqliteStore::CountByLabel() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_ASSIGN_OR_RETURN(
      auto statement,
      Statement::Prepare(impl_->db.get(),
                         "SELECT label, count(*) FROM instance_labels GROUP BY label"));
  std::map<std::string, int> counts;
  for (;;) {
    AFF_ASSIGN_OR_RETURN(auto row, statement.Step());
    if (!row) return counts;
    counts[std::string(statement.ColumnText(0))] = static_cast<int>(statement.ColumnInt64(1));
  }
}

StatusOr<ChangeBatch> SqliteStore::ChangesSince(std::int64_t seq) const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_ASSIGN_OR_RETURN(auto transaction, Transaction::BeginRead(impl_->db));
  ChangeBatch batch;
  AFF_ASSIGN_OR_RETURN(auto latest, impl_->db.QueryInt(kLatestChangeSql));
  batch.latest_seq = latest;
  if (batch.latest_seq <= seq) return batch;
  AFF_ASSIGN_OR_RETURN(const std::string pruned, impl_->ReadStateValue(kPrunedThroughKey));
  if (seq < ParsePrunedThrough(pruned)) {
    batch.reload = true;
    return batch;
  }
  AFF_ASSIGN_OR_RETURN(auto added, impl_->LoadRows(Selection::kAddedSince, seq));
  batch.added = std::move(added);
  AFF_ASSIGN_OR_RETURN(auto removed, impl_->RemovedIds(seq));
  batch.removed = std::move(removed);
  AFF_ASSIGN_OR_RETURN(auto records, Statement::Prepare(impl_->db.get(), kRecordsSinceSql));
  AFF_RETURN_IF_ERROR(records.BindInt64(1, seq));
  for (;;) {
    AFF_ASSIGN_OR_RETURN(auto row, records.Step());
    if (!row) break;
    batch.record_updates.push_back(
        {records.ColumnInt64(0),
         {static_cast<int>(records.ColumnInt64(1)), static_cast<int>(records.ColumnInt64(2))}});
  }
  return batch;
}

StatusOr<bool> SqliteStore::WaitForChange(std::int64_t seq, int timeout_ms) const {
  // Another process's commit is only visible in the file, so this polls the change head.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    StatusOr<std::int64_t> latest = [&]() -> StatusOr<std::int64_t> {
      std::lock_guard<std::mutex> lock(impl_->mu);
      AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
      return impl_->db.QueryInt(kLatestChangeSql);
    }();
    if (!latest.ok()) return latest.status();
    if (*latest > seq) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

StatusOr<StoreSnapshot> SqliteStore::Export() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_ASSIGN_OR_RETURN(auto transaction, Transaction::BeginRead(impl_->db));
  StoreSnapshot snapshot;
  AFF_ASSIGN_OR_RETURN(auto instances, impl_->LoadRows(Selection::kAll, 0));
  snapshot.instances = std::move(instances);
  AFF_ASSIGN_OR_RETURN(auto state, impl_->ReadStateValue(kLearnerStateKey));
  if (!state.empty()) {
    AFF_ASSIGN_OR_RETURN(auto decoded, DecodeLearnerState(state));
    snapshot.state = std::move(decoded);
  }
  AFF_ASSIGN_OR_RETURN(auto markers, Statement::Prepare(impl_->db.get(), kMarkersSql));
  for (;;) {
    AFF_ASSIGN_OR_RETURN(auto row, markers.Step());
    if (!row) break;
    snapshot.markers[std::string(markers.ColumnText(0))] = std::string(markers.ColumnBlob(1));
  }
  AFF_ASSIGN_OR_RETURN(
      auto last,
      impl_->db.QueryInt(
          "SELECT max(coalesce((SELECT seq FROM sqlite_sequence WHERE name = 'instances'), 0), "
          "coalesce((SELECT max(id) FROM instances), 0))"));
  snapshot.last_assigned_id = last;
  return snapshot;
}

Status SqliteStore::Import(const StoreSnapshot& snapshot) {
  std::vector<std::vector<std::string>> labels;
  for (const StoredInstance& s : snapshot.instances) {
    auto normalized = NormalizedLabels(s.instance.labels);
    if (!normalized.ok()) return InstanceError(s.instance.id, normalized.status());
    labels.push_back(std::move(normalized).value());
  }
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_ASSIGN_OR_RETURN(auto transaction, Transaction::BeginImmediate(impl_->db));
  AFF_ASSIGN_OR_RETURN(auto held, impl_->db.QueryInt(kHeldRowsSql));
  if (held != 0) {
    return core::FailedPrecondition(path_ + " is not empty: import only into a new store");
  }
  AFF_ASSIGN_OR_RETURN(auto seq, impl_->BumpChange());
  for (std::size_t i = 0; i < snapshot.instances.size(); ++i) {
    const StoredInstance& s = snapshot.instances[i];
    auto inserted = impl_->InsertInstance(s.instance.id, labels[i], s.metadata, s.instance.record,
                                          EncodeRepresentation(s.instance.representation));
    if (!inserted.ok()) return InstanceError(s.instance.id, inserted.status());
    AFF_RETURN_IF_ERROR(impl_->RecordChange(seq, *inserted, "add"));
  }
  for (const auto& [key, value] : snapshot.markers) {
    if (value.empty()) continue;
    AFF_RETURN_IF_ERROR(impl_->upsert_state.BindText(1, std::string(kMarkerPrefix) + key));
    AFF_RETURN_IF_ERROR(impl_->upsert_state.BindBlob(2, value));
    AFF_RETURN_IF_ERROR(impl_->upsert_state.Run());
  }
  AFF_RETURN_IF_ERROR(impl_->upsert_state.BindText(1, kLearnerStateKey));
  AFF_RETURN_IF_ERROR(impl_->upsert_state.BindBlob(2, EncodeLearnerState(snapshot.state)));
  AFF_RETURN_IF_ERROR(impl_->upsert_state.Run());
  // AUTOINCREMENT's high-water mark: ids up to last_assigned_id were used in the source.
  AFF_ASSIGN_OR_RETURN(
      auto floor,
      Statement::Prepare(
          impl_->db.get(),
          "INSERT INTO sqlite_sequence(name, seq) SELECT 'instances', ?1 WHERE NOT EXISTS("
          "SELECT 1 FROM sqlite_sequence WHERE name = 'instances')"));
  AFF_RETURN_IF_ERROR(floor.BindInt64(1, snapshot.last_assigned_id));
  AFF_RETURN_IF_ERROR(floor.Run());
  AFF_ASSIGN_OR_RETURN(
      auto raise,
      Statement::Prepare(impl_->db.get(),
                         "UPDATE sqlite_sequence SET seq = max(seq, ?1) WHERE name = 'instances'"));
  AFF_RETURN_IF_ERROR(raise.BindInt64(1, snapshot.last_assigned_id));
  AFF_RETURN_IF_ERROR(raise.Run());
  return impl_->own_commits.Note(transaction.Commit(), seq);
}

Status SqliteStore::IntegrityCheck() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_RETURN_IF_ERROR(RunCheck(impl_->db, "PRAGMA integrity_check"));
  // foreign_key_check answers one row per orphan and nothing when all is well.
  AFF_ASSIGN_OR_RETURN(auto orphans,
                       impl_->db.QueryInt("SELECT count(*) FROM pragma_foreign_key_check"));
  if (orphans != 0) {
    return core::DataLoss(std::to_string(orphans) + " rows reference missing instances");
  }
  AFF_ASSIGN_OR_RETURN(const std::int64_t incomplete, impl_->db.QueryInt(kIncompleteInstancesSql));
  return IncompleteInstancesFinding(incomplete);
}

Status SqliteStore::Backup(const std::string& destination_path) const {
  return WriteBackupFile(destination_path, [this](const std::string& partial) {
    // Its own read-only connection: a WAL reader, so the writer is never blocked by the copy.
    AFF_ASSIGN_OR_RETURN(auto db,
                         Database::Open(path_, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX));
    sqlite3_busy_timeout(db.get(), impl_->options.busy_timeout_ms);
    AFF_ASSIGN_OR_RETURN(auto vacuum, Statement::Prepare(db.get(), "VACUUM INTO ?1"));
    AFF_RETURN_IF_ERROR(vacuum.BindText(1, partial));
    return vacuum.Run();
  });
}

std::int64_t SqliteStore::SizeBytes() const { return FileSize(path_) + FileSize(path_ + "-wal"); }

Status SqliteStore::PutTaughtCloud(core::InstanceId id, std::string_view bytes) {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_ASSIGN_OR_RETURN(Transaction transaction, Transaction::BeginImmediate(impl_->db));
  AFF_ASSIGN_OR_RETURN(Statement exists, Statement::Prepare(impl_->db.get(), kInstanceExistsSql));
  AFF_RETURN_IF_ERROR(exists.BindInt64(1, id));
  AFF_ASSIGN_OR_RETURN(const bool row, exists.Step());
  if (!row || exists.ColumnInt64(0) == 0) {
    return core::NotFound("no instance with id " + std::to_string(id));
  }
  AFF_ASSIGN_OR_RETURN(Statement put, Statement::Prepare(impl_->db.get(), kPutTaughtCloudSql));
  AFF_RETURN_IF_ERROR(put.BindInt64(1, id));
  AFF_RETURN_IF_ERROR(put.BindInt64(2, Crc32(bytes)));
  AFF_RETURN_IF_ERROR(put.BindBlob(3, bytes));
  AFF_RETURN_IF_ERROR(put.Run());
  return transaction.Commit();
}

StatusOr<std::optional<std::string>> SqliteStore::GetTaughtCloud(core::InstanceId id) const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  AFF_RETURN_IF_ERROR(impl_->AwaitOpenCheck());
  AFF_ASSIGN_OR_RETURN(Statement get, Statement::Prepare(impl_->db.get(), kGetTaughtCloudSql));
  AFF_RETURN_IF_ERROR(get.BindInt64(1, id));
  AFF_ASSIGN_OR_RETURN(const bool row, get.Step());
  if (!row) return std::optional<std::string>();
  return CheckedTaughtCloud(id, get.ColumnInt64(0), get.ColumnBlob(1));
}

}  // namespace affordance::storage
