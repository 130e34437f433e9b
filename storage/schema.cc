#include "storage/schema.h"

#include <string>
#include <vector>

namespace affordance::storage {
namespace {

// kMigrations[i] brings the schema from version i to version i + 1. Never edit a released step;
// append a new one.
const std::vector<const char*>& Migrations() {
  static const std::vector<const char*> kMigrations = {
      // v0 -> v1: instances, their labels, their representation blobs, the learner state.
      // AUTOINCREMENT: an id is never reused, so a client's stale id can never name a newer
      // instance.
      R"sql(
      CREATE TABLE instances(
        id INTEGER PRIMARY KEY AUTOINCREMENT,
        created_ms INTEGER NOT NULL,
        name TEXT NOT NULL DEFAULT '',
        source TEXT NOT NULL DEFAULT '',
        note TEXT NOT NULL DEFAULT '',
        attempts INTEGER NOT NULL DEFAULT 0 CHECK(attempts >= 0),
        successes INTEGER NOT NULL DEFAULT 0 CHECK(successes >= 0));
      CREATE TABLE instance_labels(
        instance_id INTEGER NOT NULL REFERENCES instances(id) ON DELETE CASCADE,
        label TEXT NOT NULL CHECK(label <> ''),
        PRIMARY KEY(instance_id, label)) WITHOUT ROWID;
      CREATE INDEX instance_labels_by_label ON instance_labels(label, instance_id);
      CREATE TABLE representations(
        instance_id INTEGER NOT NULL REFERENCES instances(id) ON DELETE CASCADE,
        kind TEXT NOT NULL CHECK(kind IN ('cloud', 'primitives', 'descriptor')),
        format_version INTEGER NOT NULL,
        crc32 INTEGER NOT NULL,
        data BLOB NOT NULL,
        PRIMARY KEY(instance_id, kind));
      CREATE TABLE learner_state(
        key TEXT PRIMARY KEY NOT NULL,
        value BLOB NOT NULL);
      )sql",
      // v1 -> v2: a checksum over each instance's labels and metadata (created_ms, name, source,
      // note; storage/knowledge_store.cc MetadataCrc), as the blobs have. NULL for rows written
      // before v2 until the store stamps them when it next opens read-write.
      R"sql(
      ALTER TABLE instances ADD COLUMN metadata_crc32 INTEGER;
      )sql",
      // v2 -> v3: the content hash of the cloud as uploaded (traceability, import dedup).
      R"sql(
      ALTER TABLE instances ADD COLUMN content_sha256 TEXT NOT NULL DEFAULT '';
      CREATE INDEX instances_by_content ON instances(content_sha256) WHERE content_sha256 <> '';
      )sql",
      // v3 -> v4: the change feed (KnowledgeStore::ChangesSince). change_head holds the latest
      // change sequence, bumped once per commit; changes lists the instances each commit added,
      // removed or whose IB3 record it updated. The instances already stored count as added by
      // change 1.
      R"sql(
      CREATE TABLE change_head(id INTEGER PRIMARY KEY CHECK(id = 1), seq INTEGER NOT NULL);
      INSERT INTO change_head(id, seq)
        SELECT 1, CASE WHEN EXISTS(SELECT 1 FROM instances) THEN 1 ELSE 0 END;
      CREATE TABLE changes(
        seq INTEGER NOT NULL,
        instance_id INTEGER NOT NULL,
        kind TEXT NOT NULL CHECK(kind IN ('add', 'remove', 'record')),
        PRIMARY KEY(seq, instance_id, kind)) WITHOUT ROWID;
      INSERT INTO changes(seq, instance_id, kind) SELECT 1, id, 'add' FROM instances;
      )sql",
      // v4 -> v5: the cloud each instance was taught from (KnowledgeStore::PutTaughtCloud), in a
      // table of its own so that loading and listing instances never read it. Instances stored
      // before v5 have none.
      R"sql(
      CREATE TABLE taught_clouds(
        instance_id INTEGER PRIMARY KEY REFERENCES instances(id) ON DELETE CASCADE,
        crc32 INTEGER NOT NULL,
        data BLOB NOT NULL);
      )sql",
  };
  return kMigrations;
}

core::Status NewerThanBinary(std::int64_t version) {
  return core::FailedPrecondition("database schema v" + std::to_string(version) +
                                  " is newer than this binary (v" +
                                  std::to_string(CurrentSchemaVersion()) + ")");
}

}  // namespace

int CurrentSchemaVersion() { return static_cast<int>(Migrations().size()); }

core::StatusOr<int> CheckSchema(sqlite::Database& db) {
  AFF_ASSIGN_OR_RETURN(auto version, db.QueryInt("PRAGMA user_version"));
  if (version > CurrentSchemaVersion()) return NewerThanBinary(version);
  if (version < 0) return core::FailedPrecondition("negative schema version");
  AFF_ASSIGN_OR_RETURN(auto application, db.QueryInt("PRAGMA application_id"));
  if (version > 0 && application != kApplicationId) {
    return core::FailedPrecondition("not an affordance knowledge base (application_id " +
                                    std::to_string(application) + ")");
  }
  if (version == 0) {
    AFF_ASSIGN_OR_RETURN(auto tables,
                         db.QueryInt("SELECT count(*) FROM sqlite_schema WHERE type = 'table'"));
    if (tables > 0) {
      return core::FailedPrecondition(
          "not an affordance knowledge base (it has tables but no schema version)");
    }
  }
  return static_cast<int>(version);
}

core::Status Migrate(sqlite::Database& db) {
  for (;;) {
    AFF_ASSIGN_OR_RETURN(auto transaction, sqlite::Transaction::BeginImmediate(db));
    auto version = CheckSchema(db);  // re-read under the write lock
    if (!version.ok()) return version.status();
    if (*version == CurrentSchemaVersion()) return transaction.Commit();
    AFF_RETURN_IF_ERROR(db.Exec(Migrations()[*version]));
    AFF_RETURN_IF_ERROR(db.Exec("PRAGMA application_id = " + std::to_string(kApplicationId)));
    AFF_RETURN_IF_ERROR(db.Exec("PRAGMA user_version = " + std::to_string(*version + 1)));
    AFF_RETURN_IF_ERROR(transaction.Commit());
  }
}

}  // namespace affordance::storage
