#pragma once
// libpq connection URIs as knowledge base locators (postgresql://user@host:port/db?sslmode=...).
// A password may be in the URI, but everything shown (KnowledgeStore::locator(), errors, logs)
// is the redacted form. Prefer PGPASSFILE, ~/.pgpass or PGPASSWORD, which libpq reads itself.
#include <string>

namespace affordance::storage {

// True for "postgresql://..." and "postgres://..." (libpq's URI prefixes).
bool IsPostgresLocator(const std::string& locator);

// The URI without its password: the ":secret" of "user:secret@" and any "password=" query
// parameter are dropped; everything else (host, port, database, sslmode...) is kept.
std::string RedactLocator(const std::string& locator);

}  // namespace affordance::storage
