#pragma once
// The PostgreSQL knowledge base's schema and its migrations. The versions are SQLite's
// (storage/schema.h): step N of both brings the same tables to the same version, so one
// CurrentSchemaVersion() describes either backend. The applied versions are rows of one table,
// schema_versions(version, applied_ms).
#include "core/status.h"
#include "storage/pg_connection.h"

namespace affordance::storage {

// How many steps the PostgreSQL migrations have (equal to CurrentSchemaVersion(); a test checks).
int PostgresMigrationCount();

// The stored version: 0 for a database without schema_versions. FailedPrecondition for a schema
// newer than this binary, and for a database holding an `instances` table without versions.
core::StatusOr<int> CheckPostgresSchema(pg::Connection& connection);

// Applies every missing step in one transaction, under an advisory lock, so concurrent openers
// (several daemons starting at once) migrate once.
core::Status MigratePostgres(pg::Connection& connection);

}  // namespace affordance::storage
