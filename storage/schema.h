#pragma once
// The knowledge base's schema and its migrations, versioned by PRAGMA user_version (which is
// transactional, so a migration and its version bump commit together).
#include "core/status.h"
#include "storage/sqlite_handle.h"

namespace affordance::storage {

// The version this binary writes (KnowledgeStore::SchemaVersion).
int CurrentSchemaVersion();
// PRAGMA application_id of an affordance knowledge base ("AFKB").
inline constexpr int kApplicationId = 0x41464B42;

// FailedPrecondition "database schema vN is newer than this binary (vM)" for a newer schema and
// for a database of another application; otherwise the stored version.
core::StatusOr<int> CheckSchema(sqlite::Database& db);

// Applies every missing migration, one IMMEDIATE transaction each. Concurrent openers are safe:
// the version is re-read under the write lock.
core::Status Migrate(sqlite::Database& db);

}  // namespace affordance::storage
