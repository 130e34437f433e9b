#include "admin/verify.h"

#include "storage/knowledge_store.h"

namespace affordance::admin {

core::StatusOr<VerifyReport> VerifyStore(const std::string& store_path) {
  storage::StoreOptions options;
  options.read_only = true;
  options.create_if_missing = false;
  options.quick_check_on_open = false;  // the full check follows
  auto store = storage::KnowledgeStore::Open(store_path, options);
  if (!store.ok()) return store.status();
  AFF_RETURN_IF_ERROR((*store)->IntegrityCheck());
  auto instances = (*store)->LoadAll();
  if (!instances.ok()) return instances.status();
  auto state = (*store)->LoadLearnerState();
  if (!state.ok()) return state.status();
  VerifyReport report;
  report.schema_version = storage::KnowledgeStore::SchemaVersion();
  report.instances = static_cast<std::int64_t>(instances->size());
  for (const storage::StoredInstance& s : *instances) {
    for (const std::string& label : s.instance.labels) ++report.labels[label];
  }
  return report;
}

}  // namespace affordance::admin
