#include "storage/postgres_store.h"

#include <poll.h>

#include <chrono>
#include <limits>
#include <mutex>

#include "storage/backup_file.h"
#include "storage/crc32.h"
#include "storage/own_commits.h"
#include "storage/pg_connection.h"
#include "storage/postgres_locator.h"
#include "storage/postgres_schema.h"
#include "storage/representation_codec.h"
#include "storage/schema.h"
#include "storage/sqlite_store.h"
#include "storage/store_queries.h"
#include "storage/stored_instance.h"

namespace affordance::storage {
namespace {

using core::Status;
using core::StatusOr;

constexpr const char* kChannel = "affordance_changes";
constexpr const char* kReadTransaction = "BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY";
constexpr int kBlobPage = 3000;  // representation rows a load holds at once (1 000 instances)

Status Prefixed(const std::string& shown, const Status& status) {
  return Status(status.code(), shown + ": " + status.message());
}

// The SET statements every connection runs first.
std::string SessionSetup(const StoreOptions& options) {
  std::string setup =
      "SET statement_timeout = " + std::to_string(std::max(0, options.statement_timeout_ms)) +
      "; SET client_min_messages = warning;";
  if (!options.durable) setup += " SET synchronous_commit = off;";
  if (options.read_only) setup += " SET default_transaction_read_only = on;";
  return setup;
}

// One write: a pooled connection, a transaction on it and the change sequence the write takes.
// Taking the sequence locks the change head until commit, so concurrent writers commit in sequence
// order and a follower reading ChangesSince never skips one.
struct Write {
  pg::Pool::Lease connection;
  pg::Transaction transaction;
  std::int64_t seq;
};

StatusOr<Write> BeginWrite(pg::Pool& pool) {
  AFF_ASSIGN_OR_RETURN(auto connection, pool.Acquire());
  AFF_ASSIGN_OR_RETURN(auto transaction, pg::Transaction::Begin(*connection));
  AFF_ASSIGN_OR_RETURN(auto seq, connection->QueryInt(kBumpChangeSql));
  return Write{std::move(connection), std::move(transaction), seq};
}

std::vector<pg::Param> Bound(Selection selection, std::int64_t bound) {
  if (selection == Selection::kAll) return {};
  return {pg::Int(bound)};
}

// Loads the selected instances, ordered by id, inside the caller's transaction. Without clouds:
// see KnowledgeStore::LoadAllWithoutClouds (kAll only).
StatusOr<std::vector<StoredInstance>> LoadRows(pg::Connection& c, Selection selection,
                                               std::int64_t bound, bool with_clouds = true) {
  const std::vector<pg::Param> params = Bound(selection, bound);
  AFF_ASSIGN_OR_RETURN(
      auto rows,
      c.Exec(kSelectInstancesSql + SelectionCondition(selection, "id") + " ORDER BY id", params));
  std::vector<StoredInstance> result(static_cast<std::size_t>(rows.rows()));
  std::vector<std::optional<std::int64_t>> metadata_crcs;
  for (int r = 0; r < rows.rows(); ++r) {
    StoredInstance& stored = result[static_cast<std::size_t>(r)];
    stored.instance.id = rows.Int64(r, 0);
    stored.metadata.created_unix_ms = rows.Int64(r, 1);
    stored.metadata.name = std::string(rows.Bytes(r, 2));
    stored.metadata.source = std::string(rows.Bytes(r, 3));
    stored.metadata.note = std::string(rows.Bytes(r, 4));
    stored.instance.record.attempts = static_cast<int>(rows.Int64(r, 5));
    stored.instance.record.successes = static_cast<int>(rows.Int64(r, 6));
    metadata_crcs.push_back(rows.IsNull(r, 7) ? std::nullopt
                                              : std::optional<std::int64_t>(rows.Int64(r, 7)));
    stored.metadata.content_sha256 = std::string(rows.Bytes(r, 8));
  }
  AFF_ASSIGN_OR_RETURN(auto labels,
                       c.Exec(kSelectLabelsSql + SelectionCondition(selection, "instance_id") +
                                  " ORDER BY instance_id, label",
                              params));
  for (int r = 0; r < labels.rows(); ++r) {
    if (StoredInstance* stored = FindLoaded(result, labels.Int64(r, 0))) {
      stored->instance.labels.emplace_back(labels.Bytes(r, 1));
    }
  }
  for (std::size_t i = 0; i < result.size(); ++i) {
    AFF_RETURN_IF_ERROR(VerifyMetadata(result[i], metadata_crcs[i]));
  }
  std::vector<unsigned> kinds_seen(result.size(), 0);
  if (!with_clouds) {
    AFF_ASSIGN_OR_RETURN(const pg::Result sizes, c.Exec(kCloudSizesSql, {}));
    for (int r = 0; r < sizes.rows(); ++r) {
      StoredInstance* stored = FindLoaded(result, sizes.Int64(r, 0));
      if (stored == nullptr) continue;
      AFF_RETURN_IF_ERROR(NoteCloudSize(sizes.Int64(r, 1), sizes.Int64(r, 2), stored,
                                        &kinds_seen[stored - result.data()]));
    }
  }
  // The blobs in pages: the base's bytes are never all held at once beside their decoding.
  AFF_RETURN_IF_ERROR(c.ForEachPage(
      kSelectBlobsSql + SelectionCondition(selection, "instance_id") +
          (with_clouds ? " ORDER BY instance_id" : kExceptCloudsSql),
      params, kBlobPage, [&](const pg::Result& blobs) {
        for (int r = 0; r < blobs.rows(); ++r) {
          StoredInstance* stored = FindLoaded(result, blobs.Int64(r, 0));
          if (stored == nullptr) continue;
          AFF_RETURN_IF_ERROR(DecodeStoredBlob(blobs.Bytes(r, 1), blobs.Int64(r, 2),
                                               blobs.Int64(r, 3), blobs.Bytes(r, 4), stored,
                                               &kinds_seen[stored - result.data()]));
        }
        return Status::Ok();
      }));
  for (std::size_t i = 0; i < result.size(); ++i) {
    AFF_RETURN_IF_ERROR(FinishLoaded(&result[i], kinds_seen[i]));
  }
  return result;
}

// The value of a learner_state key; "" when absent.
StatusOr<std::string> ReadStateValue(pg::Connection& c, const std::string& key) {
  AFF_ASSIGN_OR_RETURN(auto rows,
                       c.Exec("SELECT value FROM learner_state WHERE key = $1", {pg::Text(key)}));
  if (rows.rows() == 0) return std::string();
  return std::string(rows.Bytes(0, 0));
}

StatusOr<LearnerState> ReadLearnerState(pg::Connection& c) {
  AFF_ASSIGN_OR_RETURN(auto value, ReadStateValue(c, kLearnerStateKey));
  if (value.empty()) return LearnerState{};
  return DecodeLearnerState(value);
}

Status WriteStateValue(pg::Connection& c, const std::string& key, const std::string& value) {
  return c.Run(
      "INSERT INTO learner_state(key, value) VALUES($1, $2) "
      "ON CONFLICT(key) DO UPDATE SET value = EXCLUDED.value",
      {pg::Text(key), pg::Bytes(value)});
}

Status RecordChange(pg::Connection& c, std::int64_t seq, core::InstanceId id, const char* kind) {
  return c.Run(
      "INSERT INTO changes(seq, instance_id, kind) VALUES($1, $2, $3) ON CONFLICT DO NOTHING",
      {pg::Int(seq), pg::Int(id), pg::Text(kind)});
}

// Delivered to every listener when the transaction commits (never when it rolls back).
Status Notify(pg::Connection& c, std::int64_t seq) {
  return c.Run("SELECT pg_notify($1, $2)", {pg::Text(kChannel), pg::Int(seq)});
}

// A text[] literal of `values` ({"a","b\"c"}), for unnest.
std::string TextArray(const std::vector<std::string>& values) {
  std::string literal = "{";
  for (const std::string& value : values) {
    if (literal.size() > 1) literal += ',';
    literal += '"';
    for (char ch : value) {
      if (ch == '"' || ch == '\\') literal += '\\';
      literal += ch;
    }
    literal += '"';
  }
  return literal + "}";
}

// Inserts one instance, its labels and blobs, and its 'add' change at `seq`, in one statement
// (one round trip); `id` 0 lets the sequence assign it. `labels` are normalised.
StatusOr<core::InstanceId> InsertInstance(pg::Connection& c, std::int64_t seq, core::InstanceId id,
                                          const std::vector<std::string>& labels,
                                          const InstanceMetadata& metadata,
                                          const core::ClassificationRecord& record,
                                          const std::vector<EncodedBlob>& blobs) {
  const std::int64_t created =
      metadata.created_unix_ms != 0 ? metadata.created_unix_ms : NowUnixMs();
  std::vector<pg::Param> params;
  auto next = [&params](pg::Param param) {
    params.push_back(std::move(param));
    return "$" + std::to_string(params.size());
  };
  std::string columns =
      "created_ms, name, source, note, attempts, successes, metadata_crc32, content_sha256";
  std::string values =
      next(pg::Int(created)) + ", " + next(pg::Text(metadata.name)) + ", " +
      next(pg::Text(metadata.source)) + ", " + next(pg::Text(metadata.note)) + ", " +
      next(pg::Int(record.attempts)) + ", " + next(pg::Int(record.successes)) + ", " +
      next(pg::Int(MetadataCrc(created, metadata.name, metadata.source, metadata.note, labels))) +
      ", " + next(pg::Text(metadata.content_sha256));
  if (id != 0) {
    columns += ", id";
    values += ", " + next(pg::Int(id));
  }
  std::string blob_rows;
  for (const auto& blob : blobs) {
    if (!blob_rows.empty()) blob_rows += ", ";
    blob_rows += "(" + next(pg::Text(BlobKindName(blob.kind))) + ", " +
                 next(pg::Int(blob.format_version)) + "::integer, " +
                 next(pg::Int(Crc32(blob.bytes))) + "::bigint, " + next(pg::Bytes(blob.bytes)) +
                 "::bytea)";
  }
  std::string sql = "WITH inst AS (INSERT INTO instances(" + columns + ") VALUES(" + values +
                    ") RETURNING id), labels AS (INSERT INTO instance_labels(instance_id, label) "
                    "SELECT inst.id, l FROM inst, unnest(" +
                    next(pg::Text(TextArray(labels))) + "::text[]) AS l)";
  if (!blob_rows.empty()) {
    sql +=
        ", blobs AS (INSERT INTO representations(instance_id, kind, format_version, crc32, "
        "data) SELECT inst.id, b.kind, b.version, b.crc, b.data FROM inst, (VALUES " +
        blob_rows + ") AS b(kind, version, crc, data))";
  }
  sql += ", change AS (INSERT INTO changes(seq, instance_id, kind) SELECT " + next(pg::Int(seq)) +
         ", inst.id, 'add' FROM inst) SELECT id FROM inst";
  return c.QueryInt(sql, params);
}

// Deletes one instance; records its removal at `seq` when it existed. Returns 1 or 0.
StatusOr<int> DeleteInstance(pg::Connection& c, std::int64_t seq, core::InstanceId id) {
  AFF_ASSIGN_OR_RETURN(auto deleted, c.Exec("DELETE FROM instances WHERE id = $1", {pg::Int(id)}));
  if (deleted.Affected() == 0) return 0;
  AFF_RETURN_IF_ERROR(RecordChange(c, seq, id, "remove"));
  return 1;
}

StatusOr<std::vector<core::InstanceId>> Ids(pg::Connection& c, const std::string& sql,
                                            const std::vector<pg::Param>& params) {
  AFF_ASSIGN_OR_RETURN(auto rows, c.Exec(sql, params));
  std::vector<core::InstanceId> ids;
  ids.reserve(static_cast<std::size_t>(rows.rows()));
  for (int r = 0; r < rows.rows(); ++r) ids.push_back(rows.Int64(r, 0));
  return ids;
}

}  // namespace

struct PostgresStore::Impl {
  std::string uri;
  StoreOptions options;
  std::unique_ptr<pg::Pool> pool;
  // WaitForChange's own connection, LISTENing on kChannel (opened on first use).
  mutable std::mutex listen_mu;
  mutable std::unique_ptr<pg::Connection> listener;
  OwnCommits own_commits;
};

StatusOr<std::unique_ptr<PostgresStore>> PostgresStore::Open(const std::string& uri,
                                                             const StoreOptions& options) {
  std::unique_ptr<PostgresStore> store(new PostgresStore());
  store->shown_ = RedactLocator(uri);
  store->impl_ = std::make_unique<Impl>();
  store->impl_->uri = uri;
  store->impl_->options = options;
  store->impl_->pool = std::make_unique<pg::Pool>(uri, store->shown_, options.max_connections,
                                                  options.statement_timeout_ms,
                                                  options.connect_timeout_s, SessionSetup(options));
  auto connection = store->impl_->pool->Acquire();
  if (!connection.ok()) return connection.status();  // names the redacted URI already
  auto version = CheckPostgresSchema(**connection);
  if (!version.ok()) return Prefixed(store->shown_, version.status());
  if (*version == 0 && !options.create_if_missing) {
    return core::NotFound("no knowledge base at " + store->shown_);
  }
  if (*version < CurrentSchemaVersion()) {
    if (options.read_only) {
      return core::FailedPrecondition(store->shown_ + ": database schema v" +
                                      std::to_string(*version) + " needs migrating to v" +
                                      std::to_string(CurrentSchemaVersion()) +
                                      "; open it read-write once");
    }
    Status migrated = MigratePostgres(**connection);
    if (!migrated.ok()) return Prefixed(store->shown_, migrated);
  }
  return store;
}

PostgresStore::~PostgresStore() = default;

StatusOr<std::vector<StoredInstance>> PostgresStore::LoadAll() const {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  AFF_ASSIGN_OR_RETURN(auto transaction, pg::Transaction::Begin(*c, kReadTransaction));
  return LoadRows(*c, Selection::kAll, 0);
}

StatusOr<std::vector<StoredInstance>> PostgresStore::LoadAllWithoutClouds() const {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  AFF_ASSIGN_OR_RETURN(auto transaction, pg::Transaction::Begin(*c, kReadTransaction));
  return LoadRows(*c, Selection::kAll, 0, /*with_clouds=*/false);
}

StatusOr<std::vector<std::pair<core::InstanceId, core::Points>>> PostgresStore::LoadClouds(
    core::InstanceId after_id, int limit) const {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  AFF_ASSIGN_OR_RETURN(
      const pg::Result page,
      c->Exec(kCloudPageSql,
              {pg::Int(after_id), pg::Int(limit > 0 ? limit : std::numeric_limits<int>::max())}));
  std::vector<std::pair<core::InstanceId, core::Points>> clouds;
  for (int r = 0; r < page.rows(); ++r) {
    const core::InstanceId id = page.Int64(r, 0);
    AFF_ASSIGN_OR_RETURN(core::Points cloud, DecodeStoredCloud(id, page.Int64(r, 2),
                                                               page.Int64(r, 3), page.Bytes(r, 4)));
    clouds.emplace_back(id, std::move(cloud));
  }
  return clouds;
}

std::vector<std::int64_t> PostgresStore::TakeOwnCommits() { return impl_->own_commits.Take(); }

StatusOr<std::int64_t> PostgresStore::PruneChanges() {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  AFF_ASSIGN_OR_RETURN(auto transaction, pg::Transaction::Begin(*c));
  // The change head's row lock keeps commits (and other pruners) out until this one ends.
  AFF_ASSIGN_OR_RETURN(const std::int64_t latest,
                       c->QueryInt(std::string(kLatestChangeSql) + " FOR UPDATE"));
  AFF_ASSIGN_OR_RETURN(const std::string pruned, ReadStateValue(*c, kPrunedThroughKey));
  const std::int64_t floor =
      PruneFloor(latest, impl_->options.change_window, ParsePrunedThrough(pruned));
  if (floor == 0) return std::int64_t{0};
  AFF_ASSIGN_OR_RETURN(const std::int64_t deleted,
                       c->QueryInt("WITH pruned AS (" + std::string(kPruneChangesSql) +
                                       " RETURNING 1) SELECT count(*) FROM pruned",
                                   {pg::Int(floor)}));
  AFF_RETURN_IF_ERROR(WriteStateValue(*c, kPrunedThroughKey, std::to_string(floor)));
  AFF_RETURN_IF_ERROR(transaction.Commit());
  return deleted;
}

StatusOr<std::optional<StoredInstance>> PostgresStore::Get(core::InstanceId id) const {
  if (id <= 0) return std::optional<StoredInstance>();
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  AFF_ASSIGN_OR_RETURN(auto transaction, pg::Transaction::Begin(*c, kReadTransaction));
  AFF_ASSIGN_OR_RETURN(auto loaded, LoadRows(*c, Selection::kOne, id));
  if (loaded.empty()) return std::optional<StoredInstance>();
  return std::optional<StoredInstance>(std::move(loaded.front()));
}

StatusOr<LearnerState> PostgresStore::LoadLearnerState() const {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  return ReadLearnerState(*c);
}

Status PostgresStore::SetMarker(const std::string& key, const std::string& value) {
  if (key.empty() || key == kLearnerStateKey) return core::InvalidArgument("reserved marker key");
  AFF_ASSIGN_OR_RETURN(Write write, BeginWrite(*impl_->pool));
  pg::Connection& c = *write.connection;
  const std::string stored_key = kMarkerPrefix + key;
  AFF_RETURN_IF_ERROR(
      value.empty() ? c.Run("DELETE FROM learner_state WHERE key = $1", {pg::Text(stored_key)})
                    : WriteStateValue(c, stored_key, value));
  AFF_RETURN_IF_ERROR(Notify(c, write.seq));
  return impl_->own_commits.Note(write.transaction.Commit(), write.seq);
}

StatusOr<std::string> PostgresStore::GetMarker(const std::string& key) const {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  return ReadStateValue(*c, kMarkerPrefix + key);
}

StatusOr<core::InstanceId> PostgresStore::CommitTeach(const core::TeachPlan& plan,
                                                      const core::Instance& candidate,
                                                      const InstanceMetadata& metadata,
                                                      const LearnerState& state) {
  std::vector<std::string> labels;
  std::vector<EncodedBlob> blobs;
  if (plan.store) {
    AFF_ASSIGN_OR_RETURN(auto normalized, NormalizedLabels(candidate.labels));
    labels = std::move(normalized);
    blobs = EncodeRepresentation(candidate.representation);
  }
  const std::string encoded_state = EncodeLearnerState(state);

  AFF_ASSIGN_OR_RETURN(Write write, BeginWrite(*impl_->pool));
  pg::Connection& c = *write.connection;
  core::InstanceId id = 0;
  if (plan.store) {
    AFF_ASSIGN_OR_RETURN(auto inserted,
                         InsertInstance(c, write.seq, 0, labels, metadata, plan.new_record, blobs));
    id = inserted;
  }
  for (const auto& [update_id, record] : plan.record_updates) {
    AFF_ASSIGN_OR_RETURN(
        auto updated,
        c.Exec("UPDATE instances SET attempts = $2, successes = $3 WHERE id = $1",
               {pg::Int(update_id), pg::Int(record.attempts), pg::Int(record.successes)}));
    if (updated.Affected() > 0)
      AFF_RETURN_IF_ERROR(RecordChange(c, write.seq, update_id, "record"));
  }
  for (core::InstanceId drop : plan.drops) {
    AFF_RETURN_IF_ERROR(DeleteInstance(c, write.seq, drop).status());
  }
  AFF_RETURN_IF_ERROR(c.Run(
      "WITH state AS (INSERT INTO learner_state(key, value) VALUES($1, $2) ON CONFLICT(key) DO "
      "UPDATE SET value = EXCLUDED.value) SELECT pg_notify($3, $4)",
      {pg::Text(kLearnerStateKey), pg::Bytes(encoded_state), pg::Text(kChannel),
       pg::Int(write.seq)}));
  AFF_RETURN_IF_ERROR(impl_->own_commits.Note(write.transaction.Commit(), write.seq));
  return id;
}

StatusOr<int> PostgresStore::Remove(const std::vector<core::InstanceId>& ids) {
  AFF_ASSIGN_OR_RETURN(Write write, BeginWrite(*impl_->pool));
  pg::Connection& c = *write.connection;
  int removed = 0;
  for (core::InstanceId id : ids) {
    AFF_ASSIGN_OR_RETURN(auto dropped, DeleteInstance(c, write.seq, id));
    removed += dropped;
  }
  AFF_RETURN_IF_ERROR(Notify(c, write.seq));
  AFF_RETURN_IF_ERROR(impl_->own_commits.Note(write.transaction.Commit(), write.seq));
  return removed;
}

StatusOr<std::vector<core::InstanceId>> PostgresStore::ListIds(const ListQuery& query) const {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  const std::int64_t limit =
      query.limit > 0 ? query.limit : std::numeric_limits<std::int64_t>::max();
  if (query.label.empty()) {
    return Ids(*c, "SELECT id FROM instances WHERE id > $1 ORDER BY id LIMIT $2",
               {pg::Int(query.after_id), pg::Int(limit)});
  }
  return Ids(*c,
             "SELECT instance_id FROM instance_labels WHERE label = $3 AND instance_id > $1 "
             "ORDER BY instance_id LIMIT $2",
             {pg::Int(query.after_id), pg::Int(limit), pg::Text(query.label)});
}

StatusOr<std::int64_t> PostgresStore::Count() const {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  return c->QueryInt("SELECT count(*) FROM instances");
}

StatusOr<std::map<std::string, int>> PostgresStore::CountByLabel() const {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  AFF_ASSIGN_OR_RETURN(auto rows,
                       c->Exec("SELECT label, count(*) FROM instance_labels GROUP BY label"));
  std::map<std::string, int> counts;
  for (int r = 0; r < rows.rows(); ++r) {
    counts[std::string(rows.Bytes(r, 0))] = static_cast<int>(rows.Int64(r, 1));
  }
  return counts;
}

Status PostgresStore::IntegrityCheck() const {
  // Foreign keys and CHECK constraints hold by construction on a server; what can still be
  // wrong is an instance without its labels or its three blobs.
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  AFF_ASSIGN_OR_RETURN(const std::int64_t incomplete, c->QueryInt(kIncompleteInstancesSql));
  return IncompleteInstancesFinding(incomplete);
}

Status PostgresStore::Backup(const std::string& destination_path) const {
  // A consistent snapshot (one REPEATABLE READ transaction) copied into a new SQLite file: a
  // knowledge base any daemon or affordance-admin opens. The server's own tools (pg_dump,
  // WAL archiving) remain the way to back the database itself up.
  return WriteBackupFile(destination_path, [this](const std::string& partial) {
    AFF_ASSIGN_OR_RETURN(auto snapshot, Export());
    AFF_ASSIGN_OR_RETURN(auto copy, SqliteStore::Open(partial, StoreOptions{}));
    return (copy)->Import(snapshot);  // durable when it returns; closing checkpoints the WAL
  });
}

std::int64_t PostgresStore::SizeBytes() const {
  auto c = impl_->pool->Acquire();
  if (!c.ok()) return 0;
  auto size = (*c)->QueryInt("SELECT pg_database_size(current_database())");
  return size.ok() ? *size : 0;
}

StatusOr<ChangeBatch> PostgresStore::ChangesSince(std::int64_t seq) const {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  AFF_ASSIGN_OR_RETURN(auto transaction, pg::Transaction::Begin(*c, kReadTransaction));
  ChangeBatch batch;
  AFF_ASSIGN_OR_RETURN(auto latest, c->QueryInt(kLatestChangeSql));
  batch.latest_seq = latest;
  if (batch.latest_seq <= seq) return batch;
  AFF_ASSIGN_OR_RETURN(const std::string pruned, ReadStateValue(*c, kPrunedThroughKey));
  if (seq < ParsePrunedThrough(pruned)) {
    batch.reload = true;
    return batch;
  }
  AFF_ASSIGN_OR_RETURN(auto added, LoadRows(*c, Selection::kAddedSince, seq));
  batch.added = std::move(added);
  AFF_ASSIGN_OR_RETURN(auto removed, Ids(*c, kRemovedSinceSql, {pg::Int(seq)}));
  batch.removed = std::move(removed);
  AFF_ASSIGN_OR_RETURN(auto records, c->Exec(kRecordsSinceSql, {pg::Int(seq)}));
  for (int r = 0; r < records.rows(); ++r) {
    batch.record_updates.push_back(
        {records.Int64(r, 0),
         {static_cast<int>(records.Int64(r, 1)), static_cast<int>(records.Int64(r, 2))}});
  }
  return batch;
}

StatusOr<bool> PostgresStore::WaitForChange(std::int64_t seq, int timeout_ms) const {
  std::lock_guard<std::mutex> lock(impl_->listen_mu);
  auto& listener = impl_->listener;
  auto fail = [&listener](const Status& status) {
    listener.reset();  // reconnected by the next call
    return status;
  };
  if (listener == nullptr) {
    AFF_ASSIGN_OR_RETURN(auto connected, pg::Connection::Connect(impl_->uri, shown_,
                                                                 impl_->options.connect_timeout_s,
                                                                 SessionSetup(impl_->options)));
    listener = std::move(connected);
    Status listening = listener->RunScript(std::string("LISTEN ") + kChannel);
    if (!listening.ok()) return fail(listening);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    // Listening before reading the head: a commit after this read is always notified.
    auto latest = listener->QueryInt(kLatestChangeSql);
    if (!latest.ok()) return fail(latest.status());
    if (*latest > seq) return true;
    bool notified = false;
    while (!notified) {
      while (PGnotify* notification = PQnotifies(listener->get())) {
        PQfreemem(notification);
        notified = true;
      }
      if (notified) break;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            deadline - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) return false;
      pollfd socket{PQsocket(listener->get()), POLLIN, 0};
      const int ready = ::poll(&socket, 1, static_cast<int>(left));
      if (ready < 0 && errno != EINTR) return fail(core::Unavailable("poll: lost the listener"));
      if (ready > 0 && PQconsumeInput(listener->get()) == 0) {
        return fail(core::Unavailable(
            shown_ + ": listener connection lost: " + PQerrorMessage(listener->get())));
      }
    }
  }
}

