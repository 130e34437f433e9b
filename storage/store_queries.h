#pragma once
// SQL both backends run unchanged (SQLite reads "$1" as its first parameter, PostgreSQL as $1),
// and the keys of the learner_state table.
#include <cstdint>
#include <cstdlib>
#include <string>

namespace affordance::storage {

inline constexpr const char* kLearnerStateKey = "learner";
inline constexpr const char* kMarkerPrefix = "marker:";  // a marker's key in learner_state

// Which instances a load reads: all, the one whose id is $1, or those added after the change
// sequence $1 and still stored.
enum class Selection { kAll, kOne, kAddedSince };

// The WHERE condition of `selection` on a table whose instance id column is `column`.
inline std::string SelectionCondition(Selection selection, const std::string& column) {
  switch (selection) {
    case Selection::kOne:
      return column + " = $1";
    case Selection::kAddedSince:
      return column + " IN (SELECT instance_id FROM changes WHERE seq > $1 AND kind = 'add')";
    case Selection::kAll:
      break;
  }
  return "1 = 1";
}

// The learner_state key of the change sequence PruneChanges pruned through (decimal; absent =
// nothing pruned), and its deletion.
inline constexpr const char* kPrunedThroughKey = "changes_pruned_through";
inline constexpr const char* kPruneChangesSql = "DELETE FROM changes WHERE seq <= $1";
inline std::int64_t ParsePrunedThrough(const std::string& value) {
  return value.empty() ? 0 : std::strtoll(value.c_str(), nullptr, 10);
}
// The first sequence PruneChanges may prune through: the window below `latest`, never lower
// than what was pruned already; 0 = nothing to prune.
inline std::int64_t PruneFloor(std::int64_t latest, std::int64_t window, std::int64_t pruned) {
  if (window <= 0 || latest - window <= pruned) return 0;
  return latest - window;
}
inline constexpr const char* kLatestChangeSql = "SELECT seq FROM change_head WHERE id = 1";
inline constexpr const char* kBumpChangeSql =
    "UPDATE change_head SET seq = seq + 1 WHERE id = 1 RETURNING seq";
// The ids removed after change $1.
inline constexpr const char* kRemovedSinceSql =
    "SELECT DISTINCT instance_id FROM changes WHERE seq > $1 AND kind = 'remove' ORDER BY 1";
// id, attempts, successes of the instances whose record changed after $1, not added since.
inline constexpr const char* kRecordsSinceSql =
    "SELECT id, attempts, successes FROM instances WHERE id IN (SELECT instance_id FROM changes "
    "WHERE seq > $1 AND kind = 'record') AND id NOT IN (SELECT instance_id FROM changes WHERE "
    "seq > $1 AND kind = 'add') ORDER BY id";
// key (without the prefix), value of every marker.
inline constexpr const char* kMarkersSql =
    "SELECT substr(key, 8), value FROM learner_state WHERE substr(key, 1, 7) = 'marker:' "
    "ORDER BY key";
// Whether the store holds anything an import would overwrite.
inline constexpr const char* kHeldRowsSql =
    "SELECT (SELECT count(*) FROM instances) + (SELECT count(*) FROM learner_state)";
inline constexpr const char* kSelectInstancesSql =
    "SELECT id, created_ms, name, source, note, attempts, successes, metadata_crc32, "
    "content_sha256 FROM instances WHERE ";
inline constexpr const char* kSelectLabelsSql =
    "SELECT instance_id, label FROM instance_labels WHERE ";
inline constexpr const char* kSelectBlobsSql =
    "SELECT instance_id, kind, format_version, crc32, data FROM representations WHERE ";
// LoadAllWithoutClouds: the representation rows other than clouds (after a selection
// condition), and each cloud's format version and size in bytes, never its data.
inline constexpr const char* kExceptCloudsSql = " AND kind <> 'cloud' ORDER BY instance_id";
inline constexpr const char* kCloudSizesSql =
    "SELECT instance_id, format_version, length(data) FROM representations WHERE kind = 'cloud' "
    "ORDER BY instance_id";
// LoadClouds: the cloud rows of instance ids > $1, ascending, at most $2.
inline constexpr const char* kCloudPageSql =
    "SELECT instance_id, kind, format_version, crc32, data FROM representations WHERE kind = "
    "'cloud' AND instance_id > $1 ORDER BY instance_id LIMIT $2";
inline constexpr const char* kIncompleteInstancesSql =
    "SELECT count(*) FROM instances i WHERE NOT EXISTS (SELECT 1 FROM instance_labels l WHERE "
    "l.instance_id = i.id) OR (SELECT count(*) FROM representations r WHERE r.instance_id = i.id) "
    "<> 3";

// Taught clouds (KnowledgeStore::PutTaughtCloud): whether instance $1 exists, the upsert of
// (id $1, crc32 $2, data $3), and the row of $1.
inline constexpr const char* kInstanceExistsSql = "SELECT count(*) FROM instances WHERE id = $1";
inline constexpr const char* kPutTaughtCloudSql =
    "INSERT INTO taught_clouds(instance_id, crc32, data) VALUES($1, $2, $3) "
    "ON CONFLICT(instance_id) DO UPDATE SET crc32 = excluded.crc32, data = excluded.data";
inline constexpr const char* kGetTaughtCloudSql =
    "SELECT crc32, data FROM taught_clouds WHERE instance_id = $1";

}  // namespace affordance::storage
