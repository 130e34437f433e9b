#include "storage/knowledge_store.h"

#include "storage/postgres_locator.h"
#include "storage/postgres_store.h"
#include "storage/schema.h"
#include "storage/sqlite_store.h"

namespace affordance::storage {

core::StatusOr<std::unique_ptr<KnowledgeStore>> KnowledgeStore::Open(const std::string& locator,
                                                                     const StoreOptions& options) {
  if (IsPostgresLocator(locator)) {
    AFF_ASSIGN_OR_RETURN(auto store, PostgresStore::Open(locator, options));
    return std::unique_ptr<KnowledgeStore>(std::move(store));
  }
  AFF_ASSIGN_OR_RETURN(auto store, SqliteStore::Open(locator, options));
  return std::unique_ptr<KnowledgeStore>(std::move(store));
}

KnowledgeStore::~KnowledgeStore() = default;

int KnowledgeStore::SchemaVersion() { return CurrentSchemaVersion(); }

}  // namespace affordance::storage
