#include "storage/knowledge_store.h"

#include "storage/postgres_locator.h"
#include "storage/postgres_store.h"
#include "storage/schema.h"
#include "storage/sqlite_store.h"

namespace affordance::storage {

core::StatusOr<std::unique_ptr<KnowledgeStore>> KnowledgeStore::Open(const std::string& locator,
                                                                     const StoreOptions& options) {
  if (IsPostgresLocator(locator)) {
    auto store = PostgresStore::Open(locator, options);
    if (!store.ok()) return store.status();
    return std::unique_ptr<KnowledgeStore>(std::move(store).value());
  }
  auto store = SqliteStore::Open(locator, options);
  if (!store.ok()) return store.status();
  return std::unique_ptr<KnowledgeStore>(std::move(store).value());
}

KnowledgeStore::~KnowledgeStore() = default;

int KnowledgeStore::SchemaVersion() { return CurrentSchemaVersion(); }

}  // namespace affordance::storage