StatusOr<StoreSnapshot> PostgresStore::Export() const {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  AFF_ASSIGN_OR_RETURN(auto transaction, pg::Transaction::Begin(*c, kReadTransaction));
  StoreSnapshot snapshot;
  AFF_ASSIGN_OR_RETURN(auto instances, LoadRows(*c, Selection::kAll, 0));
  snapshot.instances = std::move(instances);
  AFF_ASSIGN_OR_RETURN(auto state, ReadLearnerState(*c));
  snapshot.state = std::move(state);
  AFF_ASSIGN_OR_RETURN(auto markers, c->Exec(kMarkersSql));
  for (int r = 0; r < markers.rows(); ++r) {
    snapshot.markers[std::string(markers.Bytes(r, 0))] = std::string(markers.Bytes(r, 1));
  }
  AFF_ASSIGN_OR_RETURN(
      auto last,
      c->QueryInt(
          "SELECT greatest(coalesce(pg_sequence_last_value(pg_get_serial_sequence('instances', "
          "'id')::regclass), 0), coalesce((SELECT max(id) FROM instances), 0))"));
  snapshot.last_assigned_id = last;
  return snapshot;
}

Status PostgresStore::Import(const StoreSnapshot& snapshot) {
  std::vector<std::vector<std::string>> labels;
  for (const StoredInstance& s : snapshot.instances) {
    auto normalized = NormalizedLabels(s.instance.labels);
    if (!normalized.ok()) return InstanceError(s.instance.id, normalized.status());
    labels.push_back(std::move(normalized).value());
  }
  AFF_ASSIGN_OR_RETURN(Write write, BeginWrite(*impl_->pool));
  pg::Connection& c = *write.connection;
  AFF_ASSIGN_OR_RETURN(auto held, c.QueryInt(kHeldRowsSql));
  if (held != 0) {
    return core::FailedPrecondition(shown_ + " is not empty: import only into a new store");
  }
  for (std::size_t i = 0; i < snapshot.instances.size(); ++i) {
    const StoredInstance& s = snapshot.instances[i];
    auto inserted =
        InsertInstance(c, write.seq, s.instance.id, labels[i], s.metadata, s.instance.record,
                       EncodeRepresentation(s.instance.representation));
    if (!inserted.ok()) return InstanceError(s.instance.id, inserted.status());
  }
  for (const auto& [key, value] : snapshot.markers) {
    if (!value.empty()) AFF_RETURN_IF_ERROR(WriteStateValue(c, kMarkerPrefix + key, value));
  }
  AFF_RETURN_IF_ERROR(WriteStateValue(c, kLearnerStateKey, EncodeLearnerState(snapshot.state)));
  // The sequence continues after every id the source ever assigned.
  AFF_RETURN_IF_ERROR(c.Run(
      "SELECT setval(pg_get_serial_sequence('instances', 'id'), greatest($1::bigint, "
      "coalesce((SELECT max(id) FROM instances), 0), 1), $1::bigint > 0 OR EXISTS(SELECT 1 FROM "
      "instances))",
      {pg::Int(snapshot.last_assigned_id)}));
  AFF_RETURN_IF_ERROR(Notify(c, write.seq));
  return impl_->own_commits.Note(write.transaction.Commit(), write.seq);
}

Status PostgresStore::PutTaughtCloud(core::InstanceId id, std::string_view bytes) {
  // Not a change of the knowledge base (no change sequence): a plain transaction.
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  AFF_ASSIGN_OR_RETURN(pg::Transaction transaction, pg::Transaction::Begin(*c));
  AFF_ASSIGN_OR_RETURN(const std::int64_t exists, c->QueryInt(kInstanceExistsSql, {pg::Int(id)}));
  if (exists == 0) return core::NotFound("no instance with id " + std::to_string(id));
  AFF_RETURN_IF_ERROR(
      c->Run(kPutTaughtCloudSql, {pg::Int(id), pg::Int(Crc32(bytes)), pg::Bytes(bytes)}));
  return transaction.Commit();
}

StatusOr<std::optional<std::string>> PostgresStore::GetTaughtCloud(core::InstanceId id) const {
  AFF_ASSIGN_OR_RETURN(auto c, impl_->pool->Acquire());
  AFF_ASSIGN_OR_RETURN(const pg::Result rows, c->Exec(kGetTaughtCloudSql, {pg::Int(id)}));
  if (rows.rows() == 0) return std::optional<std::string>();
  return CheckedTaughtCloud(id, rows.Int64(0, 0), rows.Bytes(0, 1));
}

}  // namespace affordance::storage
